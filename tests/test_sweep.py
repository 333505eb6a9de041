"""Frequency sweeps: modal superposition against the CasADi Function, resonance handling,
grid refinement, and the sweep studies' outputs."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from casadi_model.cli import main
from casadi_model.loader import load_pump
from casadi_model.energy import energies
from casadi_model.response import modal_of, steady_state
from casadi_model.sweep import (NUMERIC_COLUMNS, SWEEP_COLUMNS, casadi_sweep,
                                max_relative_difference, modal_sweep, resonance_speeds,
                                speed_grid)

ROOT = Path(__file__).parents[1]
PUMP = ROOT / "studies" / "pumps" / "baseline.yaml"


@pytest.fixture(scope="module")
def pump():
    return load_pump(PUMP)


@pytest.mark.parametrize("harmonics,zeta", [((1,), 0.0), ((1, 2), 0.0), ((1, 2), 0.04),
                                            ((2,), 0.0)])
def test_modal_sweep_matches_casadi_function(pump, harmonics, zeta):
    rng = np.random.default_rng(11)
    pu = pump.with_rigidity("suspension", {"kxx": rng.uniform(1e4, 5e4),
                                           "kzz": rng.uniform(3700, 18700)})
    pu = pu.with_spring_parameter("shockloop", "ry", 0.004).with_excitation(harmonics=harmonics)
    w = np.sort(rng.uniform(0.0, 471.24, 400))
    s = modal_sweep(pu, w, zeta)
    assert max_relative_difference(s.values, casadi_sweep(pu, w, zeta)) < 1e-8
    # spot check against the single-speed response and the energy Function
    k = 123
    r = steady_state(pu, w[k], zeta)
    assert s["x_amp_m"][k] == pytest.approx(abs(r.amplitude[0, pu.excitation.harmonics.index(1)])
                                            if 1 in harmonics else s["x_amp_m"][k])
    if zeta == 0:
        e = energies(pu.with_excitation(speed=w[k]))
        for col in NUMERIC_COLUMNS[2:]:
            assert s[col][k] == pytest.approx(e[col], rel=1e-8), col


def test_yblock_frequencies_are_not_singular(pump):
    modal = modal_of(pump)
    s = modal_sweep(pump, modal.omega_rad_s)
    idle = ~s.driven
    assert idle.sum() == 3 and set(np.array(modal.dominant_dof)[idle]) == {"y", "thx", "thz"}
    assert np.all(np.isfinite(s["x_amp_m"][idle])) and not s.resonance[idle].any()
    assert np.all(s.resonance[s.driven]) and np.all(np.isinf(s["x_amp_m"][s.driven]))


def test_resonances_flagged_and_refined(pump):
    s0 = modal_sweep(pump, [1.0])
    centres = [c for c, _, _ in resonance_speeds(s0.modal, s0.driven, (1,))]
    grid, centre = speed_grid(0.0, 471.24, 2001, centres)
    assert grid.size == 2001 + 3 * 61 and centre.sum() == 3
    s = modal_sweep(pump, grid)
    np.testing.assert_array_equal(s.resonance, centre)
    frame = s.to_frame()
    assert np.isinf(frame.loc[frame.resonance == 1, "paper_total_J"]).all()
    assert np.isfinite(frame.loc[frame.resonance == 0, list(NUMERIC_COLUMNS)].to_numpy()).all()
    for c in centres:
        nearest = np.min(np.abs(grid[~centre] - c) / c)
        assert nearest == pytest.approx(1e-6, rel=1e-6)
    # the undamped peak grows without bound as the grid closes in: 1/detuning
    near = modal_sweep(pump, [centres[-1] * (1 + 1e-4), centres[-1] * (1 + 1e-6)])
    assert near["x_amp_m"][1] / near["x_amp_m"][0] == pytest.approx(100, rel=1e-2)


def test_speed_grid_range_and_uniqueness():
    grid, centre = speed_grid(0.0, 10.0, 101, [0.0, 5.0, 10.0, 20.0], points_per_side=5)
    assert grid.min() == 0.0 and grid.max() == 10.0 and np.all(np.diff(grid) > 0)
    assert centre.sum() == 3


def test_million_speeds_sweep_is_complete(pump):
    # throughput is measured by benchmarks/bench_responses.py, not asserted here
    w = np.linspace(0.0, 471.24, 1_000_000)
    s = modal_sweep(pump, w)
    frame = s.to_frame()
    assert frame.shape == (1_000_000, len(SWEEP_COLUMNS))
    assert np.isfinite(frame.x_amp_m[frame.resonance == 0]).all()


@pytest.mark.parametrize("name", ["sweep_baseline", "sweep_conditions"])
def test_sweep_studies(tmp_path, name):
    out = tmp_path / name
    assert main(["run", str(ROOT / "studies" / f"{name}.yaml"), "--out", str(out)]) == 0
    frame = pd.read_csv(out / "sweep.csv")
    assert list(frame.columns) == list(SWEEP_COLUMNS)
    assert set(frame.resonance.unique()) == {0, 1}
    summary = json.loads((out / "summary.json").read_text())
    for v in summary["variants"].values():
        assert v["crosscheck_casadi_max_rel_diff"] < 1e-8
        assert len(v["driven_modes"]) == 3
    for fig in ("x_amplitude", "thy_amplitude", "energy_paper", "energy_cycle_mean",
                "transmitted_force"):
        assert (out / f"{fig}.png").stat().st_size > 10_000
        assert f"## {fig}.png" in (out / "notes.md").read_text()
    notes = (out / "notes.md").read_text()
    assert "Verdict" in notes and "disagree" not in notes.split("## energy_cycle")[0]


def test_conditions_shift_and_ranking(tmp_path):
    out = tmp_path / "c"
    assert main(["run", str(ROOT / "studies" / "sweep_conditions.yaml"), "--out",
                 str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())["variants"]
    f1 = [s[v]["resonance_speeds_rad_s"][-1] for v in ("condition1", "baseline", "condition2")]
    assert f1 == sorted(f1) and f1[0] == pytest.approx(107.83, abs=0.005)
    run = {v: s[v]["at_running_speed"] for v in s}
    assert run["condition1"]["paper_total_J"] > run["condition2"]["paper_total_J"]
    assert run["condition1"]["cycle_mean_total_J"] < run["condition2"]["cycle_mean_total_J"]


def test_bad_variant_target_exits_2(tmp_path, capsys):
    study = tmp_path / "bad.yaml"
    study.write_text(f"kind: sweep\ntitle: t\npump: {PUMP}\n"
                     "speeds: {start_rad_s: 0, stop_rad_s: 10, count: 5}\n"
                     "variants: [{name: a, target: nosuch, rigidity: {kzz: 1}}]\n")
    assert main(["run", str(study), "--out", str(tmp_path / "o")]) == 2
    assert "variants[0].target" in capsys.readouterr().err


@pytest.mark.parametrize("n", [1, 2, 8191, 8193, 16385])
def test_block_edges_of_mapped_forces(pump, n):
    pu = pump.with_excitation(harmonics=(1, 2))
    w = np.linspace(3.0, 471.24, n)
    assert max_relative_difference(modal_sweep(pu, w).values, casadi_sweep(pu, w)) < 1e-8


def test_damped_sweep_has_finite_peaks(tmp_path):
    study = tmp_path / "d.yaml"
    study.write_text(f"kind: sweep\ntitle: t\npump: {PUMP}\ndamping_ratio: 0.02\n"
                     "speeds: {start_rad_s: 0, stop_rad_s: 471.24, count: 501}\n"
                     "paper_figures: {x_amplitude: Fig. 7}\n")
    assert main(["run", str(study), "--out", str(tmp_path / "o")]) == 0
    frame = pd.read_csv(tmp_path / "o" / "sweep.csv")
    assert np.isfinite(frame[list(NUMERIC_COLUMNS)].to_numpy()).all()
    peak = frame.loc[frame.x_amp_m.idxmax(), "omega_rad_s"]
    assert peak == pytest.approx(148.44, rel=1e-3)  # damped peak at the x mode
    at_res = frame[frame.resonance == 1]
    assert len(at_res) == 3 and np.isfinite(at_res.x_amp_m).all()


def test_unknown_paper_figure_is_rejected(tmp_path, capsys):
    study = tmp_path / "d.yaml"
    study.write_text(f"kind: sweep\ntitle: t\npump: {PUMP}\n"
                     "speeds: {start_rad_s: 0, stop_rad_s: 10, count: 5}\n"
                     "paper_figures: {x_amplitude: Fig. 99}\n")
    assert main(["check", str(study)]) == 2
    assert "paper_figures.x_amplitude" in capsys.readouterr().err
