"""The independent reference of a sweep: the CasADi response Function mapped over the speeds
(the direct solve of the model), and the largest relative difference between two sweeps."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..assembly import has_spring_damping, model_key, parameter_vector
from ..energy import ENERGY_OUTPUTS
from ..pump import Pump
from ..response import (
    modal_damping_matrix,
    modal_of,
    response_function,
    spring_damped_response_function,
)
from .result import NUMERIC_COLUMNS


def casadi_sweep(pump: Pump, speeds, damping_ratio: float = 0.0) -> dict[str, np.ndarray]:
    """The :data:`NUMERIC_COLUMNS` from the CasADi response Function mapped over ``speeds``
    (the direct solve of the model; slower, used to cross-check :func:`modal_sweep`).

    Parameters
    ----------
    pump : Pump
        The pump.
    speeds : array_like
        Speeds (rad/s).
    damping_ratio : float
        Modal damping ratio of every mode.

    Returns
    -------
    dict of str to numpy.ndarray
        Column -> values at ``speeds``.
    """
    w = np.asarray(speeds, dtype=float).ravel()
    harmonics = tuple(pump.excitation.solved_harmonics)
    C = modal_damping_matrix(modal_of(pump), damping_ratio)
    p = np.tile(parameter_vector(pump)[:, None], (1, w.size))
    p[8, :] = w
    f = (
        spring_damped_response_function(model_key(pump))
        if pump.excitation.loads or has_spring_damping(pump)
        else response_function(model_key(pump))
    )
    out = dict(zip(f.name_out(), (np.asarray(v) for v in f.map(w.size)(p, C))))
    H = len(harmonics)
    if 1 in harmonics:
        j = harmonics.index(1)
        X1 = (out["X_re"] + 1j * out["X_im"]).reshape(6, w.size, H)[:, :, j]
    else:  # first harmonic not listed: x/theta_y amplitudes from its own model
        return {
            **casadi_sweep(pump.with_excitation(harmonics=(1,)), w, damping_ratio),
            **{k: out[k].ravel() for k in ENERGY_OUTPUTS if not k.startswith("paper")},
        }
    res = {"x_amp_m": np.abs(X1[0]), "thy_amp_rad": np.abs(X1[4])}
    res.update({k: out[k].ravel() for k in ENERGY_OUTPUTS})
    return res


class Difference(NamedTuple):
    """The largest relative difference of two sweeps, and where it is."""

    value: float  #: max |a - b| / |b| over finite, non-zero entries (0 when there are none)
    speed: float  #: the speed it is at (rad/s; nan without speeds, or when there is none)
    column: str  #: the column it is in ("" when there is none)


def worst_relative_difference(a: dict, b: dict, speeds=None, columns=NUMERIC_COLUMNS) -> Difference:
    """Largest ``|a - b| / |b|`` over the finite, non-zero entries of the given columns.

    Parameters
    ----------
    a, b : dict
        Column -> array (``b`` the reference).
    speeds : array_like, optional
        The speeds of the rows (rad/s), to say where the worst difference is.
    columns : sequence of str
        Columns compared (default :data:`~casadi_model.sweeps.result.NUMERIC_COLUMNS`).

    Returns
    -------
    Difference
        ``(value, speed, column)``.

    Examples
    --------
    >>> d = worst_relative_difference({"v": np.array([1.0, 2.0])}, {"v": np.array([1.0, 2.2])},
    ...                               [10.0, 20.0], ["v"])
    >>> round(d.value, 4), d.speed, d.column
    (0.0909, 20.0, 'v')
    """
    worst, where, column = 0.0, float("nan"), ""
    for k in columns:
        x, y = np.asarray(a[k]), np.asarray(b[k])
        ok = np.flatnonzero(np.isfinite(x) & np.isfinite(y) & (y != 0))
        if ok.size:
            r = np.abs(x[ok] - y[ok]) / np.abs(y[ok])
            i = int(np.argmax(r))
            if r[i] > worst:
                worst, column = float(r[i]), k
                where = float(np.asarray(speeds)[ok[i]]) if speeds is not None else float("nan")
    return Difference(worst, where, column)
