"""Derivatives of the optimal objective with respect to the pump data (envelope theorem)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..assembly import HEAD_PARAMETERS
from ..lazy import lazy_module
from .problem import Problem, Solution

pd = lazy_module("pandas")

SENSITIVITY_PARAMETERS = tuple(HEAD_PARAMETERS)


@dataclass
class Sensitivity:
    """Derivatives of the optimal objective with respect to pump data (envelope theorem).

    ``dJ*/dtheta = d/dtheta [f + lam_g^T g]`` at the optimum (bounds on the scaled variables
    do not depend on the data). Checked against IPOPT's ``lam_p`` (which is ``-dL/dp``).
    """

    frame: pd.DataFrame
    lam_p_agreement: float

    def to_frame(self) -> pd.DataFrame:
        return self.frame


def sensitivity(prob: Problem, sol: Solution, unit: str) -> Sensitivity:
    """Table of ``dE*/dtheta`` and the elasticity ``(theta/E*) dE*/dtheta`` per data entry.

    Rows: the head entries of ``p`` (mass, inertia, gravity, excitation); ``excitation.speed``
    is left out when the objective sets its own speed or band.

    Parameters
    ----------
    prob : Problem
    sol : Solution
        A successful solve of ``prob``.
    unit : str
        Unit tag of the objective (``"J"``, ``"N"``, ``"Nm"``) for the column names.

    Returns
    -------
    Sensitivity
    """
    q = prob.q()
    d = np.asarray(prob.sensitivity_function(sol.w, q, sol.lam_g)).ravel()
    agree = float(np.max(np.abs(d[:-1] + sol.lam_p[:-1]))) / max(1e-300, np.max(np.abs(d)))
    d_phys = d[: len(q) - 1] * prob.f_scale
    p_opt = prob.full_parameters(sol.z)
    rows = []
    for i, name in enumerate(SENSITIVITY_PARAMETERS):
        if name == "excitation.speed" and prob.objective.speeds:
            continue  # the study's own speed(s) replace the pump's: not a datum here
        theta = p_opt[i]
        rows.append(
            {
                "parameter": name,
                "value": theta,
                f"dE_dtheta_{unit}_per_unit": d_phys[i],
                "elasticity": theta * d_phys[i] / sol.objective if sol.objective else 0.0,
                f"change_for_plus_1pct_{unit}": 0.01 * theta * d_phys[i],
            }
        )
    return Sensitivity(frame=pd.DataFrame(rows), lam_p_agreement=agree)
