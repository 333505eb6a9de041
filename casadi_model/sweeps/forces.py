"""The model's force vectors as CasADi Functions of the crank speed, evaluated over many speeds;
which modes they drive, and where a harmonic meets a driven natural frequency (a resonance).
"""

from __future__ import annotations

import functools

import casadi as ca
import numpy as np

from ..assembly import ModelKey, model_for
from ..modal import ModalResult
from ..response import RESONANCE_REL

DRIVEN_REL = 1e-9
CHUNK = 8192  # speeds per block: the block's arrays stay in cache (fastest here)


@functools.lru_cache(maxsize=64)
def force_of_speed(key: ModelKey, imaginary: bool = False) -> ca.Function:
    """``(p, Omega) -> (F_1, F_h)``: the force vectors of the model of ``key``
    (:func:`~casadi_model.assembly.model_key`) with the speed replaced (their imaginary parts,
    the extra loads' phases, with ``imaginary``).

    Parameters
    ----------
    key : ModelKey
        The model's key.
    imaginary : bool
        The imaginary parts (phased loads) instead of the real ones.

    Returns
    -------
    casadi.Function
        Cached per key.
    """
    model = model_for(key)
    w = ca.SX.sym("Omega")
    p_w = ca.vertcat(model.p[:8], w, model.p[9:])
    outs = [model.F_1_im, model.F_h_im] if imaginary else [model.F_1, model.F_h]
    f = ca.Function("forces", [model.p], [ca.SX(o) for o in outs])
    return ca.Function("forces_at", [model.p, w], f(p_w), ["p", "Omega"], ["F_1", "F_h"])


def mapped_forces(forces: ca.Function, w: np.ndarray, n_harmonics: int, block: int = 8192):
    """Evaluate ``forces`` (Omega -> F_1, F_h) over ``w``: one map of ``block`` speeds, called
    block by block through CasADi's zero-copy buffer interface (a map's construction costs
    more per element than its evaluation). Returns F_1 (6, n) and F_h (6, H, n).

    Parameters
    ----------
    forces : casadi.Function
        ``Omega -> (F_1, F_h)`` of one pump.
    w : numpy.ndarray
        Speeds (rad/s), (n,).
    n_harmonics : int
        H, the columns of ``F_h``.
    block : int
        Speeds per mapped call.

    Returns
    -------
    F_1 : numpy.ndarray
        (6, n) first-harmonic forces (N, N m).
    F_h : numpy.ndarray
        (6, H, n) forces of each harmonic.
    """
    n = w.size
    block = max(1, min(block, n))
    f1 = np.empty((n, 6))  # C-order (n, 6) is CasADi's column-major 6 x n
    fh = np.empty((n * n_harmonics, 6))
    buf, evaluate = forces.map(block).buffer()
    for s in range(0, n, block):
        m = min(block, n - s)
        if m == block:
            arg = np.ascontiguousarray(w[s : s + m], dtype=float)
            o1, oh = f1[s : s + m], fh[s * n_harmonics : (s + m) * n_harmonics]
        else:  # last, partial block: pad
            arg = np.zeros(block)
            arg[:m] = w[s:]
            o1, oh = np.empty((block, 6)), np.empty((block * n_harmonics, 6))
        buf.set_arg(0, memoryview(arg))
        buf.set_res(0, memoryview(o1))
        buf.set_res(1, memoryview(oh))
        evaluate()
        if m != block:
            f1[s:] = o1[:m]
            fh[s * n_harmonics :] = oh[: m * n_harmonics]
    return f1.T, fh.reshape(n, n_harmonics, 6).transpose(2, 1, 0)


def driven_modes(modal: ModalResult, forces: np.ndarray, rel: float = DRIVEN_REL) -> np.ndarray:
    """Bool per mode: does any column of ``forces`` (n x k, real or complex: a phased load's
    imaginary part drives as much as its real part) drive it (modal participation)?

    Parameters
    ----------
    modal : ModalResult
        The pump's modes.
    forces : numpy.ndarray
        Force vectors as columns (n x k).
    rel : float
        A modal force below ``rel`` times the largest counts as zero.

    Returns
    -------
    numpy.ndarray of bool
        One flag per mode.

    Examples
    --------
    >>> from casadi_model.modal import eigenmodes
    >>> driven_modes(eigenmodes(np.diag([1.0, 4.0]), np.eye(2)), np.array([[1.0], [0.0]]))
    array([ True, False])
    >>> driven_modes(eigenmodes(np.diag([1.0, 4.0]), np.eye(2)), np.array([[1.0], [1j]]))
    array([ True,  True])
    """
    forces = np.asarray(forces)
    forces = forces.astype(complex if np.iscomplexobj(forces) else float)
    gamma = np.abs(modal.shapes.T @ forces.reshape(forces.shape[0], -1))
    return (gamma > rel * gamma.max()).any(axis=1)


def resonance_speeds(modal: ModalResult, driven, harmonics) -> list[tuple[float, int, int]]:
    """``(speed, mode, h)`` with ``h speed = omega_mode`` for each driven mode and harmonic.

    Parameters
    ----------
    modal : ModalResult
        The pump's modes.
    driven : array_like of bool
        The modes the force drives (:func:`driven_modes`).
    harmonics : sequence of int
        The harmonics h of the excitation.

    Returns
    -------
    list of (float, int, int)
        Sorted by speed (rad/s); modes from 0.
    """
    return sorted(
        (float(modal.omega_rad_s[j] / h), j, h) for h in harmonics for j in np.flatnonzero(driven)
    )


def resonant_mask(w, omega, driven, harmonics):
    """Bool (n,): ``h w`` within :data:`RESONANCE_REL` of a driven frequency, any ``h``
    (tested only for the resonances within the block's range of speeds).

    Parameters
    ----------
    w : numpy.ndarray
        Speeds (rad/s).
    omega : numpy.ndarray
        Natural frequencies (rad/s).
    driven : numpy.ndarray of bool
        The driven modes.
    harmonics : sequence of int
        The harmonics h.

    Returns
    -------
    numpy.ndarray of bool
        True at the resonant speeds.
    """
    hit = np.zeros(w.shape, dtype=bool)
    if not w.size:
        return hit
    lo, hi = float(w.min()), float(w.max())
    for h in harmonics:
        for wn in omega[driven]:
            if (wn - RESONANCE_REL * wn) / h <= hi * (1 + 1e-12) and (
                wn + RESONANCE_REL * wn
            ) / h >= lo * (1 - 1e-12):
                hit |= np.abs(h * w - wn) <= RESONANCE_REL * wn
    return hit
