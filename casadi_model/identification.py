"""Modal identification from measured FRFs with sdypy-EMA (LSCF poles, LSFD residues).

``measured: {frf: ...}`` alone (kind ``update``): the FRFs of every input-sensor pair are
stacked into one set and handed to :class:`sdypy.EMA.Model`: least-squares complex-frequency
(LSCF) poles at ascending polynomial order (the stability chart), the stable pole nearest to
each natural frequency of the nominal model in the band chosen
(``select_closest_poles``: the model says where to look, the data say where the pole is), then
least-squares frequency-domain (LSFD) residues with lower and upper residuals, turned into
real (normal) mode shapes. Each mode's shape at the sensors is read from the input that
excites it most (largest residue norm). The result has the format of a measured ``modes.csv``
(:class:`~casadi_model.measured.MeasuredModes`), with no ``sd_Hz`` (the residual variance then
scales the covariance of the update).

Examples
--------
>>> orders, poles, stable = stability_points([np.array([5.0, 9.0])], np.array([[5.0], [0.0]]),
...                                          1.0, 10.0)
>>> orders.tolist(), poles.tolist(), stable.tolist()
([2, 2, 2], [5.0, 9.0, 5.0], [False, False, True])
"""

from __future__ import annotations

import contextlib
import io
import warnings
from dataclasses import dataclass

import numpy as np

from .measured import MeasuredModes


@dataclass(frozen=True)
class Identified:
    """Identified modes and the stability chart's points."""

    modes: MeasuredModes
    orders: np.ndarray
    poles_Hz: np.ndarray
    stable: np.ndarray
    pol_order: int


def stability_points(pole_freq, f_stable, lower: float, upper: float):
    """``(orders, poles_Hz, stable)`` of the stability chart: every pole of positive
    frequency in the band at each order (sdypy-EMA's ``pole_freq``), then the stable ones
    (the non-zero entries of its ``f_stable``, one column per order) marked ``True``.

    Parameters
    ----------
    pole_freq : sequence of array_like
        Per model order the pole frequencies (Hz), sdypy-EMA's ``pole_freq``.
    f_stable : numpy.ndarray, shape (n, n_orders)
        The stable poles' frequencies (Hz; 0 where none), one column per order.
    lower, upper : float
        The frequency band kept (Hz), inclusive.

    Returns
    -------
    orders : numpy.ndarray of int
        The model order of each point (2, 4, ...).
    poles_Hz : numpy.ndarray of float
        The pole frequency of each point (Hz).
    stable : numpy.ndarray of bool
        ``True`` for the stable poles.
    """
    orders, poles, stable = [], [], []
    for c, freqs in enumerate(pole_freq):
        for f in np.asarray(freqs, dtype=float):
            if lower <= f <= upper:
                orders.append(2 * (c + 1))
                poles.append(f)
                stable.append(False)
    for c in range(f_stable.shape[1]):
        for f in f_stable[:, c]:
            if f > 0 and lower <= f <= upper:
                orders.append(2 * (c + 1))
                poles.append(float(f))
                stable.append(True)
    return np.array(orders), np.array(poles), np.array(stable, dtype=bool)


def check_lines(f_Hz) -> str | None:
    """Why the lines cannot go to LSCF, or None: they must be evenly spaced and on the grid
    ``k df`` (integer ``k``), as an FFT gives them; sdypy-EMA counts its lines from 0 Hz, so a
    band starting between two multiples of ``df`` would shift every pole (interpolating onto
    the grid smears lightly damped peaks: refused instead).

    Parameters
    ----------
    f_Hz : array_like
        The frequency lines (Hz).

    Returns
    -------
    str or None
        The reason the lines are refused, or ``None`` when they are usable.

    Examples
    --------
    >>> check_lines(np.arange(25, 40) * 0.08) is None
    True
    >>> check_lines(np.arange(8) + 1.05)
    'the first line 1.05 Hz is not a multiple of the spacing 1 Hz (lines must lie on k df, as from an FFT)'
    """
    f = np.asarray(f_Hz, dtype=float)
    steps = np.diff(f)
    if f.size < 8 or not np.allclose(steps, steps[0], rtol=1e-6, atol=0):
        return "at least 8 evenly spaced lines are needed"
    k0 = f[0] / steps[0]
    if abs(k0 - round(k0)) > 1e-4:
        return (f"the first line {f[0]:g} Hz is not a multiple of the spacing {steps[0]:g} Hz "
                "(lines must lie on k df, as from an FFT)")  # fmt: skip
    return None


def plausible(f_Hz, zeta, max_damping: float = 0.2) -> list[int]:
    """The selected poles kept as modes: a pole chosen for two guesses counts once, and a pole
    with a damping ratio outside ``(0, max_damping)`` is a computational pole, dropped.

    Parameters
    ----------
    f_Hz, zeta : numpy.ndarray
        Frequencies (Hz) and damping ratios (-) of the selected poles, same length.
    max_damping : float
        The largest damping ratio (-) a physical mode may have (exclusive).

    Returns
    -------
    list of int
        Indices of the poles kept, in their order.

    Examples
    --------
    >>> plausible(np.array([9.6, 9.6, 11.2, 8.0]), np.array([0.02, 0.02, 0.02, 0.3]))
    [0, 2]
    """
    out = []
    for k, (f, z) in enumerate(zip(f_Hz, zeta)):
        duplicate = any(abs(f - f_Hz[j]) <= 1e-9 * f for j in out)
        if not duplicate and 0 < z < max_damping:
            out.append(k)
    return out


def identify_modes(f_Hz, H, sensor_names, approx_Hz, quantity="accelerance", pol_order=24):
    """Identify natural frequencies, damping ratios and shapes at the sensors from FRFs.

    Parameters
    ----------
    f_Hz : (n_f,) array
        Frequency lines (Hz), ascending.
    H : (n_f, n_sensors, n_inputs) complex array
        Measured FRFs (NaN pairs are left out).
    sensor_names : sequence of str
    approx_Hz : sequence of float
        Where to look: the nominal model's natural frequencies (those inside the band are used).
    quantity : {"accelerance", "mobility", "receptance"}
    pol_order : int
        Highest LSCF polynomial order.

    Returns
    -------
    Identified

    Raises
    ------
    ValueError
        Lines not on an FFT grid (:func:`check_lines`).
    """
    from sdypy import EMA

    problem = check_lines(f_Hz)
    if problem is not None:
        raise ValueError(problem)
    f = np.asarray(f_Hz, dtype=float)
    ns, ni = H.shape[1], H.shape[2]
    rows = [(i, j) for j in range(ni) for i in range(ns) if np.all(np.isfinite(H[:, i, j]))]
    frf = np.array([H[:, i, j] for i, j in rows])
    look = [float(x) for x in approx_Hz if f[0] < x < f[-1]]
    with warnings.catch_warnings(), contextlib.redirect_stderr(io.StringIO()):
        warnings.simplefilter("ignore")  # its progress bars and pole-rejection warnings
        model = EMA.Model(frf=frf, freq=f, lower=f[0], upper=f[-1], pol_order_high=pol_order,
                          frf_form=quantity)  # fmt: skip
        model.get_poles(show_progress=False)
        model.select_closest_poles(look, f_window=2)
        model.get_constants(whose_poles="own", FRF_ind="all")
        A = np.real(model.normal_mode())
    shapes = np.full((ns, len(look)), np.nan)
    for k in range(len(look)):
        best = max(range(ni), key=lambda j: np.linalg.norm([A[r, k] for r, (_, jj) in
                                                             enumerate(rows) if jj == j]))  # fmt: skip
        for r, (i, j) in enumerate(rows):
            if j == best:
                shapes[i, k] = A[r, k]
    for k in range(shapes.shape[1]):  # a shape's sign is arbitrary (it varies with the BLAS
        column = shapes[:, k]  # kernel): the largest entry is made positive
        if np.isfinite(column).any() and column[int(np.nanargmax(np.abs(column)))] < 0:
            shapes[:, k] = -column
    keep = plausible(np.asarray(model.nat_freq, float), np.asarray(model.nat_xi, float))
    order = [k for k in np.argsort(model.nat_freq) if k in keep]
    nan = np.full(len(order), np.nan)
    modes = MeasuredModes(
        np.arange(1, len(order) + 1),
        np.asarray(model.nat_freq, dtype=float)[order],
        nan,
        np.asarray(model.nat_xi, dtype=float)[order],
        tuple(sensor_names),
        shapes[:, order],
    )
    orders, poles, stable = stability_points(model.pole_freq, model.f_stable, f[0], f[-1])
    return Identified(modes, orders, poles, stable, pol_order)
