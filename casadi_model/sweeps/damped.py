"""The sweep of a pump whose springs are damped (``loss_factor``, viscous ``c``): the damping is
not proportional, so modal superposition does not decouple it; at every speed the damped complex
system is solved by the response kind's own CasADi Function (mapped over the speeds).
"""

from __future__ import annotations

import numpy as np

from ..assembly import parameter_vector
from ..progress import progress
from ..pump import Pump
from ..response import modal_of
from .forces import CHUNK, resonant_mask
from .loaded import loaded_forces
from .reference import casadi_sweep
from .result import NUMERIC_COLUMNS, SweepResult


def spring_damped_sweep(
    pump: Pump, speeds, damping_ratio: float = 0.0, variant: str = "pump", chunk: int = CHUNK
) -> SweepResult:
    """A sweep of a pump whose springs are damped: at each speed the non-proportionally damped
    system of :func:`~casadi_model.response.spring_damped_response_function` (modal
    ``damping_ratio`` on top). Finite everywhere; ``resonance`` marks the speeds within
    :data:`~casadi_model.response.RESONANCE_REL` of a driven resonance.

    Parameters
    ----------
    pump : Pump
    speeds : array_like
        Crank speeds Omega (rad/s).
    damping_ratio : float
        Modal damping ratio added to the springs' own.
    variant : str
        Label of the rows.
    chunk : int
        Speeds per mapped evaluation.

    Returns
    -------
    SweepResult

    Examples
    --------
    >>> from dataclasses import replace
    >>> from casadi_model.loader import load_pump
    >>> from casadi_model.response import steady_state
    >>> pump = load_pump("studies/pumps/baseline.yaml")
    >>> pump = replace(pump, springs=tuple(replace(s, loss_factor=0.05) for s in pump.springs))
    >>> s = spring_damped_sweep(pump, [361.0])
    >>> r = steady_state(pump)
    >>> bool(abs(s.values["transmitted_force_N"][0] / r.transmitted_force_N.sum() - 1) < 1e-12)
    True
    """
    w_all = np.asarray(speeds, dtype=float).ravel()
    harmonics = tuple(pump.excitation.solved_harmonics)
    modal = modal_of(pump)
    _, _, driven, by_h, first = loaded_forces(pump, parameter_vector(pump), harmonics, modal)
    values = {k: np.empty_like(w_all) for k in NUMERIC_COLUMNS}
    starts = range(0, w_all.size, chunk)
    for s in progress(starts, f"sweep {variant}", total=len(starts)):
        out = casadi_sweep(pump, w_all[s : s + chunk], damping_ratio)
        for k in NUMERIC_COLUMNS:
            values[k][s : s + chunk] = out[k]
    resonance = resonant_mask(w_all, modal.omega_rad_s, first, (1,))
    for h, on in zip(harmonics, by_h):
        resonance |= resonant_mask(w_all, modal.omega_rad_s, on, (h,))
    by_h = tuple(by_h) if pump.excitation.load_harmonics else ()
    return SweepResult(variant, w_all, values, resonance, modal, driven, float(damping_ratio), by_h)
