"""Mount metrics: decoupling, mode rotation axes, the torque-roll axis, the elastic
centre -- each against an independent construction."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from casadi_model import metrics
from casadi_model.assembly import mass_matrix_of, stiffness_matrix_numeric
from casadi_model.loader import load_pump
from casadi_model.modal import eigenmodes

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def baseline():
    pump = load_pump(ROOT / "studies" / "pumps" / "baseline.yaml")
    K, M = stiffness_matrix_numeric(pump), mass_matrix_of(pump)
    return pump, K, M, eigenmodes(K, M)


def test_decoupling_is_the_largest_kinetic_energy_fraction(baseline):
    _, _, M, modal = baseline
    for d in metrics.decoupling(modal):
        phi = modal.shapes[:, d["mode"] - 1]
        fractions = phi * (M @ phi) / (phi @ M @ phi)  # by hand
        assert d["share"] == pytest.approx(fractions.max(), rel=1e-12)
        assert d["dof"] == "x y z thx thy thz".split()[int(np.argmax(fractions))]
    # the z bounce is the one decoupled mode of the baseline (>= 90 %)
    assert [d["dof"] for d in metrics.decoupling(modal) if d["share"] >= 0.9] == ["z"]


def test_a_diagonal_system_is_perfectly_decoupled():
    modal = eigenmodes(np.diag([1.0, 2, 3, 4, 5, 6]), np.eye(6))
    assert all(d["share"] == pytest.approx(1.0) for d in metrics.decoupling(modal))


def test_points_on_a_mode_axis_move_only_along_it(baseline):
    _, _, _, modal = baseline
    for j in range(6):
        v = modal.shapes[:, j]
        axis = metrics.rotation_axis(v)
        if np.isnan(axis["pitch_m_per_rad"]):
            continue
        d, r0 = np.array(axis["direction"]), np.array(axis["point_m"])
        for s in (0.0, 0.37):  # two points of the axis
            velocity = v[:3] + np.cross(v[3:], r0 + s * d)
            along = velocity @ d
            assert np.linalg.norm(velocity - along * d) < 1e-12 * np.linalg.norm(v)
            assert along == pytest.approx(axis["pitch_m_per_rad"] * (v[3:] @ d), abs=1e-12)
    assert np.isnan(metrics.rotation_axis([1.0, 0, 0, 0, 0, 0])["pitch_m_per_rad"])


def test_torque_roll_axis_of_the_baseline_is_tilted_by_ixz(baseline):
    pump, _, M, modal = baseline
    m = pump.mass
    # J^-1 e_z with J = [[Ixx, 0, -Ixz], [0, Iyy, 0], [-Ixz, 0, Izz]] is along (Ixz, 0, Ixx)
    expected = np.array([m.Ixz, 0.0, m.Ixx]) / np.hypot(m.Ixz, m.Ixx)
    np.testing.assert_allclose(metrics.torque_roll_axis(M), expected, rtol=1e-12, atol=1e-15)
    no_product = M.copy()
    no_product[3, 5] = no_product[5, 3] = 0.0
    np.testing.assert_allclose(metrics.torque_roll_axis(no_product), [0, 0, 1], atol=1e-15)
    tra = metrics.tra_summary(modal, M)
    angles = [
        metrics.axis_angle_deg(expected, metrics.rotation_axis(modal.shapes[:, j])["direction"])
        for j in range(6)
    ]
    assert tra["angle_deg"] == pytest.approx(min(angles)) and tra["mode"] == 1 + int(
        np.argmin(angles)
    )


def test_elastic_centre_of_parallel_springs_is_their_stiffness_weighted_centre(baseline):
    pump, K, _, _ = baseline
    centre = metrics.elastic_centre(K)
    kxx = np.array([s.rigidity.kxx for s in pump.springs])
    pos = np.array([s.position for s in pump.springs])
    expected_z = kxx @ pos[:, 2] / kxx.sum()  # moments of the lateral rigidities
    assert centre["position_m"][2] == pytest.approx(expected_z, rel=1e-12)
    kzz = np.array([s.rigidity.kzz for s in pump.springs])
    assert centre["position_m"][0] == pytest.approx(kzz @ pos[:, 0] / kzz.sum(), rel=1e-12)
    assert centre["residual_coupling"] < 1e-12


def test_decoupling_conclusion_is_written_from_the_saved_numbers():
    import pandas as pd

    from casadi_model.conclusions import decoupled_part, gas_part
    from casadi_model.results import StudyResult

    saved = StudyResult.load(ROOT / "results" / "opt_decoupled")
    text = decoupled_part(saved.summary, saved.tables["variables"])
    v, start = saved.summary["verification"], saved.summary["start"]
    assert f"thz {start['shares']['thz'] * 100:.1f} % -> {v['shares']['thz'] * 100:.1f} %" in text
    assert "verified by a full eigen-analysis" in text
    levers = pd.DataFrame(
        {
            "change": ["baseline pump", "Kzz 1 -> 2", "Kxx 2 -> 1"],
            "F [N]": [10.0, 9.9, 5.0],
            "F / baseline": [1.0, 0.99, 0.5],
        }
    )
    summary = {
        "optimum": {"success": True, "variables": {"s.kxx": 1e4}, "objective": 5.0},
        "baseline_objective": 10.0,
        "objective_unit": "N",
    }
    assert "**Kxx stays the lever**" in gas_part(levers, summary, None)
    levers["F / baseline"] = [1.0, 0.5, 0.99]
    assert "**the lever becomes Kzz**" in gas_part(levers, summary, None)
