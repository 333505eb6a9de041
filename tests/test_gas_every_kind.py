"""The gas-torque pump through every kind that takes extra loads (issue 18): each study of it
carries ``gas_torque`` and its figure, and the body moment reaches the analysis -- checked
against an independent solve, not merely present."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from casadi_model.assembly import mass_matrix_of, stiffness_matrix_numeric
from casadi_model.loader import load_pump, load_study
from casadi_model.response import steady_state
from casadi_model.studies import run_study

ROOT = Path(__file__).resolve().parents[1]
PUMP = ROOT / "studies" / "pumps" / "gas_baseline.yaml"


@pytest.fixture(scope="module")
def pump():
    return load_pump(PUMP)


def run_kind(tmp_path, text: str):
    path = tmp_path / "study.yaml"
    path.write_text(f"title: gas torque through every kind\npump: {PUMP}\n{text}")
    result = run_study(load_study(path))
    assert result.summary["gas_torque"]["harmonics"] == list(range(1, 11))
    assert "gas_torque" in result.figures and "gas_torque" in result.tables
    return result


def gas_only_amplitudes(pump):
    """(6, H) complex response to the gas moment alone, by numpy from M and K."""
    K, M = stiffness_matrix_numeric(pump), mass_matrix_of(pump)
    g = pump.excitation.gas.torque
    out = []
    for h, m, phi in zip(g.harmonics, g.moment_Nm, g.phase_rad):
        force = np.zeros(6, dtype=complex)
        force[5] = m * np.exp(1j * phi)
        out.append(np.linalg.solve(K - (h * pump.excitation.speed) ** 2 * M, force))
    return np.array(out).T


def test_response_of_the_harmonics_above_the_crank_is_the_gas_moment_alone(pump):
    r = steady_state(pump)
    expected = gas_only_amplitudes(pump)
    assert r.harmonics == tuple(range(1, 11))
    np.testing.assert_allclose(r.amplitude[:, 2:], expected[:, 2:], rtol=1e-9, atol=1e-18)
    # harmonics 1, 2: the crank's (x-z-thy block) plus the gas moment's (y-thx-thz block)
    np.testing.assert_allclose(r.amplitude[[1, 3, 5], :2], expected[[1, 3, 5], :2], rtol=1e-9)
    assert np.abs(expected[5]).max() > 1e-6  # the yaw is driven (rad)


def test_modal_and_response_studies_carry_the_gas_torque(tmp_path, pump):
    modal = run_kind(tmp_path, "kind: modal\n")
    assert len(modal.summary["natural_frequencies_rad_s"]) == 6
    response = run_kind(tmp_path, "kind: response\n")
    g = pump.excitation.gas.torque
    assert response.summary["gas_torque"]["moment_Nm"] == pytest.approx(g.moment_Nm.tolist())


def test_sweep_at_the_running_speed_equals_the_response(tmp_path, pump):
    sweep = run_kind(
        tmp_path, "kind: sweep\nspeeds: {start_rad_s: 300.0, stop_rad_s: 361.0, count: 3}\n"
    )
    at = next(iter(sweep.summary["variants"].values()))["at_running_speed"]
    r = steady_state(pump)
    assert at["transmitted_moment_Nm"] == pytest.approx(
        float(np.sum(r.transmitted_moment_Nm)), rel=1e-9
    )
    assert at["transmitted_force_N"] == pytest.approx(
        float(np.sum(r.transmitted_force_N)), rel=1e-9
    )


def test_time_history_integrates_the_gas_moment(tmp_path):
    th = run_kind(tmp_path, "kind: time_history\nwindow: {t_end_s: 0.05, samples: 101}\n")
    assert th.summary["agrees_with_exact"]
    peak = th.summary["peak"]
    assert peak["thz"] > 1e-6  # the slider crank alone leaves the y-thx-thz block at rest
