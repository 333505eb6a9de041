"""``kind: tolerance``: the batched chunk against a direct per-sample loop through the model's
own Functions, zero scatter against the nominal pump, unphysical samples, the written folder."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from casadi_model.assembly import model_for, parameter_vector
from casadi_model.energy import energies, energy_function
from casadi_model.errors import StudyError
from casadi_model.loader import load_study
from casadi_model.modal import eigenmodes, track_modes
from casadi_model.response import steady_state
from casadi_model.studies import run_study
from casadi_model.studies.tolerance import plan_from
from casadi_model.sweeps import driven_modes, force_of_speed
from casadi_model.tolerance import (
    FLAG_COLUMNS,
    OMEGA_COLUMNS,
    OUTPUT_COLUMNS,
    evaluate_chunk,
    track_to_reference,
    wilson_interval,
)
from tests.conftest import study_path

SCATTER = [
    {"target": "suspension", "parameter": "kzz", "distribution": "normal", "relative_sd": 0.05},
    {
        "target": "suspension",
        "parameter": "kxx",
        "distribution": "uniform",
        "relative_half_width": 0.10,
    },
    {"target": "shockloop", "parameter": "rx", "distribution": "normal", "sd": 0.0005},
    {"parameter": "mass.m", "distribution": "normal", "relative_sd": 0.01},
    {"parameter": "mass.Iyy", "distribution": "lognormal", "relative_sd": 0.03},
    {"parameter": "excitation.crank_radius", "distribution": "normal", "relative_sd": 0.02},
]


def write_study(tmp_path, name="tol", **settings):
    """A tolerance study of the baseline pump written to ``tmp_path`` and loaded."""
    body = {
        "kind": "tolerance",
        "title": "Tolerance test",
        "pump": str(study_path("pumps/baseline")),
        "scatter": SCATTER,
        "samples": 256,
        "seed": 7,
        "speeds": {"start_rad_s": 293.2, "stop_rad_s": 377.0, "count": 9},
        **settings,
    }
    if "speed" in settings and "speeds" not in settings:
        del body["speeds"]
    path = tmp_path / f"{name}.yaml"
    path.write_text(json.dumps(body), encoding="utf-8")  # JSON is YAML 1.2
    return load_study(path)


def direct_row(pump, p, speeds, reference):
    """One sample through the model's Functions, one at a time (no batching)."""
    model = model_for(pump)
    M = model.evaluate("mass_matrix", p)
    K = model.evaluate("stiffness_matrix", p)
    modal = eigenmodes(K, M)
    order, _ = track_modes(reference, modal)
    x_s = model.evaluate("static_displacement", p).ravel()
    f = energy_function(model.key)
    forces = []
    for w in speeds:
        q = p.copy()
        q[8] = w
        forces.append(float(f(q)[6]))
    e = [float(v) for v in f(p)]
    row = {c: modal.omega_rad_s[order[k]] for k, c in enumerate(OMEGA_COLUMNS)}
    row.update(
        {
            "sag_m": -x_s[2],
            "transmitted_force_worst_N": max(forces),
            "transmitted_force_mean_N": float(np.mean(forces)),
            "paper_total_J": e[2],
            "cycle_mean_total_J": e[5],
        }
    )
    f1, fh = (np.asarray(v) for v in force_of_speed(model.key)(p, 1.0))
    driven = driven_modes(modal, np.hstack([f1, fh]))
    return row, modal, driven


@pytest.fixture(scope="module")
def loop_case(tmp_path_factory):
    study = write_study(tmp_path_factory.mktemp("loop"), samples=300, execution={"chunk_size": 128})
    plan = plan_from(study)
    frame = pd.concat([evaluate_chunk(plan, i) for i in range(plan.chunks)], ignore_index=True)
    return study, plan, frame


def test_chunks_equal_a_direct_loop_through_the_model_functions(loop_case):
    study, plan, frame = loop_case
    pump = study.pump
    reference = eigenmodes(
        model_for(pump).evaluate("stiffness_matrix", parameter_vector(pump)),
        model_for(pump).evaluate("mass_matrix", parameter_vector(pump)),
    )
    p0 = parameter_vector(pump)
    assert len(frame) == 300 and frame["sample"].tolist() == list(range(300))
    worst = {c: 0.0 for c in OUTPUT_COLUMNS}
    for _, r in frame.iterrows():
        p = p0.copy()
        p[list(plan.spec.indices)] = r[list(plan.spec.columns)].to_numpy(float)
        row, _, _ = direct_row(pump, p, plan.reference.speeds, reference)
        for c in OUTPUT_COLUMNS:
            worst[c] = max(worst[c], abs(r[c] - row[c]) / abs(row[c]))
    assert max(worst.values()) < 1e-10, worst


def test_scattered_inputs_are_the_parameters_the_entries_name(loop_case):
    _, plan, frame = loop_case
    assert plan.spec.columns == (
        "spring1.kzz",
        "spring2.kzz",
        "spring3.kzz",
        "spring4.kzz",
        "spring1.kxx",
        "spring2.kxx",
        "spring3.kxx",
        "spring4.kxx",
        "shockloop.rx",
        "mass.m",
        "mass.Iyy",
        "excitation.crank_radius",
    )
    expected = ["sample", *plan.spec.columns, *OUTPUT_COLUMNS, *FLAG_COLUMNS]
    assert list(frame.columns) == expected
    kxx = frame["spring1.kxx"]
    assert kxx.min() >= 19538 * 0.9 and kxx.max() <= 19538 * 1.1
    # each entry varies its own parameter: spring1.kzz and spring2.kzz are independent
    assert abs(np.corrcoef(frame["spring1.kzz"], frame["spring2.kzz"])[0, 1]) < 0.2


def test_zero_scatter_gives_the_nominal_numbers(tmp_path, baseline_pump):
    zero = [{**e, **{k: 0.0 for k in e if k.endswith(("sd", "half_width"))}} for e in SCATTER]
    study = write_study(tmp_path, scatter=zero, samples=4, speed=361.0)
    frame = evaluate_chunk(plan_from(study), 0)
    modal = eigenmodes(
        model_for(baseline_pump).evaluate("stiffness_matrix", parameter_vector(baseline_pump)),
        model_for(baseline_pump).evaluate("mass_matrix", parameter_vector(baseline_pump)),
    )
    e = energies(baseline_pump)
    force = steady_state(baseline_pump).transmitted_force_N.sum()
    for _, r in frame.iterrows():
        np.testing.assert_allclose(
            r[list(OMEGA_COLUMNS)].to_numpy(float), modal.omega_rad_s, rtol=1e-12
        )
        assert r["paper_total_J"] == pytest.approx(e["paper_total_J"], rel=1e-12)
        assert r["cycle_mean_total_J"] == pytest.approx(e["cycle_mean_total_J"], rel=1e-12)
        assert r["transmitted_force_worst_N"] == pytest.approx(force, rel=1e-10)
        assert r["transmitted_force_mean_N"] == pytest.approx(force, rel=1e-10)
        assert r["sag_m"] == pytest.approx(-steady_state(baseline_pump).static[2], rel=1e-12)
        assert r["physical"] and not r["resonance_risk"]


def test_mode_tracking_follows_shapes_across_a_crossing(baseline_pump):
    """Swapped columns (a crossing) are put back in the reference's order."""
    ref = eigenmodes(
        model_for(baseline_pump).evaluate("stiffness_matrix", parameter_vector(baseline_pump)),
        model_for(baseline_pump).evaluate("mass_matrix", parameter_vector(baseline_pump)),
    )
    perm = np.array([1, 0, 2, 5, 3, 4])
    phi = ref.shapes[:, perm][None]
    order = track_to_reference(phi, ref.shapes, ref.mass_matrix)
    assert order[0].tolist() == np.argsort(perm).tolist()


def test_unphysical_samples_are_counted_not_dropped(tmp_path):
    scatter = [
        {
            "target": "suspension",
            "parameter": "kzz",
            "distribution": "uniform",
            "relative_half_width": 3.0,
        },
        {
            "target": "shockloop",
            "parameter": "kzz",
            "distribution": "uniform",
            "relative_half_width": 3.0,
        },
    ]
    study = write_study(tmp_path, scatter=scatter, samples=64, sampler="random")
    result = run_study(study)
    out = tmp_path / "out"
    result.save(out)
    frame = pq.read_table(out / "samples.parquet").to_pandas()
    assert len(frame) == 64
    bad = ~frame["physical"]
    assert 0 < bad.sum() < 64
    kzz = frame[[c for c in frame if c.endswith(".kzz")]]
    assert ((kzz.sum(axis=1) <= 0) <= bad).all()  # no vertical support: never physical
    assert frame.loc[bad, list(OUTPUT_COLUMNS)].isna().all().all()
    assert not frame.loc[bad, "resonance_risk"].any()
    summary = json.loads((out / "summary.json").read_text())
    assert summary["unphysical"] == int(bad.sum())


def test_resonance_risk_is_a_driven_mode_near_a_harmonic_of_the_band(tmp_path, baseline_pump):
    """A band around the main driven mode (148 rad/s) is a risk; the y-block modes are not
    driven, so a band around one of them alone is not."""
    scatter = [{"parameter": "mass.m", "distribution": "normal", "relative_sd": 1e-6}]
    modal = eigenmodes(
        model_for(baseline_pump).evaluate("stiffness_matrix", parameter_vector(baseline_pump)),
        model_for(baseline_pump).evaluate("mass_matrix", parameter_vector(baseline_pump)),
    )
    driven = driven_modes(
        modal,
        np.asarray(
            force_of_speed(model_for(baseline_pump).key)(parameter_vector(baseline_pump), 1.0)[0]
        ),
    )
    assert driven.sum() == 3
    for j in range(6):
        w = modal.omega_rad_s[j]
        study = write_study(
            tmp_path,
            name=f"m{j}",
            scatter=scatter,
            samples=8,
            margin=0.001,
            speeds={"start_rad_s": w * 0.999, "stop_rad_s": w * 1.001, "count": 3},
        )
        frame = evaluate_chunk(plan_from(study), 0)
        near = np.abs(modal.omega_rad_s - w) <= 0.003 * w
        assert frame["resonance_risk"].all() == bool((near & driven).any()), j


def test_saved_folder_has_the_issue_columns_and_summary(tmp_path, monkeypatch):
    """``run`` evaluates every sample: statistics, Sobol indices, figures and notes exist before
    any ``save``; ``save`` (into a folder it creates) copies the spooled samples and writes that
    summary, evaluating nothing again; the spool goes with the result."""
    import gc

    import casadi_model.tolerance as tolerance_module

    study = write_study(tmp_path, samples=16, sobol_indices=True)
    result = run_study(study)
    computed = result.summary
    assert set(computed["statistics"]) == set(OUTPUT_COLUMNS) and computed["sobol"]
    assert result.figure_names == ["frequencies", "force_cdf", "sobol"]
    assert "driven by" in result.texts["notes.md"]
    spooled = result.tables["samples"].path
    assert spooled.is_file() and tmp_path not in spooled.parents
    assert len(result.to_pandas("samples")) == computed["evaluations"]
    before = json.dumps(computed, sort_keys=True, default=str)

    def no_more(*args, **kwargs):
        raise AssertionError("save evaluated samples again")

    monkeypatch.setattr(tolerance_module, "evaluate_chunk", no_more)
    monkeypatch.setattr(tolerance_module, "summarise", no_more)
    out = tmp_path / "not" / "yet"
    result.save(out)
    assert json.dumps(result.summary, sort_keys=True, default=str) == before
    assert (out / "samples.parquet").read_bytes() == spooled.read_bytes()
    assert sorted(p.name for p in out.iterdir()) == [
        "force_cdf.png",
        "frequencies.png",
        "notes.md",
        "samples.parquet",
        "sobol.png",
        "summary.json",
    ]
    table = pq.read_table(out / "samples.parquet")
    assert result.summary["evaluations"] == 16 * (2 * len(result.summary["factors"]) + 2)
    assert table.num_rows == result.summary["evaluations"]
    s = json.loads((out / "summary.json").read_text())
    assert s["samples"] == 16 and s["unphysical"] == 0
    assert set(s["statistics"]) == set(OUTPUT_COLUMNS)
    assert list(s["statistics"]["omega1_rad_s"]) == [
        "mean",
        "sd",
        "p01",
        "p05",
        "p50",
        "p95",
        "p99",
        "min",
        "max",
    ]
    col = table.column("transmitted_force_worst_N").to_numpy()
    assert s["statistics"]["transmitted_force_worst_N"]["p95"] == pytest.approx(
        np.percentile(col, 95), rel=1e-12
    )
    assert set(s["sobol"]["omega1_rad_s"]) == set(s["factors"])
    assert set(s["resonance_risk"]) >= {"fraction", "ci95"}
    assert (out / "notes.md").read_text() == result.texts["notes.md"]
    folder = spooled.parent
    del result
    gc.collect()
    assert not folder.exists()


def test_wilson_interval_contains_the_fraction_and_shrinks_as_one_over_sqrt_n():
    widths = []
    for n in (400, 1600, 6400):
        lo, hi = wilson_interval(n // 10, n)
        assert lo < 0.1 < hi
        widths.append(hi - lo)
    assert widths[0] / widths[1] == pytest.approx(2.0, rel=0.05)
    assert widths[1] / widths[2] == pytest.approx(2.0, rel=0.05)
    assert wilson_interval(0, 100)[0] == 0.0


@pytest.mark.parametrize(
    "settings, key",
    [
        (
            {"speed": 300.0, "speeds": {"start_rad_s": 1.0, "stop_rad_s": 2.0, "count": 2}},
            "speeds",
        ),  # both speed and speeds
        ({"speeds": {"start_rad_s": 3.0, "stop_rad_s": 2.0, "count": 2}}, "speeds.stop_rad_s"),
        ({"samples": 24, "sobol_indices": True}, "samples"),  # not a power of two
        (
            {"scatter": [{"parameter": "mass.q", "distribution": "normal", "sd": 1.0}]},
            "scatter[0].parameter",
        ),
        (
            {"scatter": [{"parameter": "mass.m", "distribution": "uniform", "sd": 1.0}]},
            "scatter[0]",
        ),
        (
            {
                "scatter": [
                    {
                        "target": "suspension",
                        "parameter": "kzz",
                        "distribution": "normal",
                        "relative_sd": 0.1,
                    },
                    {"parameter": "spring1.kzz", "distribution": "normal", "relative_sd": 0.1},
                ]
            },
            "scatter[1]",
        ),
    ],
)
def test_bad_settings_are_one_line_study_errors(tmp_path, settings, key):
    with pytest.raises(StudyError) as info:  # on load (schema rules) or on run (plan rules)
        run_study(write_study(tmp_path, **settings))
    assert info.value.key == key
    assert "\n" not in str(info.value)


def test_shipped_study_is_valid():
    study = load_study(study_path("tolerance_baseline"))
    plan = plan_from(study)
    assert plan.saltelli and plan.evaluations == 1024 * (2 * plan.spec.dimension + 2)
    assert plan.spec.dimension == 4 * 3 + 3 + 3 + 2 + 2
