"""The numbers of an ``optimise`` study: solve, prove, and every table beside it.

:func:`compute` returns an :class:`OptimiseRun` (numbers and frames, no prose, no figures);
the runner :mod:`casadi_model.studies.optimise` turns it into a ``StudyResult`` with the
figures of :mod:`casadi_model.optimise.figures` and the notes of
:mod:`casadi_model.notes.optimise`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd

from ..errors import StudyError
from ..modal import eigenmodes
from ..paper import published
from ..pump import Study
from ..results import comparison_frame
from .constraints import SagConstraint
from .labels import UNITS, param_unit, spring_list, symbol
from .objectives import objective_at
from .paper_rows import paper_rows
from .problem import Problem, build_problem
from .result import OptimisationResult, optimise
from .robust import RobustProblem, build_for, robust_check, robust_optimise
from .sensitivity import sensitivity
from .settings import (
    OptimiseSettings,
    compare_objectives,
    objective_unit,
    variable_index,
)
from .transient_constraint import (
    DENSE_FACTOR,
    TIGHTEN_ROUNDS,
    dense_transient,
    point_report,
    tightened_bounds,
)
from .verify import ACTIVE_TOL, curve, no_effect_variables, resonance_check

PAPER_FIGURES = {"opt1": {"kzz": 13}, "opt2": {"rx": 14, "ry": 14}}  # curve file names figNN_
RPM = 60.0 / (2 * np.pi)
STRUCTURAL_ZEROS = ("excitation.rod_length", "gravity")


@dataclass
class CurveResult:
    """Objective against one variable (the others at the optimum), with computed facts."""

    name: str
    index: int
    frame: pd.DataFrame
    column: str
    facts: dict = field(default_factory=dict)


@dataclass
class SensitivityResult:
    """Envelope-theorem derivatives checked by finite-difference re-solves."""

    table: pd.DataFrame
    fd_rel_diff: np.ndarray
    lam_p_agreement: float
    harmonics: tuple


@dataclass
class ClearanceResult:
    """The clearance during start and stop at the optimum, verified by re-simulation.

    ``points``: per point the dense (CVODES) and the NLP's sampled maximum, margin, active
    samples and multipliers; ``reference``: the same re-simulation of the optimum without the
    transient constraint (``reference_values``, ``reference_objective``); ``rounds``: bound
    tightenings after a dense peak exceeded a gap; ``discretisation_error_m``: the largest
    difference of the NLP's excursions from CVODES at the NLP's samples.
    """

    points: dict
    reference: dict
    reference_values: dict
    reference_objective: float | None
    rounds: int
    discretisation_error_m: float
    holds: bool
    settings: dict
    verify_time_s: float
    t_s: np.ndarray | None = None
    excursion: np.ndarray | None = None
    reference_excursion: np.ndarray | None = None
    gaps_m: tuple = ()


@dataclass
class OptimiseRun:
    """Everything an optimise study computed (numbers only)."""

    study: Study
    settings: OptimiseSettings
    problem: Problem
    result: OptimisationResult
    unit: str
    baseline_value: float | None = None
    constraints: dict | None = None
    curves: list = field(default_factory=list)
    paper_rows: list | None = None
    paper_facts: dict | None = None
    paper_design: dict | None = None
    alternatives: pd.DataFrame | None = None
    levers: pd.DataFrame | None = None
    lever_summary: dict | None = None
    sensitivity: SensitivityResult | None = None
    tied: dict = field(default_factory=dict)
    robust_check: dict | None = None
    run_time_s: float = 0.0
    clearance: ClearanceResult | None = None

    @property
    def about_paper(self) -> bool:
        """True when the study reproduces the paper (``reproduces:`` or ``paper:`` set)."""
        return bool(self.study.reproduces or self.study.settings.get("paper"))

    @property
    def has_paper_design(self) -> bool:
        """True when ``paper_design`` names a design (else the alternatives judge the optimum)."""
        return bool(self.study.settings.get("paper_design"))


# ---------------------------------------------------------------------------- tables


def variables_frame(res: OptimisationResult) -> pd.DataFrame:
    """One row per variable: bounds, pump value, optimum, scaled, active bound, no effect."""
    prob, sol = res.problem, res.solution
    act = {a["variable"]: a["bound"] for a in res.active_bounds()}
    pump_values = prob.pump_values()
    return pd.DataFrame(
        [
            {
                "variable": v.name,
                "lower": v.lower,
                "upper": v.upper,
                "pump_value": pump_values[j],
                "optimum": sol.values[j],
                "optimum_scaled": sol.z[j],
                "active_bound": act.get(v.name, ""),
                "tie": v.describe_tie(),
                "no_effect": int(j in res.no_effect),
            }
            for j, v in enumerate(prob.variables)
        ]
    )


def tied_values(prob, sol) -> dict:
    """``{"<target>.<key>": value}`` of every tied rigidity at the optimum."""
    return {
        f"{v.target}.{par}": float(f * x)
        for v, x in zip(prob.variables, sol.values)
        for par, f in v.tie
    }


def lever_frame(study, prob, objective, levers) -> pd.DataFrame:
    """One row per lever (and the baseline): each objective's value and ratio to baseline."""
    objs = [("study objective", objective)] + compare_objectives(study)
    rows = []
    for change in [None] + list(levers):
        if change is None:
            row = {
                "change": "baseline pump",
                "target": "",
                "parameter": "",
                "pump_value": np.nan,
                "value": np.nan,
            }
        else:
            t, par, val = change
            springs = prob.pump.select(t)
            before = prob.p0[prob.layout.spring_index(springs[0], par)]
            row = {
                "change": f"{symbol(par)} of {spring_list(springs)} {before:g} -> {val:g}",
                "target": t,
                "parameter": par,
                "pump_value": before,
                "value": val,
            }
        for name, obj in objs:
            row[f"{name} [{UNITS[objective_unit(obj.quantity)]}]"] = objective_at(
                prob.pump, obj, [] if change is None else [change]
            )
        rows.append(row)
    frame = pd.DataFrame(rows)
    for name, obj in objs:
        col = f"{name} [{UNITS[objective_unit(obj.quantity)]}]"
        frame[f"{name} / baseline"] = frame[col] / frame[col].iloc[0]
    return frame


def lever_summary(frame: pd.DataFrame) -> dict:
    """Per objective of a lever frame: ``{name: {unit, column, largest, by_parameter}}``.

    ``largest``: row index of the largest single fall (0 when there is no lever);
    ``by_parameter``: the largest change in percent per rigidity, largest first.
    """
    out = {}
    for name in [c[: -len(" / baseline")] for c in frame.columns if c.endswith(" / baseline")]:
        vcol = next(
            c for c in frame.columns if c.startswith(name + " [") and not c.endswith("/ baseline")
        )
        ratio = frame[f"{name} / baseline"].to_numpy()
        by_par = {}
        for i in range(1, len(frame)):
            par = frame["parameter"].iloc[i]
            d = 100 * (ratio[i] - 1)
            by_par[par] = d if abs(d) > abs(by_par.get(par, 0.0)) else by_par.get(par, 0.0)
        out[name] = {
            "unit": vcol[len(name) + 2 : -1],
            "column": vcol,
            "largest": 1 + int(np.argmin(ratio[1:])) if len(ratio) > 1 else 0,
            "by_parameter": sorted(by_par.items(), key=lambda kv: -abs(kv[1])),
        }
    return out


# ---------------------------------------------------------------------------- constraints


def _price_entry(sol, optimum: float) -> dict:
    return {
        "optimum": sol.objective if sol.success else None,
        "change": sol.objective - optimum if sol.success else None,
        "status": sol.status,
    }


def sag_price(prob: Problem, fixed: dict, optimum: float, z0=None) -> dict:
    """The sag limit relaxed 1 % on the built NLP: ``sag / sag_max <= 1.01`` (no rebuild)."""
    ubg = prob.ubg.copy()
    ubg[prob.g_kinds.index("sag")] = 1.01
    return _price_entry(prob.solve(z0=z0, fixed=fixed, ubg=ubg), optimum)


def constraint_prices(
    settings: OptimiseSettings,
    study,
    optimum: float,
    z_start=None,
    prob: Problem | None = None,
    fixed: dict | None = None,
) -> dict:
    """Change of the optimum when each constraint limit is relaxed by 1 % (re-solved).

    Resonance ``below``: limit frequency raised 1 % (``above``: lowered 1 %); sag: limit
    raised 1 % (on ``prob`` itself when given, with its ``fixed`` variables). A negative change
    means the constraint costs that much.
    """
    res_c, sag_c = settings.resonance, settings.sag
    cases = []
    if res_c is not None:
        f = 1.01 if res_c.side == "below" else 0.99
        cases.append(
            (
                "resonance_limit_relaxed_1pct",
                replace(res_c, omega_rad_s=res_c.omega_rad_s * f),
                sag_c,
            )
        )
    if sag_c is not None and prob is None:
        cases.append(("sag_limit_relaxed_1pct", res_c, SagConstraint(sag_c.max_sag_m * 1.01)))
    out = {}
    for name, r, sg in cases:
        other = build_for(
            study.pump,
            settings.variables,
            settings.objective,
            r,
            sg,
            settings.solver,
            settings.method,
            settings.transient,
        )
        try:
            none = no_effect_variables(other)
            out[name] = _price_entry(
                other.solve(z0=z_start, fixed={j: float(other.z0[j]) for j in none}), optimum
            )
        finally:
            other.close()
    if sag_c is not None and prob is not None:
        out["sag_limit_relaxed_1pct"] = sag_price(prob, fixed or {}, optimum, z_start)
    return out


def constraint_check(run: OptimiseRun) -> dict:
    """Frequencies, sag, the sag limit's envelope derivative and the 1 % prices at the optimum."""
    prob, sol, sag_c = run.problem, run.result.solution, run.settings.sag
    check = resonance_check(prob, sol.z)
    if sag_c is not None:
        check["sag_m"] = float(prob.sag_function(sol.z, prob.q()))
        check["max_sag_m"] = sag_c.max_sag_m
        k = prob.g_kinds.index("sag")
        # g = sag / sag_max <= 1: dF*/d(sag_max) = -lam_g f_scale / sag_max (envelope)
        check["sag_limit_derivative_per_m"] = float(-sol.lam_g[k] * prob.f_scale / sag_c.max_sag_m)
        check["sag_active"] = bool(check["sag_m"] >= sag_c.max_sag_m * (1 - ACTIVE_TOL))
    transient = run.settings.transient is not None  # its NLP's bounds may be tightened:
    check["price"] = constraint_prices(  # rebuild for the price
        run.settings,
        run.study,
        sol.objective,
        sol.z if transient else None,
        None if transient else prob,
        run.result.fixed,
    )
    return check


def frequencies_frame(check: dict) -> pd.DataFrame:
    """The natural frequencies at the optimum (rad/s and rpm) with their dominant DOF."""
    return pd.DataFrame(
        {
            "mode": np.arange(1, 7),
            "omega_rad_s": check["natural_frequencies_rad_s"],
            "omega_rpm": np.asarray(check["natural_frequencies_rad_s"]) * RPM,
            "dominant_dof": check["dominant_dof"],
        }
    )


# ---------------------------------------------------------------------------- curves


def curve_extras(prob, frame: pd.DataFrame, j: int, z_opt) -> pd.DataFrame:
    """Constraint quantities along a curve: highest/lowest natural frequency and sag."""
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
            om = eigenmodes(K, M).omega_rad_s
            w.append(om.max() if prob.resonance.side == "below" else om.min())
        out["critical_natural_frequency_rad_s"] = w
    if prob.sag is not None:
        out["sag_m"] = np.asarray(prob.sag_function.map(zs.shape[1])(zs, prob.q())).ravel()
    return pd.DataFrame(out)


def opt1_curve_facts(prob, res, j: int, x, y) -> dict:
    """Fig. 13: straight-line and ``a + b / Kz_total^2`` fits, the energy at the paper's design."""
    v = prob.variables[j]
    lin = np.polyfit(x, y, 1)
    r2_lin = 1 - np.sum((y - np.polyval(lin, x)) ** 2) / np.sum((y - y.mean()) ** 2)
    mine = prob.pump.select(v.target)
    k_rest = sum(
        prob.p0[prob.layout.spring_index(i, "kzz")]
        for i in range(len(prob.pump.springs))
        if i not in mine
    )
    kz = len(mine) * x + k_rest
    basis = np.vstack([1 / kz**2, np.ones_like(kz)]).T
    c = np.linalg.lstsq(basis, y, rcond=None)[0]
    r2_inv = 1 - np.sum((y - basis @ c) ** 2) / np.sum((y - y.mean()) ** 2)
    z_pd = prob.z0.copy()
    z_pd[j] = v.scaled(published("opt1.kzz").value)
    return {
        "r2_linear": float(r2_lin),
        "r2_inverse_square": float(r2_inv),
        "n_target": len(mine),
        "k_rest": float(k_rest),
        "e_paper_design": float(prob.evaluate(z_pd[:, None])[0]),
        "others": [a for a in res.active_bounds() if a["variable"] != v.name],
    }


def curve_facts(run: OptimiseRun, j: int, x, y) -> dict:
    """The computed facts a curve's note quotes (fits and slopes of the paper's figures)."""
    v, which = run.problem.variables[j], run.study.settings.get("paper")
    if which == "opt1" and v.parameter == "kzz":
        return opt1_curve_facts(run.problem, run.result, j, x, y)
    if which == "opt2" and v.parameter == "ry":
        x_opt = run.result.solution.values[j]
        return {"slope_at_optimum": float(np.gradient(y, x)[np.argmin(np.abs(x - x_opt))])}
    return {}


def curves(run: OptimiseRun) -> list[CurveResult]:
    """Every ``curves`` entry: the frame (objective, feasibility, constraint quantities)."""
    prob, sol, unit = run.problem, run.result.solution, run.unit
    out = []
    for k, c in enumerate(run.study.settings.get("curves", [])):
        j = variable_index(run.study, prob.variables, c["variable"], f"curves[{k}].variable")
        v = prob.variables[j]
        col = f"{v.name}_{param_unit(v.parameter)}"
        frame = curve(prob, sol.z, j, int(c.get("points", 201)))
        frame = frame.rename(columns={v.name: col, "objective": f"objective_{unit}"})
        frame = pd.concat([frame, curve_extras(prob, frame, j, sol.z)], axis=1)
        fig_no = PAPER_FIGURES.get(run.study.settings.get("paper"), {}).get(v.parameter)
        name = (
            f"fig{fig_no}_{v.target}_{v.parameter}" if fig_no else f"curve_{v.target}_{v.parameter}"
        )
        facts = curve_facts(run, j, frame[col].to_numpy(), frame[f"objective_{unit}"].to_numpy())
        out.append(CurveResult(name, j, frame, col, facts))
    return out


# ---------------------------------------------------------------------------- alternatives


def verdict(row: dict) -> str:
    """Does the reference design survive this objective?

    With ``gain = baseline - optimum`` the improvement this objective allows and
    ``captured = (baseline - reference design) / gain``: ``irrelevant`` when the optimum is less
    than 1 % better than the baseline (the variables hardly matter), ``survives`` when the
    reference design captures at least 90 % of the gain, ``partly`` when it improves on the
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


def paper_design_z(study, prob, default_z) -> np.ndarray:
    """Scaled variables of ``paper_design`` (unlisted variables at the pump's values)."""
    spec = study.settings.get("paper_design")
    if not spec:
        return np.asarray(default_z, float)
    z = prob.z0.copy()
    for k, item in enumerate(spec):
        j = variable_index(study, prob.variables, item["variable"], f"paper_design[{k}].variable")
        v = prob.variables[j]
        if not v.lower <= item["value"] <= v.upper:
            raise StudyError(
                study.source,
                f"paper_design[{k}].value",
                f"a value within the bounds [{v.lower:g}, {v.upper:g}]",
                item["value"],
            )
        z[j] = v.scaled(item["value"])
    return z


def alternative_row(
    name, objective, res: OptimisationResult, base: float, paper_val: float
) -> dict:
    """One row of ``alternatives.csv``: baseline, reference design and own optimum."""
    sol, variables = res.solution, res.problem.variables
    row = {
        "name": name,
        "objective": objective.describe(),
        "unit": UNITS[objective_unit(objective.quantity)],
        "status": sol.status,
        "success": res.success,
        "baseline": base,
        "paper_design": paper_val,
    }
    if not res.success:
        return row
    ver = res.verification()
    row.update(
        {
            "optimum": sol.objective,
            **{f"opt:{v.name}": x for v, x in zip(variables, sol.values)},
            "active_bounds": "; ".join(
                f"{a['variable']}={a['bound']}" for a in res.active_bounds()
            ),
            "paper_design_over_optimum": paper_val / sol.objective,
            "paper_design_over_baseline": paper_val / base,
            "optimum_over_baseline": sol.objective / base,
            "kkt_residual": res.kkt["stationarity"],
            "grid_gap": ver.get("grid", {}).get("ipopt_minus_grid"),
            "scipy_rel_diff": ver.get("scipy", {}).get("objective_rel_diff"),
            "iterations": sol.iterations,
        }
    )
    row["verdict"] = verdict(row)
    return row


def alternative(run: OptimiseRun, name: str, objective, paper_z) -> dict:
    """Optimise one alternative objective over the same variables and constraints."""
    st = run.settings
    prob = build_problem(
        run.study.pump, st.variables, objective, st.resonance, st.sag, st.solver, st.method
    )
    try:
        res = optimise(
            prob,
            grid_per_axis=st.verification["grid_per_axis"],
            starts=st.verification["multistart"],
            with_scipy=True,
            budget=st.verification["budget"],
        )
        base = float(prob.evaluate(prob.z0[:, None])[0])
        paper_val = float(prob.evaluate(np.asarray(paper_z)[:, None])[0])
        return alternative_row(name, objective, res, base, paper_val)
    finally:
        prob.close()


def alternatives(run: OptimiseRun) -> tuple[dict, pd.DataFrame]:
    """``(reference design values, alternatives frame)``: the study objective first."""
    prob, res = run.problem, run.result
    paper_z = paper_design_z(run.study, prob, res.solution.z)
    design = dict(zip([v.name for v in prob.variables], prob.values(paper_z).tolist()))
    paper_ref = float(prob.evaluate(paper_z[:, None])[0])
    first = alternative_row(
        "study objective", run.settings.objective, res, run.baseline_value, paper_ref
    )
    first["verdict"] = "reference: " + first["verdict"]
    rows = [first] + [
        alternative(run, name, obj, paper_z) for name, obj in compare_objectives(run.study)
    ]
    return design, pd.DataFrame(rows)


# ---------------------------------------------------------------------------- sensitivity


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


def sensitivity_result(run: OptimiseRun) -> SensitivityResult:
    """Envelope derivatives, their finite-difference check and its worst relative difference."""
    prob, sol, unit = run.problem, run.result.solution, run.unit
    sens = sensitivity(prob, sol, unit)
    table = sensitivity_check(prob, sol, sens.to_frame(), run.result.fixed, unit)
    d = table[f"dE_dtheta_{unit}_per_unit"].to_numpy()
    fd = table[f"dE_dtheta_fd_resolve_{unit}_per_unit"].to_numpy()
    ok = np.isfinite(fd)
    rel = np.abs(d[ok] - fd[ok]) / np.maximum(np.abs(fd[ok]), 1e-12 * sol.objective)
    return SensitivityResult(table, rel, sens.lam_p_agreement, tuple(prob.model.harmonics))


# ---------------------------------------------------------------------------- the run


def _clearance_rows(prob: Problem) -> slice:
    ks = [k for k, kind in enumerate(prob.g_kinds) if kind.startswith("clearance:")]
    return slice(ks[0], ks[-1] + 1)


def clearance_solve(study: Study, settings: OptimiseSettings, prob: Problem):
    """``(result, reference result)``: the optimum without the transient constraint first (the
    reference and the start), then with it; after each solve the optimum is re-simulated
    densely and a point whose dense peak exceeds its gap has its bound tightened and the NLP
    re-solved (at most :data:`TIGHTEN_ROUNDS` times)."""
    ver = settings.verification
    ref = build_problem(
        study.pump,
        settings.variables,
        settings.objective,
        settings.resonance,
        settings.sag,
        settings.solver,
        settings.method,
    )
    try:
        ref_res = optimise(ref, 0, 0, False)
    finally:
        ref.close()
    rows, z_pump, rounds = _clearance_rows(prob), prob.z0, 0
    prob.z0 = ref_res.solution.z if ref_res.success else z_pump
    try:
        while True:
            res = optimise(
                prob,
                grid_per_axis=ver["grid_per_axis"],
                starts=ver["multistart"],
                with_scipy=ver["scipy"],
            )
            if not res.success or rounds >= TIGHTEN_ROUNDS:
                return res, ref_res, rounds
            tr = dense_transient(
                study.pump, prob.variables, res.solution.values, settings.transient
            )
            ub, changed = tightened_bounds(
                settings.transient, prob.ubg[rows], tr.excursion.max(axis=0)
            )
            if not changed:
                return res, ref_res, rounds
            prob.ubg[rows], prob.z0, rounds = ub, res.solution.z, rounds + 1
    finally:
        prob.z0 = z_pump


def clearance_check(run: OptimiseRun, ref_res, rounds: int) -> ClearanceResult:
    """Re-simulate the optimum and the reference design densely (CVODES, tight tolerances)."""
    t0 = time.perf_counter()
    prob, sol, tc = run.problem, run.result.solution, run.settings.transient
    rows = _clearance_rows(prob)
    tr = dense_transient(run.study.pump, prob.variables, sol.values, tc)
    g = np.asarray(prob.clearance_function(sol.z, prob.q())).ravel()
    points = point_report(tc, tr, g, prob.ubg[rows], sol.lam_g[rows], prob.f_scale, UNITS[run.unit])
    disc = prob.discrete_transient.excursions(prob.full_parameters(sol.z))
    error = float(np.abs(disc - tr.excursion[tc_dense_slice(tc)]).max())
    ref = ref_values = ref_obj = ref_exc = None
    if ref_res.success:
        ref_values = dict(zip([v.name for v in prob.variables], ref_res.solution.values.tolist()))
        ref_tr = dense_transient(run.study.pump, prob.variables, ref_res.solution.values, tc)
        ref, ref_exc = ref_tr.clearance_summary(), ref_tr.excursion
        ref_obj = ref_res.solution.objective
    settings = {
        "profile": {"t_s": list(tc.profile.t_s), "speed_rad_s": list(tc.profile.speed_rad_s)},
        "damping_ratio": tc.damping_ratio,
        "force": tc.force,
        "steps": tc.steps,
        "step_s": tc.step_s,
        "dense_samples": int(tr.t_s.size),
    }
    return ClearanceResult(
        points,
        ref or {},
        ref_values or {},
        ref_obj,
        rounds,
        error,
        not any(p["knocks"] for p in points.values()),
        settings,
        time.perf_counter() - t0,
        tr.t_s,
        tr.excursion,
        ref_exc,
        tuple(pt.gap_m for pt in tc.points),
    )


def tc_dense_slice(tc) -> slice:
    """The dense samples at the constraint's samples ``t_1 .. t_N``."""
    return slice(DENSE_FACTOR, None, DENSE_FACTOR)


def compute(study: Study, settings: OptimiseSettings, prob: Problem) -> OptimiseRun:
    """Solve ``prob``, verify, and compute every table the study asks for (numbers only)."""
    t0 = time.perf_counter()
    ver = settings.verification
    robust = isinstance(prob, RobustProblem)
    if settings.transient is not None:
        res, ref_res, rounds = clearance_solve(study, settings, prob)
    else:
        res = (
            robust_optimise(
                prob,
                grid_per_axis=ver["grid_per_axis"],
                starts=ver["multistart"],
                with_scipy=ver["scipy"],
            )
            if robust
            else optimise(
                prob,
                grid_per_axis=ver["grid_per_axis"],
                starts=ver["multistart"],
                with_scipy=ver["scipy"],
                budget=ver["budget"],
            )
        )
    run = OptimiseRun(study, settings, prob, res, objective_unit(settings.objective.quantity))
    if not res.success:
        return run
    if settings.transient is not None:
        run.clearance = clearance_check(run, ref_res, rounds)
    s, sol = study.settings, res.solution
    run.baseline_value = float(prob.evaluate(prob.z0[:, None])[0])
    run.tied = tied_values(prob, sol)
    if settings.resonance is not None or settings.sag is not None:
        run.constraints = constraint_check(run)
    run.curves = curves(run)
    if s.get("paper"):
        run.paper_rows, run.paper_facts = paper_rows(prob, res, s["paper"])
    if s.get("compare"):
        run.paper_design, run.alternatives = alternatives(run)
    if settings.levers:
        run.levers = lever_frame(study, prob, settings.objective, settings.levers)
        run.lever_summary = lever_summary(run.levers)
    if s.get("sensitivity"):
        run.sensitivity = sensitivity_result(run)
    if robust:
        run.robust_check = robust_check(prob, sol.z)
    run.run_time_s = time.perf_counter() - t0 + prob.build_time_s
    return run


def summary_of(run: OptimiseRun) -> dict:
    """``summary.json`` of a run (``success: false`` and no optimum when the solve failed)."""
    study, prob, res = run.study, run.problem, run.result
    summary = {
        "study": study.name,
        "kind": study.kind,
        "title": study.title,
        "reproduces": study.reproduces,
        "objective": run.settings.objective.describe(),
        "objective_unit": UNITS[run.unit],
        "optimum": res.optimum(prob.build_time_s),
    }
    summary["success"] = res.success
    if not res.success:
        return summary
    summary["baseline_objective"] = run.baseline_value
    summary["verification"] = res.verification()
    if run.tied:
        summary["tied"] = run.tied
    if run.constraints is not None:
        summary["constraints"] = {k: v for k, v in run.constraints.items() if k != "sag_active"}
    if run.paper_rows is not None:
        rows = run.paper_rows
        summary["paper_comparison"] = {
            "rows": len(rows),
            "pass": sum(r["status"] == "pass" for r in rows),
            "miss": sum(r["status"] == "miss" for r in rows),
        }
    if run.alternatives is not None:
        summary["paper_design"] = run.paper_design
        summary["alternatives"] = run.alternatives.to_dict(orient="records")
    if run.levers is not None:
        summary["levers"] = run.levers.to_dict(orient="records")
    if run.sensitivity is not None:
        sens = run.sensitivity
        summary["sensitivity"] = {
            "method": "envelope theorem: gradient of f + lam_g^T g w.r.t. the data (CasADi AD)",
            "lam_p_agreement_rel": sens.lam_p_agreement,
            "fd_resolve_max_rel_diff": float(sens.fd_rel_diff.max())
            if sens.fd_rel_diff.size
            else None,
            "elasticity": dict(zip(sens.table["parameter"], sens.table["elasticity"])),
        }
    if run.clearance is not None:
        summary["transient"] = clearance_summary(run.clearance)
    if run.robust_check is not None:
        summary["robust_check"] = run.robust_check
    summary["run_time_s"] = run.run_time_s
    return summary


def clearance_summary(c: ClearanceResult) -> dict:
    """The ``transient`` block of ``summary.json``."""
    return {
        "settings": c.settings,
        "holds": c.holds,
        "points": c.points,
        "tightening_rounds": c.rounds,
        "discretisation_error_m": c.discretisation_error_m,
        "verify_time_s": c.verify_time_s,
        "without_transient_constraint": {
            "variables": c.reference_values,
            "objective": c.reference_objective,
            "clearance": c.reference,
            "knocks": any(p["knocks"] for p in c.reference.values()),
        },
    }


def tables_of(run: OptimiseRun) -> dict:
    """The CSV tables of a successful run, in the order they are written."""
    tables = {"variables": variables_frame(run.result)}
    if run.constraints is not None:
        tables["frequencies"] = frequencies_frame(run.constraints)
    for c in run.curves:
        tables[c.name] = c.frame
    if run.paper_rows is not None:
        tables["paper_comparison"] = comparison_frame(run.paper_rows)
    if run.alternatives is not None:
        tables["alternatives"] = run.alternatives
    if run.levers is not None:
        tables["levers"] = run.levers
    if run.sensitivity is not None:
        tables["sensitivity"] = run.sensitivity.table
    return tables
