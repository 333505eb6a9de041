"""``kind: optimise`` -- IPOPT design optimisation of spring rigidities and positions, proven.

Study keys
----------
``objective``
    An output of the energy Function: ``paper_total_J`` (the paper's convention),
    ``cycle_mean_total_J``, ``transmitted_force_N``, ... (:data:`casadi_model.energy.ENERGY_OUTPUTS`).
``speed`` / ``speeds`` + ``measure``
    One speed (rad/s; default the pump's ``excitation.speed``) or a band
    ``{start_rad_s, stop_rad_s, count}`` with ``measure: worst | mean``.
``variables``
    ``[{target, parameter, lower, upper, tie}]``: ``parameter`` (``kxx .. rz``) of every spring
    of ``target`` (a spring name or group). Optional ``tie: {key: factor}`` on a rigidity
    variable sets the rigidity ``key`` of the same springs to ``factor x value`` (a helical
    spring: ``{kxx: E/G, kyy: E/G}`` on ``kzz``); a tied key must be another rigidity, not
    also a free variable of those springs, with a factor > 0.
``constraints``
    ``resonance: {band_rad_s: [lo, hi], margin, side: below | above}`` (every natural frequency
    below ``lo / (1 + margin)`` or above ``hi (1 + margin)``) and ``max_sag_m``.
``verification``
    ``{grid_per_axis, multistart, scipy}`` (defaults 21, 8, true).
``curves``
    ``[{variable: "<target>.<parameter>", points}]``: objective against one variable, the others
    at the optimum (Figs. 13-14).
``compare``
    Alternative objectives ``[{name, objective, speed | speeds, measure}]``, each optimised over
    the same variables and tabulated against the paper's design (beyond the paper).
``paper_design``
    ``[{variable, value}]``: the design the paper recommends (other variables at the pump's
    values), judged under every ``compare`` objective (default: the IPOPT optimum of
    ``objective``).
``levers``
    ``[{target, parameter, value}]``: one-at-a-time changes of the pump (nothing re-optimised,
    no ties applied), each judged under the study's objective and every ``compare`` objective
    (``levers.csv``): which rigidity actually moves the objective.
``sensitivity``
    true: derivatives of the optimal objective with respect to the mass, inertia and excitation data.
``paper``
    ``opt1`` or ``opt2``: which published optimisation ``paper_comparison.csv`` compares with.
``solver``
    ``{method, max_iter, tol}``: ``method`` ``ipopt`` (default) or ``sqpmethod`` (CasADi SQP
    with the qrqp QP solver: faster on tiny problems, see ``benchmarks/bench_optimise.py``);
    ``max_iter`` and ``tol`` override the solver's options.

Outputs: ``summary.json`` (``optimum``, ``verification``, and per feature blocks),
``variables.csv``, ``curve_*.csv`` with ``curve_*.png``, ``alternatives.csv`` / ``.png``,
``sensitivity.csv`` / ``.png``, ``frequencies.csv``, ``paper_comparison.csv``, ``ipopt.log``
and ``notes.md``. A failed solve gives ``exit_status`` 3, ``success: false``, the status and
the log, and no optimum.
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd

from ..pump import RIGIDITY_KEYS, SPRING_PARAMETERS, Study

from ..schema import SPEEDS_SCHEMA, number_schema, object_schema
from ..energy import ENERGY_OUTPUTS
from ..errors import StudyError
from ..optimise import (ACTIVE_TOL, Objective, OptimisationResult, ResonanceConstraint, objective_at,
                        SagConstraint, Variable, build_problem, curve, no_effect_variables,
                        optimise,
                        resonance_check, sensitivity)
from ..paper import published
from ..plotting import plot_alternatives, plot_objective_curves, plot_sensitivity
from ..results import StudyResult, comparison_frame, comparison_row

OBJECTIVE_SCHEMA = {"type": "string", "enum": list(ENERGY_OUTPUTS),
                    "x-expected": "one of " + ", ".join(ENERGY_OUTPUTS)}
MEASURE_SCHEMA = {"type": "string", "enum": ["worst", "mean"]}
SPEED_SCHEMA = number_schema("a speed in rad/s > 0", exclusiveMinimum=0, maximum=1e5)
VARIABLE_SCHEMA = object_schema(
    {"target": {"type": "string", "minLength": 1},
     "parameter": {"type": "string", "enum": list(SPRING_PARAMETERS)},
     "lower": number_schema(), "upper": number_schema(),
     "tie": {"type": "object", "minProperties": 1, "additionalProperties": {"type": "number"},
             "x-expected": "{rigidity key: factor > 0}, e.g. {kxx: 2.6087, kyy: 2.6087}"}},
    ("target", "parameter", "lower", "upper"))
SETTINGS = {
    "objective": OBJECTIVE_SCHEMA,
    "speed": SPEED_SCHEMA,
    "speeds": SPEEDS_SCHEMA,
    "measure": MEASURE_SCHEMA,
    "variables": {"type": "array", "items": VARIABLE_SCHEMA, "minItems": 1, "maxItems": 20,
                  "x-expected": "a list of {target, parameter, lower, upper}"},
    "constraints": object_schema({
        "resonance": object_schema({
            "band_rad_s": {"type": "array", "items": number_schema(minimum=0), "minItems": 2,
                           "maxItems": 2, "x-expected": "[lower, upper] in rad/s"},
            "margin": number_schema("a relative margin >= 0", minimum=0, maximum=10),
            "side": {"type": "string", "enum": ["below", "above"]}},
            ("band_rad_s", "side")),
        "max_sag_m": number_schema("a sag limit in metres > 0", exclusiveMinimum=0, maximum=1),
    }),
    "verification": object_schema({
        "grid_per_axis": {"type": "integer", "minimum": 0, "maximum": 2001},
        "multistart": {"type": "integer", "minimum": 0, "maximum": 256},
        "scipy": {"type": "boolean"}}),
    "curves": {"type": "array", "minItems": 1, "items": object_schema(
        {"variable": {"type": "string", "minLength": 1},
         "points": {"type": "integer", "minimum": 3, "maximum": 100000}}, ("variable",))},
    "compare": {"type": "array", "minItems": 1, "items": object_schema(
        {"name": {"type": "string", "minLength": 1}, "objective": OBJECTIVE_SCHEMA,
         "speed": SPEED_SCHEMA, "speeds": SPEEDS_SCHEMA, "measure": MEASURE_SCHEMA},
        ("name", "objective"))},
    "paper_design": {"type": "array", "minItems": 1, "items": object_schema(
        {"variable": {"type": "string", "minLength": 1}, "value": number_schema()},
        ("variable", "value")),
        "x-expected": "a list of {variable, value}: the paper's recommended design"},
    "levers": {"type": "array", "minItems": 1, "items": object_schema(
        {"target": {"type": "string", "minLength": 1},
         "parameter": {"type": "string", "enum": list(SPRING_PARAMETERS)},
         "value": number_schema()}, ("target", "parameter", "value")),
        "x-expected": "a list of {target, parameter, value}: one-at-a-time pump changes"},
    "sensitivity": {"type": "boolean"},
    "paper": {"type": "string", "enum": ["opt1", "opt2"]},
    "solver": object_schema({"method": {"type": "string", "enum": ["ipopt", "sqpmethod"]},
                    "max_iter": {"type": "integer", "minimum": 0, "maximum": 100000},
                    "tol": number_schema(exclusiveMinimum=0, maximum=1)}),
}
REQUIRED = ["objective", "variables"]

UNITS = {"J": "J", "N": "N", "Nm": "N m"}
RPM = 60.0 / (2 * np.pi)
PAPER_FIGURES = {"opt1": {"kzz": 13}, "opt2": {"rx": 14, "ry": 14}}  # curve file names figNN_
OBJECTIVE_LABELS = {
    "paper_total_J": "total energy, paper convention",
    "paper_kinetic_J": "kinetic energy, paper convention",
    "paper_potential_J": "potential energy, paper convention",
    "cycle_mean_total_J": "cycle-mean total energy",
    "cycle_mean_kinetic_J": "cycle-mean kinetic energy",
    "cycle_mean_potential_J": "cycle-mean potential energy",
    "transmitted_force_N": "transmitted force amplitude",
    "transmitted_moment_Nm": "transmitted moment amplitude",
}


# ---------------------------------------------------------------------------- config -> problem


def objective_unit(quantity: str) -> str:
    """``"J"``, ``"N"`` or ``"Nm"`` from an ENERGY_OUTPUTS name.

    >>> objective_unit("transmitted_moment_Nm"), objective_unit("paper_total_J")
    ('Nm', 'J')
    """
    return quantity.rsplit("_", 1)[1]


def objective_from(spec: dict, file, key: str) -> Objective:
    """An :class:`Objective` from ``objective``/``speed``/``speeds``/``measure`` keys."""
    if "speed" in spec and "speeds" in spec:
        raise StudyError(file, f"{key}speeds", "either speed or speeds, not both", spec["speeds"])
    if "measure" in spec and "speeds" not in spec:
        raise StudyError(file, f"{key}measure", "measure only together with a speeds band",
                         spec["measure"])
    speeds = ()
    if "speed" in spec:
        speeds = (float(spec["speed"]),)
    elif "speeds" in spec:
        band = spec["speeds"]
        if not band["stop_rad_s"] > band["start_rad_s"]:
            raise StudyError(file, f"{key}speeds.stop_rad_s",
                             f"a stop above start_rad_s ({band['start_rad_s']:g})",
                             band["stop_rad_s"])
        speeds = tuple(np.linspace(band["start_rad_s"], band["stop_rad_s"], band["count"]))
    return Objective(spec["objective"], speeds, spec.get("measure", "mean"))


def variables_from(study: Study) -> list[Variable]:
    """Validated design variables (cross-field checks the schema cannot express)."""
    out, seen, ties = [], set(), []
    for k, raw in enumerate(study.settings["variables"]):
        key = f"variables[{k}]"
        try:
            study.pump.select(raw["target"])
        except KeyError:
            raise StudyError(study.source, key + ".target", "one of " +
                             ", ".join(study.pump.targets()), raw["target"]) from None
        lo, hi = float(raw["lower"]), float(raw["upper"])
        if not lo < hi:
            raise StudyError(study.source, key + ".lower",
                             f"a lower bound below upper ({hi:g})", lo)
        if raw["parameter"] in SPRING_PARAMETERS[:6] and lo < 0:
            raise StudyError(study.source, key + ".lower", "a rigidity bound >= 0", lo)
        if raw["parameter"] in SPRING_PARAMETERS[6:] and (lo < -1 or hi > 1):
            raise StudyError(study.source, key, "position bounds within +-1 m (SI: metres)",
                             [lo, hi])
        springs = study.pump.select(raw["target"])
        for i in springs:
            if (i, raw["parameter"]) in seen:
                raise StudyError(study.source, key, "a parameter of a spring not already set "
                                 "by another variable", raw["target"])
            seen.add((i, raw["parameter"]))
        tie = raw.get("tie", {})
        if tie and raw["parameter"] not in RIGIDITY_KEYS:
            raise StudyError(study.source, key + ".tie", "a tie only on a rigidity variable "
                             "(" + ", ".join(RIGIDITY_KEYS) + ")", raw["parameter"])
        for par, factor in tie.items():
            tkey = f"{key}.tie.{par}"
            if par not in RIGIDITY_KEYS or par == raw["parameter"]:
                raise StudyError(study.source, tkey, "a rigidity key other than the "
                                 f"variable's own {raw['parameter']!r} (one of " +
                                 ", ".join(k for k in RIGIDITY_KEYS if k != raw["parameter"])
                                 + ")", par)
            if not float(factor) > 0:
                raise StudyError(study.source, tkey, "a tie factor > 0", factor)
            ties.append((tkey, par, springs))
        out.append(Variable(raw["target"], raw["parameter"], lo, hi,
                            tuple((par, float(f)) for par, f in tie.items())))
    for tkey, par, springs in ties:  # after all variables: order in the file does not matter
        for i in springs:
            if (i, par) in seen:
                raise StudyError(study.source, tkey, "a rigidity not also set by a free "
                                 "variable (or another tie) of the same springs", par)
            seen.add((i, par))
    return out


def constraints_from(study: Study):
    """``(ResonanceConstraint | None, SagConstraint | None)`` from ``constraints``."""
    raw = study.settings.get("constraints", {})
    res = sag = None
    if "resonance" in raw:
        r = raw["resonance"]
        lo, hi = (float(v) for v in r["band_rad_s"])
        if not lo < hi:
            raise StudyError(study.source, "constraints.resonance.band_rad_s",
                             "[lower, upper] with lower < upper", r["band_rad_s"])
        margin = float(r.get("margin", 0.0))
        edge = lo / (1 + margin) if r["side"] == "below" else hi * (1 + margin)
        res = ResonanceConstraint(edge, r["side"])
    if "max_sag_m" in raw:
        sag = SagConstraint(float(raw["max_sag_m"]))
    return res, sag


def levers_from(study: Study) -> list[tuple]:
    """``[(target, parameter, value)]`` of ``levers`` (targets checked)."""
    out = []
    for k, raw in enumerate(study.settings.get("levers", [])):
        try:
            study.pump.select(raw["target"])
        except KeyError:
            raise StudyError(study.source, f"levers[{k}].target", "one of " +
                             ", ".join(study.pump.targets()), raw["target"]) from None
        if raw["parameter"] in RIGIDITY_KEYS and raw["value"] < 0:
            raise StudyError(study.source, f"levers[{k}].value", "a rigidity >= 0",
                             raw["value"])
        out.append((raw["target"], raw["parameter"], float(raw["value"])))
    return out


def lever_frame(study, prob, objective, levers) -> pd.DataFrame:
    """One row per lever (and the baseline): each objective's value and ratio to baseline."""
    objs = [("study objective", objective)] + [
        (c["name"], objective_from(c, study.source, f"compare[{k}]."))
        for k, c in enumerate(study.settings.get("compare", []))]
    rows = []
    layout = prob.layout
    for change in [None] + list(levers):
        if change is None:
            row = {"change": "baseline pump", "target": "", "parameter": "",
                   "pump_value": np.nan, "value": np.nan}
        else:
            t, par, val = change
            i = prob.pump.select(t)[0]
            row = {"change": f"{PARAM_SYMBOLS.get(par, par)} of {spring_list(prob.pump.select(t))}"
                   f" {prob.p0[layout.spring_index(i, par)]:g} -> {val:g}",
                   "target": t, "parameter": par,
                   "pump_value": prob.p0[layout.spring_index(i, par)], "value": val}
        for name, obj in objs:
            row[f"{name} [{UNITS[objective_unit(obj.quantity)]}]"] = objective_at(
                prob.pump, obj, [] if change is None else [change])
        rows.append(row)
    frame = pd.DataFrame(rows)
    for name, obj in objs:
        col = f"{name} [{UNITS[objective_unit(obj.quantity)]}]"
        frame[f"{name} / baseline"] = frame[col] / frame[col].iloc[0]
    return frame


def levers_text(frame: pd.DataFrame) -> str:
    """Notes paragraph: per objective, the value after each one-at-a-time change."""
    lines = ["## One-at-a-time levers (levers.csv)\n",
             "Each row changes one rigidity of the pump, nothing else (no re-optimisation, no "
             "ties); values through the same objective Functions as the NLP.\n"]
    names = [c[: -len(" / baseline")] for c in frame.columns if c.endswith(" / baseline")]
    for name in names:
        vcol = next(c for c in frame.columns if c.startswith(name + " [") and
                    not c.endswith("/ baseline"))
        unit = vcol[len(name) + 2: -1]
        ratio = frame[f"{name} / baseline"].to_numpy()
        k = 1 + int(np.argmin(ratio[1:])) if len(ratio) > 1 else 0
        by_par = {}
        for i in range(1, len(frame)):
            par = frame["parameter"].iloc[i]
            d = 100 * (ratio[i] - 1)
            by_par[par] = d if abs(d) > abs(by_par.get(par, 0.0)) else by_par.get(par, 0.0)
        lines.append(f"- {name}: baseline {frame[vcol].iloc[0]:.5g} {unit}; " + "; ".join(
            f"{frame['change'].iloc[i]}: {frame[vcol].iloc[i]:.5g} {unit} "
            f"({100 * (ratio[i] - 1):+.2f} %)" for i in range(1, len(frame))) +
            (f". Largest single lever: {frame['change'].iloc[k]}." if k else ".") +
            " Largest change by rigidity: " + ", ".join(
                f"{PARAM_SYMBOLS.get(p_, p_)} {d:+.2f} %" for p_, d in
                sorted(by_par.items(), key=lambda kv: -abs(kv[1]))) + ".")
    return "\n".join(lines) + "\n"


def tie_text(study, prob, res) -> str:
    """Notes paragraph on tied rigidities: the tie, the implied values at the optimum."""
    from ..paper import TABLE1_SPRING

    e_over_g = TABLE1_SPRING["E"] / TABLE1_SPRING["G"]
    lines = ["## Tied rigidities\n"]
    for v, x in zip(prob.variables, res.solution.values):
        for par, f in v.tie:
            lines.append(f"- {PARAM_SYMBOLS.get(par, par)} = {f:g} x "
                         f"{PARAM_SYMBOLS.get(v.parameter, v.parameter)} on "
                         f"{spring_list(prob.pump.select(v.target))} (E/G of the Table 1 steel "
                         f"= {e_over_g:.5f}; factor / (E/G) - 1 = {f / e_over_g - 1:+.1e}): at "
                         f"the optimum {PARAM_SYMBOLS.get(v.parameter, v.parameter)} = {x:.6g}, "
                         f"so {PARAM_SYMBOLS.get(par, par)} = {f * x:.6g}.")
    return "\n".join(lines) + "\n"


def tied_values(prob, sol) -> dict:
    """``{"<target>.<key>": value}`` of every tied rigidity at the optimum."""
    return {f"{v.target}.{par}": float(f * x) for v, x in zip(prob.variables, sol.values)
            for par, f in v.tie}


def conclusion_text(prob, sol, baseline_value, check, sag_c, unit, levers) -> str:
    """Design conclusion of a study with tied rigidities and a sag limit, all numbers computed."""
    tied = tied_values(prob, sol)
    if sag_c is None or not tied:
        return ""
    u = UNITS[unit]
    j = next(j for j, v in enumerate(prob.variables) if v.tie)
    v = prob.variables[j]
    active = check["sag_m"] >= sag_c.max_sag_m * (1 - ACTIVE_TOL)
    ties = ", ".join(f"{PARAM_SYMBOLS.get(k.split('.')[-1])} = {x:.6g}"
                     for k, x in tied.items())
    price = check.get("price", {}).get("sag_limit_relaxed_1pct", {})
    lines = ["## Design conclusion\n",
             f"- Helical springs ({v.describe_tie()} on {spring_list(prob.pump.select(v.target))}):"
             f" optimum {PARAM_SYMBOLS.get(v.parameter)} = {sol.values[j]:.6g} N/m, so {ties} "
             f"N/m; static sag {1e3 * check['sag_m']:.4f} mm, the limit "
             f"{1e3 * sag_c.max_sag_m:g} mm {'ACTIVE' if active else 'not active'}; objective "
             f"{sol.objective:.5g} {u} against {baseline_value:.5g} {u} for the baseline "
             f"springs with the tie ({100 * (sol.objective / baseline_value - 1):+.1f} %).",
             f"- Price of the sag limit: {1e-3 * check['sag_limit_derivative_per_m']:+.4g} {u} "
             "per extra mm of sag allowed (envelope derivative, IPOPT's multiplier)"
             + (f"; a re-solve with the limit relaxed 1 % changes the optimum by "
                f"{price['change']:+.4g} {u}" if price.get("change") is not None else "") + "."]
    if levers is not None:
        col = next(c for c in levers.columns if c.startswith("study objective ["))
        rows = {(r["parameter"], r["value"]): r[col] for _, r in levers.iterrows()
                if r["parameter"]}
        kxx = [(val, f) for (par, val), f in rows.items() if par == "kxx"]
        kzz = [(val, f) for (par, val), f in rows.items() if par == "kzz"]
        if kxx and kzz:
            (vx, fx), (vz, fz) = min(kxx, key=lambda t: t[1]), min(kzz, key=lambda t: t[1])
            lines.append(
                f"- The lever is the piston-axis rigidity Kxx, not Kzz: on the untied pump "
                f"Kxx = {vx:g} N/m alone gives {fx:.4g} {u}, Kzz = {vz:g} N/m alone only "
                f"{fz:.4g} {u} (baseline {levers[col].iloc[0]:.4g} {u}). A real helical spring "
                f"cannot soften Kxx alone: the tie makes the softer Kxx cost sag, and the sag "
                f"limit stops it at Kxx = {min(tied.values()):.6g} N/m.")
    return "\n".join(lines) + "\n"


def _variable_index(study: Study, variables, name: str, key: str) -> int:
    names = [v.name for v in variables]
    if name not in names:
        raise StudyError(study.source, key, "one of the variables " + ", ".join(names), name)
    return names.index(name)


# ---------------------------------------------------------------------------- tables


def variables_frame(res: OptimisationResult) -> pd.DataFrame:
    """One row per variable: bounds, pump value, optimum, scaled, active bound, no effect."""
    prob, sol = res.problem, res.solution
    act = {a["variable"]: a["bound"] for a in res.active_bounds()}
    rows = []
    for j, v in enumerate(prob.variables):
        rows.append({"variable": v.name, "lower": v.lower, "upper": v.upper,
                     "pump_value": prob.pump_values()[j], "optimum": sol.values[j],
                     "optimum_scaled": sol.z[j], "active_bound": act.get(v.name, ""),
                     "tie": v.describe_tie(),
                     "no_effect": int(j in res.no_effect)})
    return pd.DataFrame(rows)


def _alternative(study: Study, variables, spec: dict, k: int, paper_z, res_c, sag_c,
                 grid_per_axis: int, starts: int) -> dict:
    """Optimise one alternative objective; value of baseline, paper design and own optimum."""
    obj = objective_from(spec, study.source, f"compare[{k}].")
    opts = dict(study.settings.get("solver", {}))
    method = opts.pop("method", "ipopt")
    prob = build_problem(study.pump, variables, obj, res_c, sag_c, opts, method)
    try:
        res = optimise(prob, grid_per_axis=grid_per_axis, starts=starts, with_scipy=True)
        base = float(prob.evaluate(prob.z0[:, None])[0])
        paper_val = float(prob.evaluate(np.asarray(paper_z)[:, None])[0])
        row = {"name": spec["name"], "objective": obj.describe(),
               "unit": UNITS[objective_unit(obj.quantity)], "status": res.solution.status,
               "success": res.success, "baseline": base, "paper_design": paper_val}
        if res.success:
            ver = res.verification()
            row.update({
                "optimum": res.solution.objective,
                **{f"opt:{v.name}": x for v, x in zip(variables, res.solution.values)},
                "active_bounds": "; ".join(f"{a['variable']}={a['bound']}"
                                           for a in res.active_bounds()),
                "paper_design_over_optimum": paper_val / res.solution.objective,
                "paper_design_over_baseline": paper_val / base,
                "optimum_over_baseline": res.solution.objective / base,
                "kkt_residual": res.kkt["stationarity"],
                "grid_gap": ver.get("grid", {}).get("ipopt_minus_grid"),
                "scipy_rel_diff": ver["scipy"]["objective_rel_diff"],
                "iterations": res.solution.iterations,
            })
            row["verdict"] = verdict(row)
        return row
    finally:
        prob.close()


def verdict(row: dict) -> str:
    """Does the paper's design survive this objective?

    With ``gain = baseline - optimum`` the improvement this objective allows and
    ``captured = (baseline - paper design) / gain``: ``irrelevant`` when the optimum is less
    than 1 % better than the baseline (the variables hardly matter), ``survives`` when the
    paper's design captures at least 90 % of the gain, ``partly`` when it improves on the
    baseline, ``fails`` when it is worse than the baseline.

    >>> verdict({"optimum_over_baseline": 0.5, "paper_design_over_baseline": 0.52})
    'survives'
    >>> verdict({"optimum_over_baseline": 0.8, "paper_design_over_baseline": 1.2})
    'fails'
    >>> verdict({"optimum_over_baseline": 0.9999, "paper_design_over_baseline": 1.0})
    'irrelevant'
    """
    gain = 1.0 - row["optimum_over_baseline"]
    if gain < 0.01:
        return "irrelevant"
    captured = (1.0 - row["paper_design_over_baseline"]) / gain
    if captured >= 0.9:
        return "survives"
    if captured > 0.0:
        return "partly"
    return "fails"


def constraint_prices(study, variables, objective, res_c, sag_c, optimum: float) -> dict:
    """Change of the optimum when each constraint limit is relaxed by 1 % (re-solved).

    Resonance ``below``: limit frequency raised 1 % (``above``: lowered 1 %); sag: limit
    raised 1 %. A negative change means the constraint costs that much.
    """
    from dataclasses import replace

    out = {}
    cases = []
    if res_c is not None:
        f = 1.01 if res_c.side == "below" else 0.99
        cases.append(("resonance_limit_relaxed_1pct", replace(res_c, omega_rad_s=res_c.omega_rad_s
                                                             * f), sag_c))
    if sag_c is not None:
        cases.append(("sag_limit_relaxed_1pct", res_c, SagConstraint(sag_c.max_sag_m * 1.01)))
    for name, r, sg in cases:
        opts = dict(study.settings.get("solver", {}))
        method = opts.pop("method", "ipopt")
        prob = build_problem(study.pump, variables, objective, r, sg, opts, method)
        try:
            none = no_effect_variables(prob)
            sol = prob.solve(fixed={j: float(prob.z0[j]) for j in none})
            out[name] = {"optimum": sol.objective if sol.success else None,
                         "change": sol.objective - optimum if sol.success else None,
                         "status": sol.status}
        finally:
            prob.close()
    return out


def paper_design_z(study, prob, variables, default_z) -> np.ndarray:
    """Scaled variables of ``paper_design`` (unlisted variables at the pump's values)."""
    spec = study.settings.get("paper_design")
    if not spec:
        return np.asarray(default_z, float)
    z = prob.z0.copy()
    for k, item in enumerate(spec):
        j = _variable_index(study, variables, item["variable"], f"paper_design[{k}].variable")
        v = variables[j]
        if not v.lower <= item["value"] <= v.upper:
            raise StudyError(study.source, f"paper_design[{k}].value",
                             f"a value within the bounds [{v.lower:g}, {v.upper:g}]",
                             item["value"])
        z[j] = v.scaled(item["value"])
    return z


def sensitivity_check(prob, sol, table: pd.DataFrame, fixed: dict, unit: str) -> pd.DataFrame:
    """Adds a central finite-difference re-solve check (relative step 1e-4) to each row."""
    p0 = prob.p0
    fd = []
    for name in table["parameter"]:
        i = prob.layout.index(name)
        theta = p0[i]
        if theta == 0.0 or (name == "excitation.speed" and prob.objective.speeds):
            fd.append(np.nan)
            continue
        h = 1e-4 * abs(theta)
        vals = []
        for sgn in (1, -1):
            p = p0.copy()
            p[i] = theta + sgn * h
            s = prob.solve(z0=sol.z, p=p, fixed=fixed)
            vals.append(s.objective if s.success else np.nan)
        fd.append((vals[0] - vals[1]) / (2 * h))
    table = table.copy()
    table[f"dE_dtheta_fd_resolve_{unit}_per_unit"] = fd
    return table


# ---------------------------------------------------------------------------- the runner


def check(study: Study) -> None:
    """Run-time checks without solving: variables (targets, bounds), objective, constraints."""
    variables_from(study)
    objective_from(study.settings, study.source, "")
    constraints_from(study)
    levers_from(study)


def run(study: Study) -> StudyResult:
    """Optimise, verify and tabulate one ``optimise`` study."""
    s = study.settings
    variables = variables_from(study)
    objective = objective_from(s, study.source, "")
    res_c, sag_c = constraints_from(study)
    ver_cfg = {"grid_per_axis": 21, "multistart": 8, "scipy": True, **s.get("verification", {})}
    solver_opts = dict(s.get("solver", {}))
    method = solver_opts.pop("method", "ipopt")
    prob = build_problem(study.pump, variables, objective, res_c, sag_c, solver_opts, method)
    try:
        return _run(study, prob, variables, objective, res_c, sag_c, ver_cfg)
    finally:
        prob.close()


def _run(study, prob, variables, objective, res_c, sag_c, ver_cfg) -> StudyResult:
    s = study.settings
    t0 = time.perf_counter()
    res = optimise(prob, grid_per_axis=ver_cfg["grid_per_axis"], starts=ver_cfg["multistart"],
                   with_scipy=ver_cfg["scipy"])
    sol = res.solution
    unit = objective_unit(objective.quantity)
    summary = {"study": study.name, "kind": study.kind, "title": study.title,
               "reproduces": study.reproduces, "objective": objective.describe(),
               "objective_unit": UNITS[unit], "optimum": res.optimum(prob.build_time_s)}
    texts = {f"{prob.method}.log" if prob.method != "ipopt" else "ipopt.log": sol.log}
    if not res.success:
        summary["success"] = False
        texts["notes.md"] = (f"# {study.title}\n\n{prob.method} failed: return status "
                             f"`{sol.status}` after {sol.iterations} iterations. No optimum is "
                             f"reported; see {next(iter(texts))}.\n")
        return StudyResult(summary=summary, texts=texts, exit_status=3)
    summary["success"] = True
    baseline_value = float(prob.evaluate(prob.z0[:, None])[0])
    summary["baseline_objective"] = baseline_value
    summary["verification"] = res.verification()
    tables = {"variables": variables_frame(res)}
    figures = {}
    notes = [f"# {study.title}\n", f"{study.description or ''}\n",
             f"Objective: {objective.describe()} ({UNITS[unit]}); baseline value "
             f"{baseline_value:.6g}, optimum {sol.objective:.6g} after {sol.iterations} "
             f"{'IPOPT' if prob.method == 'ipopt' else prob.method} iterations ({sol.status}; "
             "wall times in summary.json, `optimum.solve_time_s` and `build_time_s`).\n",
             verification_text(res)]

    if any(v.tie for v in variables):
        summary["tied"] = tied_values(prob, sol)
        notes.append(tie_text(study, prob, res))

    if res_c is not None or sag_c is not None:
        check = resonance_check(prob, sol.z)
        if sag_c is not None:
            check["sag_m"] = float(prob.sag_function(sol.z, prob.q()))
            check["max_sag_m"] = sag_c.max_sag_m
            k = prob.g_kinds.index("sag")
            # g = sag / sag_max <= 1: dF*/d(sag_max) = -lam_g f_scale / sag_max (envelope)
            check["sag_limit_derivative_per_m"] = float(-sol.lam_g[k] * prob.f_scale
                                                        / sag_c.max_sag_m)
        check["price"] = constraint_prices(study, variables, objective, res_c, sag_c,
                                           sol.objective)
        summary["constraints"] = check
        tables["frequencies"] = pd.DataFrame({
            "mode": np.arange(1, 7), "omega_rad_s": check["natural_frequencies_rad_s"],
            "omega_rpm": np.asarray(check["natural_frequencies_rad_s"]) * RPM,
            "dominant_dof": check["dominant_dof"]})
        notes.append(constraint_text(check, res_c, sag_c))

    curve_cfg = s.get("curves", [])
    for k, c in enumerate(curve_cfg):
        j = _variable_index(study, variables, c["variable"], f"curves[{k}].variable")
        frame = curve(prob, sol.z, j, int(c.get("points", 201)))
        v = variables[j]
        col = f"{v.name}_{_param_unit(v.parameter)}"
        frame = frame.rename(columns={v.name: col, "objective": f"objective_{unit}"})
        extra = _curve_extras(prob, frame, j, sol.z)
        frame = pd.concat([frame, extra], axis=1)
        fig_no = PAPER_FIGURES.get(s.get("paper"), {}).get(v.parameter)
        name = (f"fig{fig_no}_{v.target}_{v.parameter}" if fig_no
                else f"curve_{v.target}_{v.parameter}")
        tables[name] = frame
        figures[name] = _curve_figure(study, prob, res, j, frame, col, unit, res_c, sag_c)
        notes.append(curve_text(study, res, j, frame, col, unit, name))

    if s.get("paper"):
        rows, extra_note = paper_rows(study, prob, res, s["paper"])
        tables["paper_comparison"] = comparison_frame(rows)
        summary["paper_comparison"] = {"rows": len(rows),
                                       "pass": sum(r["status"] == "pass" for r in rows),
                                       "miss": sum(r["status"] == "miss" for r in rows)}
        notes.append(extra_note)

    if s.get("compare"):
        paper_z = paper_design_z(study, prob, variables, sol.z)
        summary["paper_design"] = dict(zip([v.name for v in variables],
                                           prob.values(paper_z).tolist()))
        paper_ref = float(prob.evaluate(paper_z[:, None])[0])
        alt_rows = [_alternative(study, variables, spec, k, paper_z, res_c, sag_c,
                                 ver_cfg["grid_per_axis"], ver_cfg["multistart"])
                    for k, spec in enumerate(s["compare"])]
        alt_rows.insert(0, {"name": "paper objective", "objective": objective.describe(),
                            "unit": UNITS[unit], "status": sol.status, "success": True,
                            "baseline": baseline_value, "paper_design": paper_ref,
                            "optimum": sol.objective,
                            **{f"opt:{v.name}": x for v, x in zip(variables, sol.values)},
                            "active_bounds": "; ".join(f"{a['variable']}={a['bound']}"
                                                       for a in res.active_bounds()),
                            "paper_design_over_optimum": paper_ref / sol.objective,
                            "paper_design_over_baseline": paper_ref / baseline_value,
                            "optimum_over_baseline": sol.objective / baseline_value,
                            "kkt_residual": res.kkt["stationarity"],
                            "grid_gap": summary["verification"].get("grid", {}).get(
                                "ipopt_minus_grid"),
                            "scipy_rel_diff": summary["verification"].get("scipy", {}).get(
                                "objective_rel_diff"),
                            "iterations": sol.iterations, "verdict": "reference"})
        alt_rows[0]["verdict"] = "reference: " + verdict(alt_rows[0])
        alt = pd.DataFrame(alt_rows)
        tables["alternatives"] = alt
        summary["alternatives"] = alt.to_dict(orient="records")
        figures["alternatives"] = _alternatives_figure(study, alt)
        notes.append(alternatives_text(alt, variables, summary["paper_design"]))

    levers = levers_from(study)
    if levers:
        lev = lever_frame(study, prob, objective, levers)
        tables["levers"] = lev
        summary["levers"] = lev.to_dict(orient="records")
        notes.append(levers_text(lev))

    if sag_c is not None and any(v.tie for v in variables):
        notes.append(conclusion_text(prob, sol, baseline_value, summary["constraints"], sag_c,
                                     unit, tables.get("levers")))

    if s.get("sensitivity"):
        sens = sensitivity(prob, sol, unit)
        table = sensitivity_check(prob, sol, sens.to_frame(), res.fixed, unit)
        tables["sensitivity"] = table
        d = table[f"dE_dtheta_{unit}_per_unit"].to_numpy()
        fd = table[f"dE_dtheta_fd_resolve_{unit}_per_unit"].to_numpy()
        ok = np.isfinite(fd)
        rel = np.abs(d[ok] - fd[ok]) / np.maximum(np.abs(fd[ok]), 1e-12 * sol.objective)
        summary["sensitivity"] = {
            "method": "envelope theorem: gradient of f + lam_g^T g w.r.t. the data (CasADi AD)",
            "lam_p_agreement_rel": sens.lam_p_agreement,
            "fd_resolve_max_rel_diff": float(rel.max()) if rel.size else None,
            "elasticity": dict(zip(table["parameter"], table["elasticity"])),
        }
        shown = table[table["value"] != 0]
        figures["sensitivity"] = lambda path, t=shown: plot_sensitivity(
            list(t["parameter"]), list(t["elasticity"]), path,
            title=f"{study.title}\n{objective.describe()}; design re-optimised (envelope "
            "theorem)")
        notes.append(sensitivity_text(table, sol.objective, unit, rel, objective.quantity,
                                        model_harmonics(prob)))

    summary["run_time_s"] = time.perf_counter() - t0 + prob.build_time_s
    texts["notes.md"] = "\n".join(notes)
    return StudyResult(summary=summary, tables=tables, figures=figures, texts=texts)


# ---------------------------------------------------------------------------- curves and figures


def _param_unit(parameter: str) -> str:
    return {"kxx": "N_m", "kyy": "N_m", "kzz": "N_m", "ktx": "Nm_rad", "kty": "Nm_rad",
            "ktz": "Nm_rad"}.get(parameter, "m")


PARAM_SYMBOLS = {"kxx": "Kxx", "kyy": "Kyy", "kzz": "Kzz", "ktx": "Ktheta_x",
                 "kty": "Ktheta_y", "ktz": "Ktheta_z", "rx": "rx", "ry": "ry", "rz": "rz"}


def spring_list(indices) -> str:
    """``"spring 5"``, ``"springs 1-4"`` or ``"springs 1, 3"`` from 0-based spring indices.

    >>> spring_list([0, 1, 2, 3]), spring_list([4]), spring_list([0, 2])
    ('springs 1-4', 'spring 5', 'springs 1, 3')
    """
    n = sorted(i + 1 for i in indices)
    if len(n) == 1:
        return f"spring {n[0]}"
    if n == list(range(n[0], n[-1] + 1)):
        return f"springs {n[0]}-{n[-1]}"
    return "springs " + ", ".join(str(i) for i in n)


def _param_label(v: Variable, pump=None) -> str:
    """Axis label, e.g. ``"Kzz per spring, springs 1-4 (N/m)"``."""
    unit = {"N_m": "N/m", "Nm_rad": "N m/rad", "m": "m"}[_param_unit(v.parameter)]
    where = spring_list(pump.select(v.target)) if pump is not None else v.target
    sym = PARAM_SYMBOLS.get(v.parameter, v.parameter)
    if v.parameter in RIGIDITY_KEYS:
        tie = f" (tied: {v.describe_tie()})" if v.tie else ""
        return f"{sym} per spring, {where}{tie} ({unit})"
    return f"{sym} of {where} ({unit})"


def _curve_extras(prob, frame: pd.DataFrame, j: int, z_opt) -> pd.DataFrame:
    """Constraint quantities along a curve: highest/lowest natural frequency and sag."""
    from ..modal import modal_analysis

    out = {}
    if prob.resonance is None and prob.sag is None:
        return pd.DataFrame(out)
    v = prob.variables[j]
    z_col = v.scaled(frame.iloc[:, 0].to_numpy())
    zs = np.repeat(np.asarray(z_opt, float)[:, None], len(z_col), axis=1)
    zs[j] = z_col
    if prob.resonance is not None:
        w = []
        for k in range(zs.shape[1]):
            K, M = (np.asarray(x) for x in prob.km_function(zs[:, k], prob.q()))
            om = modal_analysis(K, M).omega_rad_s
            w.append(om.max() if prob.resonance.side == "below" else om.min())
        out["critical_natural_frequency_rad_s"] = w
    if prob.sag is not None:
        out["sag_m"] = np.asarray(prob.sag_function.map(zs.shape[1])(zs, prob.q())).ravel()
    return pd.DataFrame(out)


def _curve_figure(study, prob, res, j, frame, col, unit, res_c, sag_c):
    v = prob.variables[j]
    sol = res.solution
    ycol = f"objective_{unit}"
    panel = {"x": frame[col].to_numpy(), "y": frame[ycol].to_numpy(), "xlabel": _param_label(v, prob.pump),
             "optimum": (sol.values[j], sol.objective),
             "feasible": frame["feasible"].to_numpy().astype(bool),
             "delta": v.parameter in ("rx", "ry", "rz")}
    paper = study.settings.get("paper")
    if paper == "opt1" and v.parameter == "kzz":
        panel["paper"] = (published("opt1.kzz").value, published("opt1.energy_J").value)
        panel["paper_label"] = "paper: Kzz 18700 N/m, 0.245 J"
    elif paper == "opt2" and v.parameter == "rx":
        panel["paper"] = (published("opt2.rx5_m").value, published("opt2.energy_J").value)
        panel["paper_label"] = "paper: rx5 0.00413 m, 0.1934 J"
    if "critical_natural_frequency_rad_s" in frame:
        panel["twin"] = (frame["critical_natural_frequency_rad_s"].to_numpy(),
                         f"{'highest' if res_c.side == 'below' else 'lowest'} natural "
                         "frequency (rad/s)")
        panel["limit"] = (res_c.omega_rad_s, f"limit {res_c.omega_rad_s:.1f} rad/s")
    elif "sag_m" in frame:
        panel["twin"] = (frame["sag_m"].to_numpy(), "static z sag (m)")
        panel["limit"] = (sag_c.max_sag_m, f"sag limit {sag_c.max_sag_m:g} m")
    ylabel = f"{OBJECTIVE_LABELS.get(study.settings['objective'], study.settings['objective'])} ({UNITS[unit]})"
    if prob.objective.speeds and len(prob.objective.speeds) > 1:
        ylabel = f"{prob.objective.measure} {ylabel} over the band"
    title = f"{study.title}\nobjective against {v.name}, other variables at the optimum"
    return lambda path: plot_objective_curves([panel], ylabel, path, title=title)


def _alternatives_figure(study, alt: pd.DataFrame):
    ok = alt[alt["success"]]
    labels = [f"{r['name']}" for _, r in ok.iterrows()]
    series = {"baseline": [1.0] * len(ok),
              "paper's design": list(ok["paper_design_over_baseline"]),
              "this objective's optimum": list(ok["optimum_over_baseline"])}
    return lambda path: plot_alternatives(labels, series, path, "objective relative to the "
                                          "baseline pump (1 = baseline)",
                                          title=f"{study.title}")


# ---------------------------------------------------------------------------- paper and notes


def _opt1_rows(prob, res, names):
    """Optimisation 1: the paper's 0.245 J against the objective AT THE PAPER'S DESIGN.

    The published energies are truncated (FINDINGS.md s.5; the calibration study): 0.245 means
    [0.245, 0.246). The paper's design is Kzz = 18700 N/m on the target springs, every other
    variable at the pump's value ("does not depend on the other rigidities": its fmincon never
    moved them); it is evaluated through the same objective Function as the NLP. The true
    optimum of the box is a second, clearly labelled row.
    """
    sol = res.solution
    pub_e, pub_k = published("opt1.energy_J"), published("opt1.kzz")
    lo_e, hi_e = pub_e.value, pub_e.value + pub_e.unit_in_last_place
    interval = f"[{lo_e:g}, {hi_e:g})"
    j = names.index("suspension.kzz") if "suspension.kzz" in names else None
    rows = []
    z_paper = prob.z0.copy()
    if j is not None:
        z_paper[j] = prob.variables[j].scaled(pub_k.value)
    e_paper = float(prob.evaluate(z_paper[:, None])[0])
    design = ", ".join(f"{v.name} = {x:.6g}" for v, x in zip(prob.variables,
                                                               prob.values(z_paper)))

    def truncated_row(quantity, ours, note):
        row = comparison_row(quantity, pub_e, ours, tolerance=pub_e.unit_in_last_place
                             / pub_e.value, note=note)
        row["status"] = "pass" if lo_e <= ours < hi_e else "miss"
        return row

    rows.append(truncated_row(
        "opt1.energy_J: total energy at the paper's design (J)", e_paper,
        f"paper convention (FINDINGS.md s.5) at 361 rad/s, evaluated through the NLP objective "
        f"Function at the paper's design ({design}: Kzz = {pub_k.value:g} N/m, every other "
        f"rigidity at the baseline pump's value); the paper's energies are truncated "
        f"(FINDINGS.md s.5, calibration study), so 0.245 reads as the interval {interval} J: "
        f"pass = ours inside it (tolerance column: one unit of the last printed digit, "
        f"relative)"))
    act = res.active_bounds()
    act_txt = ", ".join(f"{a['variable']} at its {a['bound']} bound" for a in act)
    opt_txt = ", ".join(f"{v.name} = {x:.6g}" for v, x in zip(prob.variables, sol.values))
    rows.append(truncated_row(
        "opt1.true_minimum_J: true minimum of the rigidity box against the printed 0.245 J, "
        "beyond the paper (J)", sol.objective,
        f"what the paper missed: the IPOPT optimum of all {len(names)} rigidities ({opt_txt}; "
        f"active bounds: {act_txt}) is {sol.objective - e_paper:+.3e} J "
        f"({100 * (sol.objective / e_paper - 1):+.2f} %) from the paper's design and "
        f"{100 * (sol.objective / pub_e.value - 1):+.2f} % from the printed value, outside "
        f"{interval} J: the paper's fmincon left the other rigidities at the pump's values"))
    if j is not None:
        rows.append(comparison_row("opt1.kzz: optimal Kzz of springs 1-4 (N/m)",
                                   pub_k, sol.values[j],
                                   note=f"at the upper bound {prob.variables[j].upper:g} N/m"))
    text = ("## Paper comparison\n\n" + "\n".join(
        f"- {r['quantity']}: paper {r['paper']:g}, ours {r['ours']:.6g} "
        f"(rel. error {r['rel_error']:.2e}: {r['status']})" for r in rows) +
        f"\n\nThe paper's energies are truncated (FINDINGS.md s.5), so its 0.245 J means "
        f"{interval} J. At the paper's design ({design}) the objective is {e_paper:.5f} J, "
        f"inside that interval. The true minimum of the box is {sol.objective:.5f} J "
        f"({100 * (sol.objective / e_paper - 1):+.2f} % from the paper's design, "
        f"{100 * (sol.objective / pub_e.value - 1):+.2f} % from the printed 0.245 J), with "
        f"{act_txt}: what the paper missed, outside the "
        f"interval, so the paper's \"does not depend on the variation of the rigidity in the "
        f"other directions\" is fmincon never moving Kxx and Ktheta_y, not a flat objective. "
        "The `optimum` block of summary.json is this true optimum.\n")
    return rows, text


def paper_rows(study, prob, res, which: str):
    """Comparison rows with the published optimum, and a notes paragraph."""
    sol = res.solution
    names = [v.name for v in prob.variables]
    rows = []
    if which == "opt1":
        return _opt1_rows(prob, res, names)
    jx = names.index("shockloop.rx")
    rows.append(comparison_row("opt2.energy_J: minimum total energy (J)",
                               published("opt2.energy_J"), sol.objective, tolerance=0.001,
                               note="paper convention at 361 rad/s, spring 5 Kzz = 18700 N/m"))
    # flat valley: the rx interval whose energy is within the printed precision of 0.1934 J
    v = prob.variables[jx]
    Z = np.repeat(sol.z[:, None], 4001, axis=1)
    Z[jx] = np.linspace(0, 1, 4001)
    E = prob.evaluate(Z)
    half = published("opt2.energy_J").half_unit
    inside = v.value(Z[jx][E <= sol.objective + half])
    z_paper = sol.z.copy()
    z_paper[jx] = v.scaled(published("opt2.rx5_m").value)
    e_paper = float(prob.evaluate(z_paper[:, None])[0])
    dist = max(abs(inside.min() - sol.values[jx]), abs(inside.max() - sol.values[jx]))
    tol = dist / abs(published("opt2.rx5_m").value)
    rows.append(comparison_row(
        "opt2.rx5_m: optimal x position of spring 5 (m)", published("opt2.rx5_m"),
        sol.values[jx], tolerance=tol,
        note=(f"flat valley (FINDINGS.md s.6): E(rx5 = 0.00413 m) - E* = {e_paper - sol.objective:.2e}"
              f" J; every rx5 in [{inside.min():.5f}, {inside.max():.5f}] m gives E within the "
              f"printed half-unit ({half:g} J) of the minimum, which sets this tolerance")))
    text = ("## Paper comparison\n\n" + "\n".join(
        f"- {r['quantity']}: paper {r['paper']:g}, ours {r['ours']:.6g} "
        f"(rel. error {r['rel_error']:.2e}, tolerance {r['tolerance']:.3g}: {r['status']})"
        for r in rows) + f"\n\nOur rx5 = {sol.values[jx]:.5f} m against the paper's 0.00413 m: "
        f"the valley is flat, E at the paper's point is only {e_paper - sol.objective:.2e} J "
        "above our minimum, far below the printed precision of 0.1934 J, so fmincon's stopping "
        "tolerance explains the difference (FINDINGS.md s.6).\n")
    return rows, text


def verification_text(res: OptimisationResult) -> str:
    """Notes paragraph on the proof of the optimum."""
    v = res.verification()
    lines = ["## Verification\n"]
    if "kkt" in v:
        lines.append(f"- KKT (our own multipliers, scaled variables): stationarity "
                     f"{v['kkt']['stationarity_inf']:.2e}, primal infeasibility "
                     f"{v['kkt']['primal_infeasibility']:.2e}.")
    if "grid" in v:
        g = v["grid"]
        lines.append(f"- Grid of {g['points']} points ({g['per_axis']} per axis over the "
                     f"variables with an effect, {g['feasible']} feasible): best "
                     f"{g['best_objective']:.8g}, IPOPT minus grid {g['ipopt_minus_grid']:.2e}.")
    if "multistart" in v:
        m = v["multistart"]
        lines.append(f"- Multistart: {m['converged']}/{m['starts']} Sobol starts converged, best "
                     f"{m['best_objective']:.8g}, worst {m['worst_objective']:.8g}, variable "
                     f"spread {m['max_variable_spread_scaled']:.1e} (scaled).")
    if "scipy" in v:
        s = v["scipy"]
        lines.append(f"- scipy SLSQP: {s['objective']:.8g} ({s['message']}), relative "
                     f"difference {s['objective_rel_diff']:.1e}, variables within "
                     f"{s['max_variable_diff_scaled']:.1e} (scaled).")
    ne = [res.problem.variables[j].name for j in res.no_effect]
    if ne:
        lines.append(f"- No effect anywhere in the box (gradient exactly zero at 35 sample "
                     f"points): {', '.join(ne)}; reported at the pump's value.")
    act = res.active_bounds()
    if act:
        lines.append("- Active bounds: " + ", ".join(
            f"{a['variable']} at {a['bound']} (multiplier {a['multiplier']:.3e} per unit)"
            for a in act) + ".")
    return "\n".join(lines) + "\n"


def constraint_text(check: dict, res_c, sag_c) -> str:
    """Notes paragraph on the constraints: frequencies, limits, sag and their prices."""
    lines = ["## Constraints, checked by a full eigen-analysis\n"]
    om = ", ".join(f"{w:.2f} ({d})" for w, d in zip(check["natural_frequencies_rad_s"],
                                                    check["dominant_dof"]))
    lines.append(f"- Natural frequencies at the optimum: {om} rad/s.")
    if res_c is not None:
        lines.append(f"- Resonance: every frequency {res_c.side} {res_c.omega_rad_s:.2f} rad/s "
                     f"required; the {'highest' if res_c.side == 'below' else 'lowest'} is "
                     f"{check['closest_rad_s']:.3f} rad/s: "
                     f"{'satisfied' if check['satisfied'] else 'VIOLATED'}.")
    if sag_c is not None:
        active = check["sag_m"] >= sag_c.max_sag_m * (1 - ACTIVE_TOL)
        lines.append(f"- Static z sag {1e3 * check['sag_m']:.4f} mm (limit "
                     f"{1e3 * sag_c.max_sag_m:g} mm): "
                     f"{'ACTIVE' if active else 'inactive'}; envelope derivative of the optimum "
                     f"with respect to the limit {1e-3 * check['sag_limit_derivative_per_m']:+.4g}"
                     " per mm of extra sag allowed.")
    for name, p in check.get("price", {}).items():
        if p["change"] is not None:
            lines.append(f"- Price of the constraint: with the {name.replace('_', ' ')} the "
                         f"optimum changes by {p['change']:+.4g} (to {p['optimum']:.6g}).")
    return "\n".join(lines) + "\n"


def curve_text(study, res, j, frame, col, unit, name) -> str:
    """Notes paragraph of one curve figure: the paper's caption and claim, and ours."""
    v = res.problem.variables[j]
    y = frame[f"objective_{unit}"].to_numpy()
    x = frame[col].to_numpy()
    sol = res.solution
    paper = study.settings.get("paper")
    caption = claim = ""
    if paper == "opt1" and v.parameter == "kzz":
        caption = ("Figure 13 - Total energy (sum of kinetic and elastic potential energies) "
                   "variation with K_zz.")
        claim = ("minimum 0.245 J at the upper bound Kzz = 18700 N/m; no dependence on the "
                 "other rigidities; \"a quasi linear variation with K_zz\".")
        prob = res.problem
        lin = np.polyfit(x, y, 1)
        r2_lin = 1 - np.sum((y - np.polyval(lin, x)) ** 2) / np.sum((y - y.mean()) ** 2)
        mine = prob.pump.select(v.target)
        n_t = len(mine)
        k_rest = sum(prob.p0[prob.layout.spring_index(i, "kzz")]
                     for i in range(len(prob.pump.springs)) if i not in mine)
        kz = n_t * x + k_rest
        c = np.linalg.lstsq(np.vstack([1 / kz**2, np.ones_like(kz)]).T, y, rcond=None)[0]
        r2_inv = 1 - np.sum((y - np.vstack([1 / kz**2, np.ones_like(kz)]).T @ c) ** 2) / np.sum(
            (y - y.mean()) ** 2)
        z_pd = prob.z0.copy()
        z_pd[j] = v.scaled(published("opt1.kzz").value)
        e_pd = float(prob.evaluate(z_pd[:, None])[0])
        pub = published("opt1.energy_J")
        others = [a for a in res.active_bounds() if a["variable"] != v.name]
        extra = (f" Along the curve (other rigidities at the optimum: "
                 + ", ".join(f"{a['variable']} at its {a['bound']} bound" for a in others)
                 + f") E falls from {y[0]:.4f} J at {x[0]:g} N/m to {y[-1]:.5f} J at "
                 f"{x[-1]:g} N/m: not quasi-linear (straight-line R^2 = {r2_lin:.3f}) but close "
                 f"to a + b / Kz_total^2 (R^2 = {r2_inv:.5f}, Kz_total = {n_t} Kzz + "
                 f"{k_rest:g} N/m). The paper's design (Kzz = {published('opt1.kzz').value:g} "
                 f"N/m, every other rigidity at the baseline pump's value) gives {e_pd:.5f} J, "
                 f"inside the truncated reading [{pub.value:g}, "
                 f"{pub.value + pub.unit_in_last_place:g}) J of the paper's 0.245 J; our "
                 f"optimum {sol.objective:.5f} J ({100 * (sol.objective / e_pd - 1):+.2f} %) is "
                 "outside it. So the paper's \"no dependence on the other rigidities\" is its "
                 "fmincon never moving them: E does depend on Kxx and Ktheta_y, weakly, and the "
                 "box's true minimum has Kxx at its lower and Ktheta_y at its upper bound.")
    elif paper == "opt2" and v.parameter in ("rx", "ry"):
        caption = ("Figure 14 - Total energy (sum of kinetic and elastic potential energies) "
                   "variation with r_x for the fifth spring." if v.parameter == "rx" else
                   "(no paper figure) the same against r_y of the fifth spring.")
        claim = ("minimum 0.1934 J at rx5 = 0.00413 m" if v.parameter == "rx" else
                 "\"It was not found any variation of the total energy with the spring position "
                 "in the y direction\".")
        extra = (f" E ranges over [{y.min():.6f}, {y.max():.6f}] J; at the ends E - E* = "
                 f"{y[0] - sol.objective:.3e} J and {y[-1] - sol.objective:.3e} J.")
        if v.parameter == "ry":
            g = np.gradient(y, x)
            extra += (f" The slope at ry5 = {sol.values[j]:.2e} m is {g[np.argmin(np.abs(x - sol.values[j]))]:.1e} J/m"
                      " (zero by symmetry), so a gradient-based solver started at ry5 = 0 never "
                      "moves: the paper's \"no dependence\" is that stationary point, not a flat "
                      "function.")
    else:
        caption = f"(beyond the paper) objective against {v.name}, other variables at the optimum."
        claim = "none (not in the paper)."
        extra = (f" The objective ranges over [{y.min():.6g}, {y.max():.6g}] {UNITS[unit]} "
                 f"along {v.name} in [{x[0]:g}, {x[-1]:g}]; infeasible points: "
                 f"{int((frame['feasible'] == 0).sum())} of {len(frame)}.")
    return (f"## Figure {name}.png\n- Paper's caption: {caption}\n"
            f"- Paper's claim: {claim}\n- Ours: optimum {v.name} = {sol.values[j]:.6g}, "
            f"objective {sol.objective:.6g} {UNITS[unit]}.{extra}\n")


def alternatives_text(alt: pd.DataFrame, variables, paper_design: dict) -> str:
    """Notes paragraph of the alternatives figure: the verdict per objective, with numbers."""
    lines = ["## Figure alternatives.png: does the paper's design survive a physical "
             "objective?",
             "- Paper's caption: none (beyond the paper).",
             "- Paper's claim: stiffening Kzz (and moving the shockloop to rx5 ~ 4 mm) "
             "minimises pump vibration.",
             "- Paper's design judged here: " + ", ".join(
                 f"{k} = {v:.6g}" for k, v in paper_design.items()) + " (others at the pump's "
             "values).",
             "- Verdict rule: `irrelevant` if the objective's own optimum is < 1 % better than "
             "the baseline; else `survives` if the paper's design captures >= 90 % of the "
             "possible gain, `partly` if it improves on the baseline, `fails` if worse.",
             "- Ours (values relative to the baseline pump):"]
    for _, r in alt.iterrows():
        if not r["success"]:
            lines.append(f"  - {r['name']}: solve failed ({r['status']})")
            continue
        opt = ", ".join(f"{v.name} = {r[f'opt:{v.name}']:.6g}" for v in variables)
        lines.append(f"  - {r['name']} ({r['objective']}): optimum {r['optimum']:.5g} "
                     f"{r['unit']} ({r['optimum_over_baseline']:.3f} x baseline) at {opt}; "
                     f"the paper's design gives {r['paper_design']:.5g} {r['unit']} "
                     f"({r['paper_design_over_baseline']:.3f} x baseline, "
                     f"{r['paper_design_over_optimum']:.3f} x this optimum): {r['verdict']}.")
    return "\n".join(lines) + "\n"


def sensitivity_text(table, objective, unit, rel, quantity="", harmonics=()) -> str:
    """Notes paragraph of the sensitivity figure: elasticities sorted by size."""
    t = table[table["value"] != 0].copy()
    t = t.reindex(t["elasticity"].abs().sort_values(ascending=False).index)
    zero = [r["parameter"] for _, r in t.iterrows()
            if abs(r["elasticity"]) < 5e-4 and r["parameter"] in STRUCTURAL_ZEROS]
    lines = ["## Figure sensitivity.png: sensitivity of the optimal objective to the pump data",
             "- Paper's caption: none (beyond the paper).",
             "- Paper's claim: none.",
             f"- Ours: E* = {objective:.6g} {UNITS[unit]}; elasticities (percent change of E* per "
             "+1 % of the datum, design variables re-optimised, by the envelope theorem): " +
             "; ".join(f"{r['parameter']} {r['elasticity']:+.3f}" for _, r in t.iterrows()) +
             f". Checked against finite-difference re-solves: max relative difference "
             f"{rel.max() if rel.size else float('nan'):.1e}.",
             "- What this is: dE*/dtheta, the sensitivity of the optimal objective value; it "
             "is not the shift of the optimal design variables (which the envelope theorem "
             "does not give; the finite-difference re-solves in sensitivity.csv check "
             "dE*/dtheta only)."]
    notes = []
    if "excitation.rod_length" in zero and tuple(harmonics) == (1,):
        notes.append("excitation.rod_length: the excitation is the first harmonic only "
                     "(F1 = m_r R Omega^2), in which the rod length does not appear")
    if "gravity" in zero and not quantity.startswith("paper_"):
        notes.append("gravity: the objective is dynamic only (the static sag under gravity "
                     "does not enter it), so g cannot change it")
    if notes:
        lines.append("- Zero by construction, not by physics: " + "; ".join(notes) + ".")
    return "\n".join(lines) + "\n"


STRUCTURAL_ZEROS = ("excitation.rod_length", "gravity")


def model_harmonics(prob) -> tuple:
    """The excitation harmonics of the problem's model."""
    from ..assembly import model_for

    return tuple(model_for(prob.pump).harmonics)

