"""The objective: one output of the energy Function at one speed or over a band of speeds.

``measure: mean`` averages over the band; ``measure: worst`` is minimised through an epigraph
variable ``t`` with ``f_k(z) <= t`` for every speed (smooth, unlike ``max``; the NLP part is in
:mod:`casadi_model.optimise.problem`). The objective is divided by its value at the starting
pump, so it is O(1).

Beside the energy Function's outputs (:data:`casadi_model.energy.ENERGY_OUTPUTS`) an objective
may be the static sag ``sag_m`` (``-z`` of the static displacement under gravity, m; it does
not depend on the speed): :data:`OBJECTIVE_QUANTITIES`, the vocabulary of the Pareto fronts
(:mod:`casadi_model.pareto`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..assembly import model_for, parameter_layout, parameter_vector, pump_model
from ..energy import (
    ENERGY_OUTPUTS,
    cycle_mean_energy_expr,
    energy_function,
    paper_energy_expr,
    transmitted_expr,
)
from ..pump import Pump

#: What an :class:`Objective` may minimise: the energy Function's outputs and the static sag.
OBJECTIVE_QUANTITIES = (*ENERGY_OUTPUTS, "sag_m")


@dataclass(frozen=True)
class Objective:
    """An energy-Function output at one speed or over a band.

    Parameters
    ----------
    quantity : str
        One of :data:`OBJECTIVE_QUANTITIES` (the energy outputs, ``sag_m``).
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
        if self.quantity not in OBJECTIVE_QUANTITIES:
            raise ValueError(f"objective {self.quantity!r} is not one of {OBJECTIVE_QUANTITIES}")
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
        return (
            f"{self.measure} {self.quantity} over {len(self.speeds)} speeds "
            f"{min(self.speeds):g}-{max(self.speeds):g} rad/s"
        )


def quantity_function(
    n_springs: int, harmonics: tuple, quantity: str, inclined: tuple = ()
) -> ca.Function:
    """``p -> quantity`` as a single-output SX Function cut from the energy Function
    (``inclined``: the springs whose axes are not the pump's, as the model lists them).

    Examples
    --------
    >>> f = quantity_function(5, (1,), "paper_total_J")
    >>> f.n_in(), f.n_out()
    (1, 1)
    """
    if quantity == "sag_m":
        model = pump_model(n_springs, tuple(harmonics), (), tuple(inclined))
        return ca.Function(quantity, [model.p], [-model.x_static[2]], ["p"], [quantity])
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
        e_s, ca.DM(np.asarray(speeds)).T - p_full[speed_index]
    )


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


FORMULATIONS = ("condensed", "lifted")


class _AmplitudeView:
    """A :class:`~casadi_model.assembly.PumpModel` whose static sag and harmonic amplitudes are
    free symbols: the energy expressions of :mod:`casadi_model.energy` read them as they read
    the model's own (solved) ones, so the lifted quantity is the same formula, not a copy."""

    def __init__(self, model, x_static, X_1, X_h):
        self.M, self.K, self.speed, self.harmonics = model.M, model.K, model.speed, model.harmonics
        self.x_static, self.X_1, self.X_h = x_static, X_1, X_h


@functools.lru_cache(maxsize=32)
def lifted_quantity(n_springs: int, harmonics: tuple, quantity: str):
    """``(quantity(p, u), residual(p, u), states(p), n_u)``: the lifted form of an output.

    ``u`` stacks the static sag and the harmonic amplitudes the quantity reads (the blocks it
    does not depend on are left out); ``residual = [K x_s - F_g; (K - (h Omega)^2 M) X_h - F_h]``
    vanishes exactly where ``u`` is the model's solution, and ``states(p)`` is that solution
    (the condensed solve, used only to start the NLP and to scale it).

    Examples
    --------
    >>> fq, fr, fs, n_u = lifted_quantity(5, (1,), "transmitted_force_N")
    >>> n_u  # the first-harmonic amplitude only
    6
    """
    model = pump_model(n_springs, tuple(harmonics))
    blocks = {
        "x_static": (ca.SX.sym("xs", 6), model.K, model.F_g, model.x_static),
        "X_1": (ca.SX.sym("X1", 6), model.K - model.speed**2 * model.M, model.F_1, model.X_1),
    }
    for j, h in enumerate(model.harmonics):
        if h != 1:
            blocks[f"X_{h}"] = (
                ca.SX.sym(f"X{h}", 6),
                model.K - (h * model.speed) ** 2 * model.M,
                model.F_h[:, j],
                model.X_h[:, j],
            )
    X_h = ca.horzcat(
        *[blocks["X_1"][0] if h == 1 else blocks[f"X_{h}"][0] for h in model.harmonics]
    )
    view = _AmplitudeView(model, blocks["x_static"][0], blocks["X_1"][0], X_h)
    out = _quantity_expr(view, quantity)
    used = [b for b in blocks.values() if ca.depends_on(out, b[0])]
    u = ca.vertcat(*[b[0] for b in used])
    res = ca.vertcat(*[A @ x - F for x, A, F, _ in used])
    states = ca.vertcat(*[s for *_, s in used])
    return (
        ca.Function(f"{quantity}_lifted", [model.p, u], [out]),
        ca.Function("state_residual", [model.p, u], [res]),
        ca.Function("states", [model.p], [states]),
        int(u.numel()),
    )


def _quantity_expr(view, quantity: str):
    """One output of :data:`ENERGY_OUTPUTS` from the expressions of :mod:`casadi_model.energy`."""
    pk, pp = paper_energy_expr(view)
    ck, cp = cycle_mean_energy_expr(view)
    _, force, moment = transmitted_expr(view)
    outs = dict(zip(ENERGY_OUTPUTS, [pk, pp, pk + pp, ck, cp, ck + cp, force, moment]))
    outs["sag_m"] = -view.x_static[2]
    return outs[quantity]
