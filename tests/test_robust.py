"""Robust design (casadi_model/optimise/robust.py): the sample-average objective against a direct
per-sample loop through the model's Functions, zero scatter, KKT, the independent Monte Carlo."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from casadi_model.assembly import model_key, parameter_layout, parameter_vector
from casadi_model.loader import load_pump
from casadi_model.optimise import Objective, Variable, build_problem
from casadi_model.optimise.constraints import ResonanceConstraint, SagConstraint
from casadi_model.optimise.objectives import quantity_function
from casadi_model.optimise.robust import (
    RobustObjective,
    RobustSpec,
    build_robust,
    robust_optimise,
)
from casadi_model.optimise.robust_check import monte_carlo_values
from casadi_model.sampling import scatter_spec, unit_samples

ROOT = Path(__file__).resolve().parents[1]
PUMP = load_pump(ROOT / "studies" / "pumps" / "baseline.yaml")
SCATTER = (
    {"target": "suspension", "parameter": "kzz", "distribution": "normal", "relative_sd": 0.05},
    {"target": "suspension", "parameter": "kxx", "distribution": "normal", "relative_sd": 0.05},
    {"target": "shockloop", "parameter": "rx", "distribution": "normal", "sd": 0.0005},
    {"parameter": "mass.Iyy", "distribution": "normal", "relative_sd": 0.03},
)
SPEEDS = (300.0, 340.0, 370.0)
ANGULAR = [Variable("suspension", "ktx", 0.5, 5.0), Variable("suspension", "kty", 0.5, 5.0)]


def robust_problem(
    measure="mean_plus_k_sd", band="mean", samples=8, variables=ANGULAR, scatter=SCATTER, **kw
):
    spec = RobustSpec(tuple(scatter), samples, 3, measure, **kw)
    return build_robust(
        PUMP, variables, RobustObjective(Objective("transmitted_force_N", SPEEDS, band), spec)
    )


def direct_sample_values(prob, z, band="mean"):
    """Per-sample band measure by a plain loop: sampling.py's parameter vectors (relative entries
    scaled to the design value), the energy Function at each speed."""
    spec = scatter_spec(PUMP, list(prob.objective.robust.scatter))
    u = unit_samples(
        "sobol", spec.dimension, prob.objective.robust.seed, 0, 0, prob.objective.robust.samples
    )
    values = spec.values(u)
    p_design = prob.full_parameters(z)
    fq = quantity_function(model_key(PUMP), "transmitted_force_N")
    s_idx = parameter_layout(PUMP).index("excitation.speed")
    out = []
    for i in range(values.shape[0]):
        p = p_design.copy()
        for k, m in enumerate(spec.marginals):
            relative = m.column.endswith(("kzz", "kxx", "mass.Iyy"))
            p[m.index] = (
                p_design[m.index] * values[i, k] / m.nominal
                if relative
                else p_design[m.index] + values[i, k] - m.nominal
            )
        f = []
        for s in SPEEDS:
            p[s_idx] = s
            f.append(float(fq(p)))
        out.append(max(f) if band == "worst" else np.mean(f))
    return np.array(out)


@pytest.mark.parametrize(
    "measure,band",
    [("mean_plus_k_sd", "mean"), ("quantile", "worst"), ("worst", "worst"), ("worst", "mean")],
)
def test_saa_objective_equals_direct_loop(measure, band):
    kzz = Variable("suspension", "kzz", 3700.0, 18700.0)  # a relatively scattered design variable
    prob = robust_problem(measure, band, variables=[kzz] + ANGULAR)
    try:
        z = np.array([0.3, 0.2, 0.7])
        y = direct_sample_values(prob, z, band)
        np.testing.assert_allclose(prob.sample_values(z[:, None])[:, 0], y, rtol=1e-12)
        ro = prob.objective.robust
        if measure == "mean_plus_k_sd":
            expect = y.mean() + 3.0 * y.std(ddof=1)
        elif measure == "worst":
            expect = y.max()
        else:  # the superquantile: the mean of the worst (1 - q) fraction (q N = 7.6 of 8)
            srt = np.sort(y)
            t = srt[int(np.ceil(ro.q * y.size)) - 1]
            expect = t + np.clip(y - t, 0, None).mean() / (1 - ro.q)
        assert prob.evaluate(z[:, None])[0] == pytest.approx(expect, rel=1e-12)
    finally:
        prob.close()


def test_nlp_objective_is_the_measure_and_k0_is_the_mean():
    prob = robust_problem(k=0.0)
    try:
        z = np.array([0.4, 0.6])
        y = prob.sample_values(z[:, None])[:, 0]
        assert prob.evaluate(z[:, None])[0] == pytest.approx(y.mean(), rel=1e-13)
        f = float(prob.nlp_functions["f"](prob.initial_w(z), prob.q())) * prob.f_scale
        assert f == pytest.approx(y.mean(), rel=1e-12)
    finally:
        prob.close()


@pytest.mark.parametrize("band", ["mean", "worst"])
def test_nlp_cvar_at_its_start_is_the_exact_cvar(band):
    """Rockafellar-Uryasev with slacks: at t = the sample q-quantile and u = (y - t)_+ the NLP
    objective is the exact empirical CVaR of the samples."""
    prob = robust_problem("quantile", band, samples=16, q=0.75)
    try:
        z = np.array([0.4, 0.6])
        w = prob.initial_w(z)
        y = prob.sample_values(z[:, None])[:, 0] / prob.f_scale
        t = np.sort(y)[int(np.ceil(0.75 * 16)) - 1]
        w[2] = t
        w[3:] = np.clip(y - t, 0.0, None)
        f = float(prob.nlp_functions["f"](w, prob.q()))
        assert f == pytest.approx(prob.evaluate(z[:, None])[0] / prob.f_scale, rel=1e-13)
        assert np.all(np.asarray(prob.nlp_functions["g"](w, prob.q())) <= 1e-15)
    finally:
        prob.close()


@pytest.mark.parametrize(
    "measure,band", [("quantile", "mean"), ("quantile", "worst"), ("worst", "worst")]
)
def test_epigraph_measures_solve_and_pass_kkt(measure, band):
    kzz = Variable("suspension", "kzz", 3700.0, 18700.0, tie=(("kxx", 2.6087), ("kyy", 2.6087)))
    spec = RobustSpec(SCATTER, 8, 3, measure, q=0.75)
    prob = build_robust(
        PUMP,
        [kzz, ANGULAR[1]],
        RobustObjective(Objective("transmitted_force_N", SPEEDS, band), spec),
        sag=SagConstraint(0.002),
    )
    try:
        res = robust_optimise(prob, grid_per_axis=5)
        assert res.success, res.solution.status
        assert res.kkt["stationarity"] < 1e-6
        assert res.grid.best_objective >= res.solution.objective * (1 - 1e-9)
    finally:
        prob.close()


def test_zero_scatter_gives_the_nominal_optimum():
    zero = [{**e, **{k: 0.0 for k in ("relative_sd", "sd") if k in e}} for e in SCATTER]
    kzz = Variable("suspension", "kzz", 3700.0, 18700.0, tie=(("kxx", 2.6087), ("kyy", 2.6087)))
    variables = [kzz, ANGULAR[1]]
    nominal = build_problem(
        PUMP, variables, Objective("transmitted_force_N", SPEEDS, "mean"), sag=SagConstraint(0.002)
    )
    spec = RobustSpec(tuple(zero), 8, 3, "mean_plus_k_sd", 3.0)
    robust = build_robust(
        PUMP, variables, RobustObjective(nominal.objective, spec), sag=SagConstraint(0.002)
    )
    try:
        a, b = nominal.solve(), robust.solve()
        assert a.success and b.success
        np.testing.assert_allclose(b.values, a.values, rtol=1e-7)
        assert b.objective == pytest.approx(a.objective, rel=1e-9)
    finally:
        nominal.close()
        robust.close()


def test_robust_optimum_passes_kkt_and_verification():
    kzz = Variable("suspension", "kzz", 3700.0, 18700.0, tie=(("kxx", 2.6087), ("kyy", 2.6087)))
    spec = RobustSpec(SCATTER, 8, 3, "mean_plus_k_sd", 3.0)
    prob = build_robust(
        PUMP,
        [kzz, ANGULAR[1]],
        RobustObjective(Objective("transmitted_force_N", SPEEDS, "mean"), spec),
        sag=SagConstraint(0.002),
    )
    try:
        res = robust_optimise(prob, grid_per_axis=5, starts=2)
        assert res.success
        assert res.kkt["stationarity"] < 1e-6 and res.kkt["primal_infeasibility"] < 1e-9
        assert res.grid.best_objective >= res.solution.objective - 1e-9
        assert all(
            abs(s.objective - res.solution.objective) < 1e-7 * res.solution.objective
            for s in res.starts
            if s.success
        )
    finally:
        prob.close()


def test_resonance_is_held_by_every_sample():
    """Kzz of the suspension with every frequency above 70 rad/s, in each of the 8 samples: the
    nominal optimum sits on the limit, so some samples of it break it; the robust one is
    stiffer and meets it in every sample."""
    kzz = Variable("suspension", "kzz", 3700.0, 18700.0)
    res_c = ResonanceConstraint(70.0, "above")
    nominal = build_problem(
        PUMP, [kzz], Objective("transmitted_force_N", SPEEDS, "mean"), resonance=res_c
    )
    spec = RobustSpec(
        (
            {
                "target": "suspension",
                "parameter": "kzz",
                "distribution": "normal",
                "relative_sd": 0.1,
            },
        ),
        8,
        3,
        "mean_plus_k_sd",
        0.0,
    )
    robust = build_robust(PUMP, [kzz], RobustObjective(nominal.objective, spec), resonance=res_c)
    try:
        a, b = nominal.solve(), robust.solve()
        assert a.success and b.success
        assert robust.feasible(b.z[:, None])[0]
        assert not robust.feasible(a.z[:, None])[0]
        assert b.values[0] > a.values[0] * 1.05
        assert len([k for k in robust.g_kinds if k.endswith("ldl[0]")]) == 8
    finally:
        nominal.close()
        robust.close()


def test_independent_monte_carlo_is_reproducible_by_seed():
    kzz = Variable("suspension", "kzz", 3700.0, 18700.0)
    prob = robust_problem(variables=[kzz] + ANGULAR)
    try:
        z = np.array([0.5, 0.2, 0.3])
        a = monte_carlo_values(prob, z, 3000, seed=11, chunk=1024)
        b = monte_carlo_values(prob, z, 3000, seed=11, chunk=700)
        c = monte_carlo_values(prob, z, 3000, seed=12)
        assert np.array_equal(a, b)
        assert not np.array_equal(a, c)
        # the same physics as the SAA: the batched evaluation on the SAA's own sample set
        own = monte_carlo_values(prob, z, 8, seed=3)
        np.testing.assert_allclose(own, prob.sample_values(z[:, None])[:, 0], rtol=1e-9)
    finally:
        prob.close()


def test_relative_scatter_of_a_design_variable_is_multiplicative():
    kzz = Variable("suspension", "kzz", 3700.0, 18700.0)
    prob = robust_problem(variables=[kzz])
    try:
        layout = parameter_layout(PUMP)
        i = layout.spring_index(PUMP.select("suspension")[0], "kzz")
        p0 = parameter_vector(PUMP)
        ratio = prob.R[:, i]
        assert np.all(prob.D[:, i] == 0.0) and np.std(ratio) > 0.01
        # at the design 3700 N/m the samples are 3700 x the same ratios as at the pump's value
        spec = scatter_spec(PUMP, list(SCATTER))
        col = spec.columns.index(layout.names[i])
        u = unit_samples("sobol", spec.dimension, 3, 0, 0, 8)
        np.testing.assert_allclose(ratio, spec.values(u)[:, col] / p0[i], rtol=1e-15)
    finally:
        prob.close()
