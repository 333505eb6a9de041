"""The objective: one output of the energy Function at one speed or over a band of speeds.

``measure: mean`` averages over the band; ``measure: worst`` is minimised through an epigraph
variable ``t`` with ``f_k(z) <= t`` for every speed (smooth, unlike ``max``; the NLP part is in
:mod:`casadi_model.optimise.problem`). The objective is divided by its value at the starting
pump, so it is O(1).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..assembly import model_for, parameter_layout, parameter_vector
from ..energy import ENERGY_OUTPUTS, energy_function
from ..pump import Pump


@dataclass(frozen=True)
class Objective:
    """An energy-Function output at one speed or over a band.

    Parameters
    ----------
    quantity : str
        One of :data:`casadi_model.energy.ENERGY_OUTPUTS`.
    speeds : tuple of float
        Speeds (rad/s); empty means the pump's ``excitation.speed``.
    measure : {"mean", "worst"}
        Over the speeds (ignored for one speed).

    Examples
    --------
    >>> Objective("transmitted_force_N", (300.0, 350.0), "worst").describe()
    'worst transmitted_force_N over 2 speeds 300-350 rad/s'
    """

    quantity: str
    speeds: tuple = ()
    measure: str = "mean"

    def __post_init__(self):
        if self.quantity not in ENERGY_OUTPUTS:
            raise ValueError(f"objective {self.quantity!r} is not one of {ENERGY_OUTPUTS}")
        if self.measure not in ("mean", "worst"):
            raise ValueError(f"measure {self.measure!r} is not mean or worst")

    @property
    def epigraph(self) -> bool:
        return len(self.speeds) > 1 and self.measure == "worst"

    def describe(self) -> str:
        if not self.speeds:
            return f"{self.quantity} at the pump's speed"
        if len(self.speeds) == 1:
            return f"{self.quantity} at {self.speeds[0]:g} rad/s"
        return (f"{self.measure} {self.quantity} over {len(self.speeds)} speeds "
                f"{min(self.speeds):g}-{max(self.speeds):g} rad/s")


def quantity_function(n_springs: int, harmonics: tuple, quantity: str,
                      inclined: tuple = ()) -> ca.Function:
    """``p -> quantity`` as a single-output SX Function cut from the energy Function
    (``inclined``: the springs whose axes are not the pump's, as the model lists them).

    Examples
    --------
    >>> f = quantity_function(5, (1,), "paper_total_J")
    >>> f.n_in(), f.n_out()
    (1, 1)
    """
    ef = energy_function(n_springs, tuple(harmonics), tuple(inclined))
    p = ca.SX.sym("p", ef.size1_in(0))
    out = ef(p)[ENERGY_OUTPUTS.index(quantity)]
    return ca.Function(quantity, [p], [out], ["p"], [quantity])


def band_parameters(p_full, speeds, speed_index: int):
    """One column of ``p`` per speed: ``p_full`` with its speed entry replaced (n_p x n_s)."""
    n_p = p_full.numel()
    e_s = ca.DM.zeros(n_p, 1)
    e_s[speed_index] = 1
    return ca.repmat(p_full, 1, len(speeds)) + ca.mtimes(
        e_s, ca.DM(np.asarray(speeds)).T - p_full[speed_index])


def band_values(fq: ca.Function, p_band, n_speeds: int):
    """The quantity at every column of ``p_band`` (1 x n_s), mapped when n_s > 1."""
    return fq.map(n_speeds)(p_band) if n_speeds > 1 else fq(p_band)


def band_measure(vals, objective: Objective):
    """``max`` of the band for ``worst`` (the epigraph's value), else the mean."""
    return ca.mmax(vals) if objective.epigraph else ca.sum2(vals) / vals.numel()


def objective_at(pump: Pump, objective: Objective, changes=()) -> float:
    """The objective (its unit; worst or mean over its band) of ``pump`` with ``changes``.

    ``changes``: ``[(target, parameter, value)]`` set on every spring of ``target`` in the
    parameter vector, nothing else moved (one-at-a-time "levers"). Evaluated with the same
    :func:`quantity_function` the NLP is built from.

    Parameters
    ----------
    pump : Pump
    objective : Objective
    changes : sequence of (str, str, float)

    Examples
    --------
    >>> from pathlib import Path
    >>> from casadi_model.loader import load_pump
    >>> pump = load_pump(Path(__file__).parents[2] / "studies" / "pumps" / "baseline.yaml")
    >>> round(objective_at(pump, Objective("paper_total_J"), [("suspension", "kzz", 18700)]), 5)
    0.24536
    """
    model = model_for(pump)
    layout = parameter_layout(pump)
    p = parameter_vector(pump).copy()
    for target, parameter, value in changes:
        for i in pump.select(target):
            p[layout.spring_index(i, parameter)] = float(value)
    s_idx = layout.index("excitation.speed")
    speeds = tuple(float(x) for x in objective.speeds) or (float(p[s_idx]),)
    P = np.repeat(p[:, None], len(speeds), axis=1)
    P[s_idx] = speeds
    fq = quantity_function(model.n_springs, model.harmonics, objective.quantity, model.inclined)
    vals = np.asarray(fq.map(len(speeds))(P)).ravel()
    return float(vals.max() if objective.epigraph else vals.mean())
