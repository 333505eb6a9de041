"""Scatter specifications, samplers and the Sobol machinery against SALib's documented cases."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from casadi_model.assembly import parameter_vector
from casadi_model.errors import StudyError
from casadi_model.sampling import (
    Marginal,
    ScatterSpec,
    chunk_seed,
    saltelli_rows,
    scatter_spec,
    unit_samples,
)
from casadi_model.tolerance import sobol_of


def test_saltelli_rows_are_salibs_design_chunk_by_chunk():
    from SALib.sample import sobol

    problem = {"num_vars": 3, "names": list("abc"), "bounds": [[0, 1]] * 3}
    whole = sobol.sample(problem, 64, calc_second_order=True, seed=11)
    parts = np.vstack([saltelli_rows(3, 11, s, 16) for s in (0, 16, 32, 48)])
    assert np.array_equal(parts, whole)


@pytest.mark.parametrize("sampler", ["sobol", "lhs", "random"])
def test_samplers_are_uniform_and_seeded(sampler):
    a = unit_samples(sampler, 4, 5, 0, 0, 4096)
    assert np.array_equal(a, unit_samples(sampler, 4, 5, 0, 0, 4096))
    assert not np.array_equal(a, unit_samples(sampler, 4, 6, 0, 0, 4096))
    assert a.min() >= 0 and a.max() < 1
    for k in range(4):
        assert stats.kstest(a[:, k], "uniform").pvalue > 1e-3


def test_sobol_rows_do_not_depend_on_the_chunking():
    whole = unit_samples("sobol", 3, 9, 0, 0, 1000)
    parts = np.vstack(
        [unit_samples("sobol", 3, 9, i, s, 250) for i, s in enumerate(range(0, 1000, 250))]
    )
    assert np.array_equal(whole, parts)


def test_lhs_stratifies_each_chunk_and_chunks_have_their_own_stream():
    a = unit_samples("lhs", 2, 3, 0, 0, 100)
    assert np.array_equal(np.sort(np.floor(a[:, 0] * 100)), np.arange(100))
    assert not np.array_equal(a, unit_samples("lhs", 2, 3, 1, 100, 100))


def test_chunk_seed_is_the_spawned_child():
    kids = np.random.SeedSequence(42).spawn(5)
    for i, kid in enumerate(kids):
        assert np.array_equal(chunk_seed(42, i).generate_state(4), kid.generate_state(4))


def test_marginals_have_the_requested_widths():
    u = unit_samples("sobol", 1, 1, 0, 0, 1 << 15)[:, 0]
    normal = Marginal("x", 0, 10.0, "normal", 0.5, True).quantile(u)
    assert normal.mean() == pytest.approx(10.0, abs=1e-3)
    assert normal.std() == pytest.approx(0.5, rel=1e-2)
    uniform = Marginal("x", 0, 10.0, "uniform", 2.0, False).quantile(u)
    assert uniform.min() >= 8.0 and uniform.max() <= 12.0
    logn = Marginal("x", 0, 10.0, "lognormal", 0.1, True).quantile(u)
    assert np.median(logn) == pytest.approx(10.0, rel=1e-3) and logn.min() > 0
    assert np.log(logn).std() == pytest.approx(0.1, rel=1e-2)


def test_normal_is_truncated_where_the_value_must_stay_positive():
    u = np.linspace(0, 1, 10001)
    wide = Marginal("spring1.kzz", 0, 1.0, "normal", 1.0, True).quantile(u)
    assert wide.min() > 0
    position = Marginal("spring1.rx", 0, 1.0, "normal", 1.0, False).quantile(u)
    assert position.min() < 0


def test_scatter_spec_per_spring_and_together(baseline_pump):
    each = scatter_spec(
        baseline_pump,
        [
            {
                "target": "suspension",
                "parameter": "kzz",
                "distribution": "normal",
                "relative_sd": 0.05,
            }
        ],
    )
    assert each.factors == ("spring1.kzz", "spring2.kzz", "spring3.kzz", "spring4.kzz")
    together = scatter_spec(
        baseline_pump,
        [
            {
                "target": "suspension",
                "parameter": "kzz",
                "distribution": "normal",
                "relative_sd": 0.05,
                "per_spring": False,
            }
        ],
    )
    assert together.factors == ("suspension.kzz",)
    p = together.apply(parameter_vector(baseline_pump), np.array([[0.8]]))
    vals = p[0, list(together.indices)]
    assert np.all(vals == vals[0]) and vals[0] > 7490
    # only the named entries change
    changed = np.flatnonzero(p[0] != parameter_vector(baseline_pump))
    assert sorted(changed) == sorted(together.indices)


@pytest.mark.parametrize(
    "entry, key",
    [
        (
            {
                "target": "suspension",
                "parameter": "kzz",
                "distribution": "gaussian",
                "relative_sd": 0.1,
            },
            "scatter[0].distribution",
        ),
        (
            {
                "target": "suspension",
                "parameter": "kzz",
                "distribution": "normal",
                "relative_sd": -0.1,
            },
            "scatter[0].relative_sd",
        ),
        (
            {"target": "nothing", "parameter": "kzz", "distribution": "normal", "sd": 1.0},
            "scatter[0].target",
        ),
        (
            {"target": "suspension", "parameter": "mass", "distribution": "normal", "sd": 1.0},
            "scatter[0].parameter",
        ),
        ({"parameter": "mass.m", "distribution": "normal"}, "scatter[0]"),
        (
            {"parameter": "spring1.ktz", "distribution": "lognormal", "relative_sd": 0.1},
            "scatter[0].distribution",
        ),
    ],
)
def test_bad_entries_are_study_errors(baseline_pump, entry, key):
    with pytest.raises(StudyError) as info:
        scatter_spec(baseline_pump, [entry], "s.yaml")
    assert info.value.key == key


ISHIGAMI_A, ISHIGAMI_B = 7.0, 0.1


def ishigami(u):
    x = -np.pi + 2 * np.pi * u
    return (
        np.sin(x[:, 0])
        + ISHIGAMI_A * np.sin(x[:, 1]) ** 2
        + ISHIGAMI_B * x[:, 2] ** 4 * np.sin(x[:, 0])
    )


def ishigami_indices():
    """Analytic first-order and total indices of the Ishigami function (SALib's test case)."""
    a, b = ISHIGAMI_A, ISHIGAMI_B
    v1 = 0.5 * (1 + b * np.pi**4 / 5) ** 2
    v2 = a**2 / 8
    v13 = b**2 * np.pi**8 * (1 / 18 - 1 / 50)
    v = v1 + v2 + v13
    return np.array([v1, v2, 0.0]) / v, np.array([v1 + v13, v2, v13]) / v


def sobol_case(base, seed=2):
    spec = ScatterSpec(("x1", "x2", "x3"), (), ())
    u = saltelli_rows(3, seed, 0, base)
    return sobol_of(spec.problem(), ishigami(u), seed)


def test_ishigami_indices_within_their_confidence_intervals():
    s = sobol_case(8192)
    first, total = ishigami_indices()
    for k, name in enumerate(("x1", "x2", "x3")):
        assert abs(s[name]["S1"] - first[k]) <= 2 * s[name]["S1_conf"] + 0.01, (name, s[name])
        assert abs(s[name]["ST"] - total[k]) <= 2 * s[name]["ST_conf"] + 0.01, (name, s[name])


def test_additive_function_indices_are_its_variance_shares():
    """y = sum c_k x_k with uniform x: S1 = ST = c_k^2 / sum c^2."""
    c = np.array([1.0, 2.0, 3.0])
    spec = ScatterSpec(("a", "b", "c"), (), ())
    s = sobol_of(spec.problem(), saltelli_rows(3, 4, 0, 4096) @ c, 4)
    share = c**2 / (c**2).sum()
    for k, name in enumerate("abc"):
        assert s[name]["S1"] == pytest.approx(share[k], abs=0.02)
        assert s[name]["ST"] == pytest.approx(share[k], abs=0.02)


def test_sobol_confidence_intervals_shrink_as_one_over_sqrt_n():
    small, large = sobol_case(512), sobol_case(8192)
    ratio = np.mean([small[n]["ST_conf"] / large[n]["ST_conf"] for n in ("x1", "x2", "x3")])
    assert 2.0 < ratio < 8.0  # sqrt(16) = 4


def test_sobol_is_none_when_an_evaluation_is_nan():
    spec = ScatterSpec(("a", "b"), (), ())
    y = saltelli_rows(2, 1, 0, 8).sum(axis=1)
    y[3] = np.nan
    assert sobol_of(spec.problem(), y, 1) is None


def test_mass_scatter_scales_the_inertia_when_asked(baseline_pump):
    """``scale_inertia: true``: one factor drives the mass and the inertia, so every sample's
    inertia is the nominal one times its mass ratio (the products of inertia too)."""
    import numpy as np

    from casadi_model.assembly import parameter_layout, parameter_vector
    from casadi_model.errors import StudyError
    from casadi_model.sampling import INERTIA_COLUMNS, scatter_spec, unit_samples

    entry = {"parameter": "mass.m", "distribution": "normal", "relative_sd": 0.02}
    spec = scatter_spec(baseline_pump, [{**entry, "scale_inertia": True}])
    assert spec.dimension == 1 and spec.columns[0] == "mass.m"
    layout, p0 = parameter_layout(baseline_pump), parameter_vector(baseline_pump)
    moved = [c for c in INERTIA_COLUMNS if p0[layout.index(c)] != 0.0]
    assert list(spec.columns[1:]) == moved and "mass.Ixz" in moved
    P = spec.apply(p0, unit_samples("sobol", 1, 3, 0, 0, 256))
    ratio = P[:, layout.index("mass.m")] / p0[layout.index("mass.m")]
    assert np.std(ratio) > 0.015
    for c in moved:
        assert np.allclose(P[:, layout.index(c)] / p0[layout.index(c)], ratio, rtol=1e-12)
    assert spec_plain_inertia_fixed(baseline_pump, entry, layout, p0)
    for bad in (
        {**entry, "parameter": "mass.Iyy", "scale_inertia": True},
        {"parameter": "mass.m", "distribution": "normal", "sd": 0.01, "scale_inertia": True},
    ):
        with pytest.raises(StudyError):
            scatter_spec(baseline_pump, [bad], "s.yaml")


def spec_plain_inertia_fixed(pump, entry, layout, p0) -> bool:
    """Without ``scale_inertia`` the inertia stays at its nominal value (today's default)."""
    import numpy as np

    from casadi_model.sampling import scatter_spec, unit_samples

    P = scatter_spec(pump, [entry]).apply(p0, unit_samples("sobol", 1, 3, 0, 0, 16))
    return bool(np.all(P[:, layout.index("mass.Iyy")] == p0[layout.index("mass.Iyy")]))
