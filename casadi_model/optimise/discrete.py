"""Springs you can order: wire from a standard series, active coils in whole or half steps.

A spring design (:class:`~casadi_model.optimise.spring_design.SpringDesign`) is continuous in
the wire diameter ``d`` and the active coils ``n``; a supplier draws wire to a series of
diameters and winds a whole (or half, or quarter) number of coils. The discrete design is found
by **branch and bound on the IPOPT relaxations** over the wire diameter, with an **exhaustive
search of the coil-step neighbours**:

* every series diameter within the variable's bounds is a branch: its relaxation (``d`` fixed,
  ``n`` and the other variables continuous, warm-started from the continuous optimum) is a
  lower bound on every design with that wire;
* branches are visited in the order of their bounds; in each, the two coil counts on the
  ``coil_step`` grid either side of the relaxed ``n`` are solved with ``d`` and ``n`` fixed
  (the other variables re-optimised), the best feasible one the incumbent;
* a branch whose bound is not below the incumbent (to ``rtol``) is pruned, unsolved.

Why this and not a full branch and bound on ``n`` too: with ``d`` fixed the design depends on
the coil count smoothly and, over the ranges of a suspension spring, unimodally (the
rigidities go as ``d^4 / (r^3 n)``), so the best whole count is a neighbour of the relaxed one;
the wire series is short (tens of values within the bounds), so its branches are enumerated.
The relaxations are local IPOPT optima: the bounds are exact where each relaxation is convex
in the remaining variables, which the rounding table (``discrete.csv``) lets one judge.

Series: the ISO 3 preferred numbers R20 and R40 (rounded values, ISO 3:1973; DIN 323-1), in
millimetres, over the decades 0.1-1 mm and 1-10 mm: the series spring-wire diameters are
commonly drawn to. EN 10270-1 specifies the wire's grades and diameter tolerances for any
nominal diameter; which diameters are in stock is the supplier's to confirm.

Examples
--------
>>> series_values("ISO3-R20", 1.2e-3, 2.0e-3).round(6).tolist()
[0.00125, 0.0014, 0.0016, 0.0018, 0.002]
>>> coil_values(0.5, 3.0, 4.2).tolist()
[3.0, 3.5, 4.0]
"""

from __future__ import annotations

import math

import numpy as np

R20 = (1.00, 1.12, 1.25, 1.40, 1.60, 1.80, 2.00, 2.24, 2.50, 2.80)
R20 += (3.15, 3.55, 4.00, 4.50, 5.00, 5.60, 6.30, 7.10, 8.00, 9.00)
R40 = (1.00, 1.06, 1.12, 1.18, 1.25, 1.32, 1.40, 1.50, 1.60, 1.70)
R40 += (1.80, 1.90, 2.00, 2.12, 2.24, 2.36, 2.50, 2.65, 2.80, 3.00)
R40 += (3.15, 3.35, 3.55, 3.75, 4.00, 4.25, 4.50, 4.75, 5.00, 5.30)
R40 += (5.60, 6.00, 6.30, 6.70, 7.10, 7.50, 8.00, 8.50, 9.00, 9.50)
#: named series of wire diameters: ISO 3 preferred numbers per decade (mm)
SERIES = {"ISO3-R20": R20, "ISO3-R40": R40}
DECADES_MM = (0.1, 1.0)  # 0.1-1 mm and 1-10 mm
COIL_STEPS = (0.25, 0.5, 1.0)


def series_values(series, lower: float, upper: float) -> np.ndarray:
    """The wire diameters (m) of ``series`` within ``[lower, upper]`` (m).

    Parameters
    ----------
    series : str or sequence of float
        A name of :data:`SERIES` or the diameters themselves (m).
    lower, upper : float
        The bounds of the wire-diameter variable (m).

    Returns
    -------
    numpy.ndarray
        Sorted, unique, within the bounds (to 1e-12 m).
    """
    if isinstance(series, str):
        if series not in SERIES:
            raise ValueError(f"wire series {series!r} is not one of {sorted(SERIES)}")
        values = [round(x * dec * 1e-3, 9) for dec in DECADES_MM for x in SERIES[series]]
    else:
        values = [float(x) for x in series]
    v = np.unique(np.asarray(values, float))
    return v[(v >= lower - 1e-12) & (v <= upper + 1e-12)]


def coil_values(step: float, lower: float, upper: float) -> np.ndarray:
    """Active coil counts on the ``step`` grid within ``[lower, upper]``.

    Parameters
    ----------
    step : float
        The coil-count step, one of :data:`COIL_STEPS`.
    lower, upper : float
        Bounds on the active coil count (inclusive).

    Returns
    -------
    numpy.ndarray
        The multiples of ``step`` within the bounds, increasing.

    Raises
    ------
    ValueError
        A step not in :data:`COIL_STEPS`.
    """
    if step not in COIL_STEPS:
        raise ValueError(f"coil step {step} is not one of {COIL_STEPS}")
    return np.arange(math.ceil(lower / step - 1e-9), math.floor(upper / step + 1e-9) + 1) * step


def coil_neighbours(n: float, step: float, lower: float, upper: float) -> list[float]:
    """The coil counts on the ``step`` grid either side of ``n`` (within the bounds).

    Parameters
    ----------
    n : float
        A (continuous) active coil count.
    step : float
        The coil-count step, one of :data:`COIL_STEPS`.
    lower, upper : float
        Bounds on the active coil count (inclusive).

    Returns
    -------
    list of float
        The grid values just below and just above ``n`` (one value when ``n`` is on the grid
        or at a bound), increasing.

    Examples
    --------
    >>> coil_neighbours(12.82, 0.5, 3, 15)
    [12.5, 13.0]
    """
    grid = coil_values(step, lower, upper)
    below, above = grid[grid <= n + 1e-9], grid[grid >= n - 1e-9]
    return sorted({float(x) for x in (below[-1:].tolist() + above[:1].tolist())})


def _index(sd, parameter: str):
    names = [v.parameter for v in sd.variables]
    return names.index(parameter) if parameter in names else None


def _row(sd, s: dict, wire, coils, kind: str) -> dict:
    return {
        "node": kind,
        "wire_diameter": wire,
        "active_coils": coils,
        "objective": s["objective"] if s["success"] else float("nan"),
        "feasible": bool(s["success"]),
        "status": s["status"],
        **{v.name: float(x) for v, x in zip(sd.variables, s["values"])},
    }


def discrete_design(sd, sol: dict, series=None, coil_step=None, rtol: float = 1e-9) -> dict:
    """The best orderable design near the continuous optimum ``sol`` (module docstring).

    Parameters
    ----------
    sd : SpringDesign
    sol : dict
        The continuous optimum (:meth:`SpringDesign.solve`).
    series : str or sequence of float, optional
        The wire series (needs a ``wire_diameter`` variable).
    coil_step : {0.25, 0.5, 1}, optional
        The active-coil step (needs an ``active_coils`` variable).
    rtol : float
        Pruning tolerance (relative) of a branch's bound against the incumbent.

    Returns
    -------
    dict
        ``best`` (a row: the design, its objective), ``rows`` (every node solved or pruned),
        ``continuous`` (the objective of ``sol``), ``cost_of_rounding`` and
        ``cost_of_rounding_rel``, ``solves``.
    """
    jd, jn = _index(sd, "wire_diameter"), _index(sd, "active_coils")
    if series is not None and jd is None:
        raise ValueError("a wire series needs a wire_diameter variable")
    if coil_step is not None and jn is None:
        raise ValueError("a coil step needs an active_coils variable")
    vd = sd.variables[jd] if jd is not None else None
    vn = sd.variables[jn] if jn is not None else None
    wires = series_values(series, vd.lower, vd.upper) if series is not None else [None]
    rows, branches = [], []
    for d in wires:  # the relaxations: one branch per wire diameter
        if d is None:
            branches.append((sol["objective"], None, sol))
            continue
        s = sd.solve(sol["z"], fixed={jd: vd.scaled(float(d))})
        rows.append(_row(sd, s, float(d), None, "relaxation"))
        branches.append((s["objective"] if s["success"] else np.inf, float(d), s))
    best, incumbent = None, np.inf
    for bound, d, s in sorted(branches, key=lambda b: b[0]):
        if not np.isfinite(bound) or bound >= incumbent * (1 - rtol):
            if d is not None:
                rows.append({"node": "pruned", "wire_diameter": d, "bound": bound})
            continue
        coils = (
            coil_neighbours(s["values"][jn], coil_step, vn.lower, vn.upper)
            if coil_step is not None
            else [None]
        )
        for n in coils:
            fixed = {} if d is None else {jd: vd.scaled(d)}
            if n is not None:
                fixed[jn] = vn.scaled(n)
            t = sd.solve(s["z"], fixed=fixed)
            rows.append(_row(sd, t, d, n, "rounded"))
            if t["success"] and t["objective"] < incumbent:
                incumbent, best = t["objective"], rows[-1]
    cost = incumbent - sol["objective"] if best is not None else float("nan")
    return {
        "best": best,
        "rows": rows,
        "continuous": sol["objective"],
        "cost_of_rounding": cost,
        "cost_of_rounding_rel": cost / abs(sol["objective"]) if best is not None else None,
        "solves": sum(r["node"] != "pruned" for r in rows),
        "series": series if isinstance(series, str) or series is None else "list",
        "coil_step": coil_step,
    }
