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
    ``[{target, parameter, lower, upper}]``: ``parameter`` (``kxx .. rz``) of every spring of
    ``target`` (a spring name or group).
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
``sensitivity``
    true: derivatives of the optimum with respect to the mass, inertia and excitation data.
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

from ..config import SPEEDS_SCHEMA, SPRING_PARAMETERS, Study, _num, _obj
from ..energy import ENERGY_OUTPUTS
from ..errors import StudyError
from ..optimise import (Objective, OptimisationResult, ResonanceConstraint,
                        SagConstraint, Variable, build_problem, curve, no_effect_variables,
                        optimise,
                        resonance_check, sensitivity)
from ..paper import published
from ..plotting import plot_alternatives, plot_objective_curves, plot_sensitivity
from ..results import StudyResult, comparison_frame, comparison_row

OBJECTIVE_SCHEMA = {"type": "string", "enum": list(ENERGY_OUTPUTS),
                    "x-expected": "one of " + ", ".join(ENERGY_OUTPUTS)}
MEASURE_SCHEMA = {"type": "string", "enum": ["worst", "mean"]}
SPEED_SCHEMA = _num("a speed in rad/s > 0", exclusiveMinimum=0, maximum=1e5)
VARIABLE_SCHEMA = _obj(
    {"target": {"type": "string", "minLength": 1},
     "parameter": {"type": "string", "enum": list(SPRING_PARAMETERS)},
     "lower": _num(), "upper": _num()},
    ("target", "parameter", "lower", "upper"))
SETTINGS = {
    "objective": OBJECTIVE_SCHEMA,
    "speed": SPEED_SCHEMA,
    "speeds": SPEEDS_SCHEMA,
    "measure": MEASURE_SCHEMA,
    "variables": {"type": "array", "items": VARIABLE_SCHEMA, "minItems": 1, "maxItems": 20,
                  "x-expected": "a list of {target, parameter, lower, upper}"},
    "constraints": _obj({
        "resonance": _obj({
            "band_rad_s": {"type": "array", "items": _num(minimum=0), "minItems": 2,
                           "maxItems": 2, "x-expected": "[lower, upper] in rad/s"},
            "margin": _num("a relative margin >= 0", minimum=0, maximum=10),
            "side": {"type": "string", "enum": ["below", "above"]}},
            ("band_rad_s", "side")),
        "max_sag_m": _num("a sag limit in metres > 0", exclusiveMinimum=0, maximum=1),
    }),
    "verification": _obj({
        "grid_per_axis": {"type": "integer", "minimum": 0, "maximum": 2001},
        "multistart": {"type": "integer", "minimum": 0, "maximum": 256},
        "scipy": {"type": "boolean"}}),
    "curves": {"type": "array", "minItems": 1, "items": _obj(
        {"variable": {"type": "string", "minLength": 1},
         "points": {"type": "integer", "minimum": 3, "maximum": 100000}}, ("variable",))},
    "compare": {"type": "array", "minItems": 1, "items": _obj(
        {"name": {"type": "string", "minLength": 1}, "objective": OBJECTIVE_SCHEMA,
         "speed": SPEED_SCHEMA, "speeds": SPEEDS_SCHEMA, "measure": MEASURE_SCHEMA},
        ("name", "objective"))},
    "paper_design": {"type": "array", "minItems": 1, "items": _obj(
        {"variable": {"type": "string", "minLength": 1}, "value": _num()},
        ("variable", "value")),
        "x-expected": "a list of {variable, value}: the paper's recommended design"},
    "sensitivity": {"type": "boolean"},
    "paper": {"type": "string", "enum": ["opt1", "opt2"]},
    "solver": _obj({"method": {"type": "string", "enum": ["ipopt", "sqpmethod"]},
                    "max_iter": {"type": "integer", "minimum": 0, "maximum": 100000},
                    "tol": _num(exclusiveMinimum=0, maximum=1)}),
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
    out, seen = [], set()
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
        out.append(Variable(raw["target"], raw["parameter"], lo, hi))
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

    if res_c is not None or sag_c is not None:
        check = resonance_check(prob, sol.z)
        if sag_c is not None:
            check["sag_m"] = float(prob.sag_function(sol.z, prob._q()))
            check["max_sag_m"] = sag_c.max_sag_m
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
            title=f"{study.title}\nsensitivity of the optimum to the pump data")
        notes.append(sensitivity_text(table, sol.objective, unit, rel))

    summary["run_time_s"] = time.perf_counter() - t0 + prob.build_time_s
    texts["notes.md"] = "\n".join(notes)
    return StudyResult(summary=summary, tables=tables, figures=figures, texts=texts)


# ---------------------------------------------------------------------------- curves and figures


def _param_unit(parameter: str) -> str:
    return {"kxx": "N_m", "kyy": "N_m", "kzz": "N_m", "ktx": "Nm_rad", "kty": "Nm_rad",
            "ktz": "Nm_rad"}.get(parameter, "m")


def _param_label(v: Variable) -> str:
    unit = {"N_m": "N/m", "Nm_rad": "N m/rad", "m": "m"}[_param_unit(v.parameter)]
    return f"{v.parameter} of {v.target} ({unit})"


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
            K, M = (np.asarray(x) for x in prob.km_function(zs[:, k], prob._q()))
            om = modal_analysis(K, M).omega_rad_s
            w.append(om.max() if prob.resonance.side == "below" else om.min())
        out["critical_natural_frequency_rad_s"] = w
    if prob.sag is not None:
        out["sag_m"] = np.asarray(prob.sag_function.map(zs.shape[1])(zs, prob._q())).ravel()
    return pd.DataFrame(out)


def _curve_figure(study, prob, res, j, frame, col, unit, res_c, sag_c):
    v = prob.variables[j]
    sol = res.solution
    ycol = f"objective_{unit}"
    panel = {"x": frame[col].to_numpy(), "y": frame[ycol].to_numpy(), "xlabel": _param_label(v),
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


def paper_rows(study, prob, res, which: str):
    """Comparison rows with the published optimum, and a notes paragraph."""
    sol = res.solution
    names = [v.name for v in prob.variables]
    rows = []
    if which == "opt1":
        rows.append(comparison_row("opt1.energy_J: minimum total energy (J)",
                                   published("opt1.energy_J"), sol.objective, tolerance=0.005,
                                   note="paper convention (FINDINGS.md s.5) at 361 rad/s; the "
                                   "paper's value reads as truncated (FINDINGS.md s.5)"))
        j = names.index("suspension.kzz") if "suspension.kzz" in names else None
        if j is not None:
            rows.append(comparison_row("opt1.kzz: optimal Kzz of springs 1-4 (N/m)",
                                       published("opt1.kzz"), sol.values[j],
                                       note="at the upper bound 18700 N/m"))
        text = "## Paper comparison\n\n" + "\n".join(
            f"- {r['quantity']}: paper {r['paper']:g}, ours {r['ours']:.6g} "
            f"(rel. error {r['rel_error']:.2e}, tolerance {r['tolerance']:g}: {r['status']})"
            for r in rows) + "\n"
        return rows, text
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
        lines.append(f"- Static z sag {1e3 * check['sag_m']:.4f} mm (limit "
                     f"{1e3 * sag_c.max_sag_m:g} mm).")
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
        lin = np.polyfit(x, y, 1)
        r2_lin = 1 - np.sum((y - np.polyval(lin, x)) ** 2) / np.sum((y - y.mean()) ** 2)
        kz = 4 * x + 7490.0
        c = np.linalg.lstsq(np.vstack([1 / kz**2, np.ones_like(kz)]).T, y, rcond=None)[0]
        r2_inv = 1 - np.sum((y - np.vstack([1 / kz**2, np.ones_like(kz)]).T @ c) ** 2) / np.sum(
            (y - y.mean()) ** 2)
        extra = (f" Along the curve E falls from {y[0]:.4f} J at {x[0]:g} N/m to {y[-1]:.4f} J at "
                 f"{x[-1]:g} N/m: not quasi-linear (straight-line R^2 = {r2_lin:.3f}) but close "
                 f"to a + b / Kz_total^2 (R^2 = {r2_inv:.5f}, Kz_total = 4 Kzz + 7490 N/m).")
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


def sensitivity_text(table, objective, unit, rel) -> str:
    """Notes paragraph of the sensitivity figure: elasticities sorted by size."""
    t = table[table["value"] != 0].copy()
    t = t.reindex(t["elasticity"].abs().sort_values(ascending=False).index)
    lines = ["## Figure sensitivity.png: sensitivity of the optimum to the pump data",
             "- Paper's caption: none (beyond the paper).",
             "- Paper's claim: none.",
             f"- Ours: E* = {objective:.6g} {UNITS[unit]}; elasticities (percent change of E* per "
             "+1 % of the datum, design variables re-optimised, by the envelope theorem): " +
             "; ".join(f"{r['parameter']} {r['elasticity']:+.3f}" for _, r in t.iterrows()) +
             f". Checked against finite-difference re-solves: max relative difference "
             f"{rel.max() if rel.size else float('nan'):.1e}."]
    return "\n".join(lines) + "\n"

