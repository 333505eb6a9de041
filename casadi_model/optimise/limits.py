"""A limit on one objective quantity as an NLP constraint: the epsilon constraint of a front.

:class:`QuantityLimit` bounds an objective of the optimise vocabulary (an energy output at a
speed or over a band, or the static sag ``sag_m``; :class:`~casadi_model.optimise.Objective`)
from above. ``worst`` over a band is one row per speed (``f_k <= eps`` for every ``k``, smooth,
as the epigraph of the objective); one speed or ``mean`` is one row. Each row is divided by the
quantity's value at the problem's starting pump, so its multiplier is O(1), and its upper bound
is ``eps / scale``. The limit is not fixed at build time: :func:`set_limit` rewrites the upper
bounds of its rows in a built :class:`~casadi_model.optimise.Problem` (``inf``: the row is
inactive), so one NLP serves every point of an epsilon-constraint scan, and
:func:`limit_price` converts the rows' multipliers into the slope of the front.

Examples
--------
>>> from pathlib import Path
>>> from casadi_model.loader import load_pump
>>> from casadi_model.optimise import Objective, Variable, build_problem
>>> pump = load_pump(Path(__file__).parents[2] / "studies" / "pumps" / "baseline.yaml")
>>> v = Variable("suspension", "kzz", 3700.0, 18700.0, (("kxx", 2.6087), ("kyy", 2.6087)))
>>> prob = build_problem(pump, [v], Objective("transmitted_force_N"),
...                      limits=[QuantityLimit(Objective("sag_m"))])
>>> set_limit(prob, 0, 2.0e-3)  # sag at most 2 mm
>>> sol = prob.solve()
>>> round(float(prob.limit_functions[0](sol.z, prob.q())), 9), round(float(sol.values[0]))
(0.002, 5684)
>>> round(limit_price(prob, 0, sol.lam_g))  # N of force per m of sag, at 2 mm
6125
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from .constraints import Block
from .objectives import Objective, band_measure, band_parameters, band_values, quantity_function


@dataclass(frozen=True)
class QuantityLimit:
    """``objective <= limit`` (the objective's unit; ``inf``: no limit until :func:`set_limit`).

    Examples
    --------
    >>> QuantityLimit(Objective("sag_m"), 0.002).limit
    0.002
    """

    objective: Objective
    limit: float = np.inf


def limit_rows(prob, k: int) -> np.ndarray:
    """Indices of the constraint rows of limit ``k`` in ``prob.g`` (its ``g_kinds``).

    Parameters
    ----------
    prob : casadi_model.optimise.problem.Problem
        A built problem (its ``g_kinds`` tag each constraint row).
    k : int
        The index of the limit.

    Returns
    -------
    numpy.ndarray of int
        Row indices into ``prob.g``.
    """
    tag = f"limit[{k}]"
    return np.array([i for i, kind in enumerate(prob.g_kinds) if kind.startswith(tag)], int)


def quantity_rows(model, objective: Objective, p_full, speed_index: int):
    """``(rows, measure)`` of an objective at ``p_full`` (SX or MX): the rows a limit bounds
    (one per speed for ``worst`` over a band, else the measure itself) and the measure.

    Parameters
    ----------
    model : casadi_model.assembly.PumpModel
        The pump's model (:func:`~casadi_model.assembly.model_for`).
    objective : Objective
    p_full : casadi.SX or casadi.MX
        The parameter vector.
    speed_index : int
        The entry of ``excitation.speed`` in ``p``.

    Returns
    -------
    rows : column of expressions
    measure : scalar expression (the worst or mean over the band)
    """
    fq = quantity_function(model.key, objective.quantity)
    speeds = np.asarray(objective.speeds, float) if objective.speeds else None
    p_band = band_parameters(p_full, speeds, speed_index) if speeds is not None else p_full
    vals = band_values(fq, p_band, len(speeds) if speeds is not None else 1)
    measure = band_measure(vals, objective)
    return (vals.T if objective.epigraph else measure), measure


def limit_block(prob, k: int, p_full, z, q) -> Block:
    """The rows of limit ``k`` of ``prob`` (a Problem being built), and its Function.

    Sets ``prob.limit_functions[k]`` (``(z, q) -> the limited measure``, its unit) and
    ``prob.limit_scales[k]`` (the measure at the starting pump, 1 if that is 0).

    Parameters
    ----------
    prob : casadi_model.optimise.problem.Problem
        The problem being built.
    k : int
        The index of the limit in ``prob.limits``.
    p_full : casadi.SX or casadi.MX
        The parameter vector.
    z, q : casadi.SX or casadi.MX
        The design variables and the problem's parameters (the Function's inputs).

    Returns
    -------
    Block
        The scaled rows ``measure / scale <= limit / scale`` with their bounds and kinds.
    """
    lim = prob.limits[k]
    if hasattr(lim, "block"):  # a limit with its own rows and variables (.chance)
        return lim.block(prob, k, p_full, z, q)
    rows, measure = quantity_rows(prob.model, lim.objective, p_full, prob.speed_index)
    fn = ca.Function(f"limit_{k}", [z, q], [measure])
    scale = abs(float(fn(prob.z0, prob.q(1.0)))) or 1.0
    prob.limit_functions.append(fn)
    prob.limit_scales.append(scale)
    n = int(rows.numel())
    return Block(
        g=[rows / scale],
        lbg=[-np.inf] * n,
        ubg=[float(lim.limit) / scale] * n,
        kinds=[f"limit[{k}][{j}]" for j in range(n)],
    )


def set_limit(prob, k: int, value: float) -> None:
    """Set limit ``k`` of a built problem to ``value`` (its unit; ``inf`` switches it off).

    Parameters
    ----------
    prob : casadi_model.optimise.problem.Problem
        A built problem.
    k : int
        The index of the limit.
    value : float
        The new limit, in the limited measure's unit.
    """
    prob.ubg[limit_rows(prob, k)] = float(value) / prob.limit_scales[k]


def limit_price(prob, k: int, lam_g) -> float:
    """``-d(objective)/d(limit)`` at a solution: the objective (its unit) gained per unit the
    limit ``k`` is relaxed, from the multipliers ``lam_g`` of its rows (>= 0 when active).

    The NLP minimises ``objective / f_scale`` subject to ``g / scale <= eps / scale``; by the
    envelope theorem ``d f* / d ubg = -lam``, so the price is ``f_scale * sum(lam) / scale``.

    Parameters
    ----------
    prob : casadi_model.optimise.problem.Problem
        A solved problem.
    k : int
        The index of the limit.
    lam_g : array_like
        Constraint multipliers of the solution, one per row of ``prob.g``.

    Returns
    -------
    float
        The objective's gain per unit of the limit relaxed (objective unit / limit unit).
    """
    lam = np.asarray(lam_g, float)[limit_rows(prob, k)]
    return float(prob.f_scale * lam.sum() / prob.limit_scales[k])
