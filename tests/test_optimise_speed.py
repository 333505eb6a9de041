"""Tests of the fast paths of the optimisation: the budgeted, chunked verification grid, the
cached mapped evaluation, the Halton samples and the sag price on the built NLP.

Each fast path is checked against a plain computation of the same thing (an explicit meshgrid,
one CasADi call per column, a rebuilt NLP); no timings are asserted (``make bench`` measures).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from casadi_model.cli import main
from casadi_model.loader import load_pump, load_study
from casadi_model.optimise import (
    Objective,
    SagConstraint,
    Variable,
    build_problem,
    kkt_residual,
)
from casadi_model.optimise.settings import settings_from
from casadi_model.optimise.verify import (
    DEFAULT_BUDGET,
    grid_check,
    grid_plan,
    halton_points,
    no_effect_variables,
    plan_chunks,
)
from casadi_model.studies import run_study
from casadi_model.studies.optimise.computation import constraint_prices

ROOT = Path(__file__).resolve().parents[1]
STUDIES = ROOT / "studies"
BAND21 = tuple(np.linspace(293.2153, 376.9911, 21))


def _nominal_optimise(path) -> bool:
    """Kind optimise with a nominal objective and no clearance constraint (the studies whose
    proofs are grid, multistart, KKT and scipy; robust and clearance studies have their own, and
    so do mount-metric studies: eigh, KKT and multistarts, tests/test_opt_mounts.py)."""
    text = path.read_text(encoding="utf-8")
    mounts = any(k in text for k in ("decoupling", "frequency_windows:", "tra_alignment"))
    return (
        "kind: optimise" in text
        and "robust:" not in text
        and "transient:" not in text
        and not mounts
    )


OPT_STUDIES = sorted(p.stem for p in STUDIES.glob("opt_*.yaml") if _nominal_optimise(p))


@pytest.fixture(scope="module")
def baseline():
    return load_pump(STUDIES / "pumps" / "baseline.yaml")


class Quadratic:
    """A known function on the unit box, ``sum((z - c)^2)``, with the interface the grid uses
    (not the physics: it tests the grid machinery alone)."""

    resonance = None
    sag = None

    def __init__(self, centre, speeds=1):
        self.centre = np.asarray(centre, float)
        self.n = self.centre.size
        self.speeds = np.ones(speeds)

    def evaluate(self, Z):
        return np.sum((np.asarray(Z) - self.centre[:, None]) ** 2, axis=0)

    def values(self, z):
        return np.asarray(z, float)


# ------------------------------------------------------------------------- the plan


@pytest.mark.parametrize(
    "dim, per_axis, speeds, budget",
    [
        (1, 21, 1, 10),
        (2, 201, 1, 50_000),
        (3, 41, 21, 50_000),
        (3, 41, 21, 100),
        (4, 21, 101, 50_000),
        (5, 21, 1, 1000),
        (2, 5, 3, 15),
    ],
)
def test_plan_stays_within_budget_and_says_what_it_covers(dim, per_axis, speeds, budget):
    plan = grid_plan(dim, per_axis, speeds, budget)
    assert plan.evaluations == plan.points * speeds
    assert plan.evaluations <= max(budget, 2**dim * speeds)  # >= 2 per axis on a grid
    if plan.kind == "grid":
        assert plan.points == plan.per_axis**dim
        assert f"{plan.per_axis}^{dim}" in plan.describe()
        if per_axis**dim * speeds <= budget:
            assert plan.per_axis == per_axis  # the requested grid when it fits
    else:
        assert dim > 3 and plan.points == budget // speeds
        assert "Halton" in plan.describe()
    assert f"budget {budget}" in plan.describe()
    U = np.hstack(list(plan_chunks(plan, chunk=97)))
    assert U.shape == (dim, plan.points)
    assert U.min() >= 0.0 and U.max() <= 1.0
    assert np.unique(U.round(12), axis=1).shape[1] == plan.points  # no point twice


def test_grid_chunks_are_the_meshgrid():
    plan = grid_plan(3, 7, 1, 10_000)
    U = np.hstack(list(plan_chunks(plan, chunk=50)))
    mesh = np.meshgrid(*[np.linspace(0, 1, 7)] * 3, indexing="ij")
    np.testing.assert_allclose(U, np.vstack([m.ravel() for m in mesh]), atol=1e-15)


def test_default_budget_keeps_every_committed_grid():
    for stem in OPT_STUDIES:
        study = load_study(STUDIES / f"{stem}.yaml")
        st = settings_from(study)
        prob = build_problem(study.pump, st.variables, st.objective, st.resonance, st.sag)
        try:
            dim = prob.n - len(no_effect_variables(prob))
            plan = grid_plan(
                dim, st.verification["grid_per_axis"], len(prob.speeds), st.verification["budget"]
            )
        finally:
            prob.close()
        assert st.verification["budget"] == DEFAULT_BUDGET
        assert plan.kind == "grid" and plan.per_axis == st.verification["grid_per_axis"], stem


# ------------------------------------------------------------------------- the grid


@pytest.mark.parametrize(
    "centre, per_axis, budget",
    [((0.31, 0.77), 11, 10_000), ((0.52, 0.1, 0.9), 41, 3_000), ((0.2, 0.6, 0.4, 0.8), 9, 10_000)],
)
def test_budgeted_grid_finds_the_grid_minimum_of_a_known_function(centre, per_axis, budget):
    fn = Quadratic(centre)
    g = grid_check(fn, list(range(fn.n)), np.zeros(fn.n), per_axis, budget, chunk=64)
    n = g.plan.per_axis
    nodes = np.linspace(0, 1, n)
    best_node = nodes[np.argmin(np.abs(nodes[:, None] - np.asarray(centre)[None]), axis=0)]
    np.testing.assert_allclose(g.best_values, best_node, atol=1e-14)
    assert g.best_objective == pytest.approx(np.sum((best_node - centre) ** 2), abs=1e-15)
    assert g.points == n**fn.n and g.feasible == g.points


def test_halton_sample_above_three_variables_gets_close_to_a_known_minimum():
    fn = Quadratic((0.3, 0.7, 0.5, 0.2, 0.9), speeds=101)
    g = grid_check(fn, list(range(5)), np.zeros(5), 21, 50_000, chunk=100)
    assert g.plan.kind == "halton" and g.points == 50_000 // 101
    U = np.hstack(list(plan_chunks(g.plan)))
    assert g.best_objective == pytest.approx(fn.evaluate(U).min(), abs=0)
    assert g.best_objective < 0.08  # 495 points of [0, 1]^5: spacing ~ 495^(-1/5) = 0.29


@pytest.mark.parametrize("sag", [None, SagConstraint(0.00165)])
def test_chunked_grid_equals_the_unchunked_one(baseline, sag):
    vs = [Variable("suspension", "kzz", 3700, 18700), Variable("suspension", "kxx", 1e4, 5e4)]
    prob = build_problem(baseline, vs, Objective("transmitted_force_N", BAND21, "worst"), sag=sag)
    try:
        one = grid_check(prob, [0, 1], prob.z0, 23, chunk=10**6)
        many = grid_check(prob, [0, 1], prob.z0, 23, chunk=13)
        # the unchunked reference by hand: every meshgrid point, one mapped call
        mesh = np.meshgrid(np.linspace(0, 1, 23), np.linspace(0, 1, 23), indexing="ij")
        Z = np.vstack([m.ravel() for m in mesh])
        f = np.asarray(prob.objective_function.map(Z.shape[1])(Z, prob.q())).ravel()
        if sag is not None:
            s = np.array([float(prob.sag_function(Z[:, k], prob.q())) for k in range(Z.shape[1])])
            f = np.where(s <= sag.max_sag_m * (1 + 1e-9), f, np.inf)
    finally:
        prob.close()
    assert many.best_objective == one.best_objective == pytest.approx(f.min(), rel=1e-13)
    assert many.feasible == one.feasible == int(np.isfinite(f).sum())
    np.testing.assert_array_equal(many.best_values, one.best_values)
    if sag is not None:
        assert 0 < one.feasible < one.points  # the limit cuts the grid


def test_mapped_evaluation_equals_one_call_per_column(baseline):
    vs = [Variable("suspension", "kzz", 3700, 18700), Variable("suspension", "ktx", 0.5, 5)]
    prob = build_problem(baseline, vs, Objective("paper_total_J"))
    try:
        Z = np.random.default_rng(3).random((2, 2 * 2048 + 5))  # two full chunks and a rest
        fast = prob.evaluate(Z)
        slow = np.array(
            [float(prob.objective_function(Z[:, k], prob.q())) for k in range(Z.shape[1])]
        )
    finally:
        prob.close()
    np.testing.assert_allclose(fast, slow, rtol=1e-14)


# ------------------------------------------------------------------------- samples, prices


def test_halton_points_are_radical_inverses():
    pts = halton_points(3, 40)
    for d, base in enumerate((2, 3, 5)):
        for k in (1, 7, 40):
            i, x, f = k, 0.0, 1.0 / base
            while i:
                i, r = divmod(i, base)
                x += r * f
                f /= base
            assert pts[k - 1, d] == pytest.approx(x, abs=1e-15)
    assert np.all((pts > 0) & (pts < 1))
    assert len({tuple(p) for p in pts.round(12)}) == 40


def test_sag_price_on_the_built_nlp_equals_the_rebuilt_one():
    study = load_study(STUDIES / "opt_sag.yaml")
    st = settings_from(study)
    prob = build_problem(
        study.pump, st.variables, st.objective, st.resonance, st.sag, st.solver, st.method
    )
    try:
        fixed = {j: float(prob.z0[j]) for j in no_effect_variables(prob)}
        optimum = prob.solve(fixed=fixed).objective
        reused = constraint_prices(st, study, optimum, prob=prob, fixed=fixed)
        rebuilt = constraint_prices(st, study, optimum)
    finally:
        prob.close()
    a, b = reused["sag_limit_relaxed_1pct"], rebuilt["sag_limit_relaxed_1pct"]
    assert a["optimum"] == pytest.approx(b["optimum"], rel=1e-9)
    assert a["change"] < 0  # relaxing an active limit helps


# ------------------------------------------------------------------------- every study


@pytest.mark.parametrize("stem", OPT_STUDIES)
def test_every_opt_study_proof_passes(stem):
    res = run_study(load_study(STUDIES / f"{stem}.yaml"))
    v = res.summary["verification"]
    ver = settings_from(load_study(STUDIES / f"{stem}.yaml")).verification
    assert v["kkt"]["stationarity_inf"] < 1e-6
    assert v["kkt"]["primal_infeasibility"] < 1e-8
    assert ("grid" in v) == bool(ver["grid_per_axis"])  # every proof the study asks for
    assert ("scipy" in v) == ver["scipy"] and ("multistart" in v) == bool(ver["multistart"])
    if "grid" in v:
        assert v["grid"]["ipopt_not_worse"] and v["grid"]["evaluations"] <= v["grid"]["budget"]
        assert v["grid"]["kind"] == "grid"
    if "scipy" in v:
        assert v["scipy"]["agree"]
    if "multistart" in v:
        best = v["multistart"]["ipopt_minus_best"]
        assert best <= 1e-9 * abs(res.summary["optimum"]["objective"])


def test_check_prints_the_budget(capsys):
    assert (
        main(["check", str(STUDIES / "opt_position.yaml"), str(STUDIES / "opt_stiffness.yaml")])
        == 0
    )
    out = capsys.readouterr().out
    assert "budget 50000 evaluations, grid 201 per axis x 1 speed(s)" in out
    assert "grid 201^2 = 40401 points x 1 speed(s) = 40401 evaluations" in out
    assert "with all 5: Halton sample of 50000 points" in out  # if all 5 had an effect


def test_budget_key_is_validated(tmp_path, capsys):
    text = (STUDIES / "opt_position.yaml").read_text()
    bad = tmp_path / "b.yaml"
    bad.write_text(
        text.replace("scipy: true}", "scipy: true, budget: 0}").replace(
            "pump: pumps/", f"pump: {STUDIES}/pumps/"
        )
    )
    assert main(["check", str(bad)]) == 2
    assert "verification.budget" in capsys.readouterr().err


# ------------------------------------------------------------------------- lifted vs condensed


LIFT_CASES = [
    ("paper_total_J", (), "mean", None, None),
    ("transmitted_force_N", BAND21, "worst", None, None),
    ("cycle_mean_total_J", BAND21, "mean", None, None),
    ("transmitted_force_N", BAND21, "mean", None, SagConstraint(0.00175)),
]


@pytest.mark.parametrize("quantity, speeds, measure, resonance, sag", LIFT_CASES)
def test_lifted_and_condensed_give_the_same_optimum(
    baseline, quantity, speeds, measure, resonance, sag
):
    vs = [
        Variable("suspension", "kxx", 10000, 50000),
        Variable("suspension", "kzz", 3700, 18700),
        Variable("suspension", "kty", 0.5, 5.0),
    ]
    out = {}
    for form in ("condensed", "lifted"):
        prob = build_problem(
            baseline, vs, Objective(quantity, speeds, measure), resonance, sag, formulation=form
        )
        try:
            sol = prob.solve()
            out[form] = (sol, kkt_residual(prob, sol.w), prob.n_w)
        finally:
            prob.close()
    (c, kc, nc), (lf, kl, nl) = out["condensed"], out["lifted"]
    assert kc["stationarity"] < 1e-6
    assert c.success and lf.success
    assert nl > nc  # the lifted NLP carries the amplitudes
    assert lf.objective == pytest.approx(c.objective, rel=1e-9)
    np.testing.assert_allclose(lf.z, c.z, atol=1e-6)
    assert kl["stationarity"] < 1e-6 and kl["primal_infeasibility"] < 1e-8


def test_lifted_states_solve_the_equations_of_motion(baseline):
    """At the optimum the lifted amplitudes are the model's own (condensed) solution."""
    vs = [Variable("suspension", "kzz", 3700, 18700)]
    prob = build_problem(
        baseline, vs, Objective("paper_total_J", BAND21[:3], "mean"), formulation="lifted"
    )
    try:
        sol = prob.solve()
        states = np.asarray(prob.states_function(sol.z, prob.q())).ravel()
    finally:
        prob.close()
    np.testing.assert_allclose(sol.w[-states.size :], states, rtol=1e-8, atol=1e-10)


def test_lifted_with_sqpmethod_is_a_one_line_error(tmp_path, capsys):
    text = (
        (STUDIES / "opt_position.yaml")
        .read_text()
        .replace("pump: pumps/", f"pump: {STUDIES}/pumps/")
    )
    bad = tmp_path / "b.yaml"
    bad.write_text(text + "solver: {method: sqpmethod, formulation: lifted}\n")
    assert main(["check", str(bad)]) == 2
    assert "solver.formulation" in capsys.readouterr().err
