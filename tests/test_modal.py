"""Modal analysis: invariants, normalisations, MAC, and the paper's baseline frequencies."""

import numpy as np
import pytest

from casadi_model.assembly import mass_matrix_of, stiffness_matrix_numeric
from casadi_model.modal import eigenmodes, mac, paper_order, paper_order_baseline, track_modes
from casadi_model.paper import CONDITION_RIGIDITY, TABLE2
from tests.test_assembly import random_pump

PAPER = {c: [float(TABLE2[c][f"f{i}"]) for i in range(1, 7)] for c in TABLE2}


@pytest.mark.parametrize("seed", range(15))
def test_modes_are_mass_orthonormal_and_solve_the_eigenproblem(seed):
    pump = random_pump(np.random.default_rng(seed), 5)
    K, M = stiffness_matrix_numeric(pump), mass_matrix_of(pump)
    r = eigenmodes(K, M)
    np.testing.assert_allclose(r.shapes.T @ M @ r.shapes, np.eye(6), atol=1e-10)
    np.testing.assert_allclose(
        r.shapes.T @ K @ r.shapes, np.diag(r.omega_rad_s**2), atol=1e-8 * r.omega_rad_s.max() ** 2
    )
    assert np.all(np.diff(r.omega_rad_s) >= 0)
    np.testing.assert_allclose(r.energy_share_pct.sum(axis=1), 100.0)
    np.testing.assert_allclose(np.linalg.norm(r.paper_shapes, axis=0), 1.0)
    # free-vibration energy balance per mode: omega^2 phi' M phi = phi' K phi
    for j in range(6):
        phi = r.shapes[:, j]
        assert r.omega_rad_s[j] ** 2 * phi @ M @ phi == pytest.approx(phi @ K @ phi, rel=1e-9)
    # unit 2-norm shapes are eigenvectors of inv(M) K (the paper's normalisation)
    A = np.linalg.solve(M, K)
    for j in range(6):
        v = r.paper_shapes[:, j]
        np.testing.assert_allclose(A @ v, r.omega_rad_s[j] ** 2 * v, atol=1e-6 * np.abs(A).max())


def test_free_rigid_body_has_six_zero_frequencies():
    r = eigenmodes(np.zeros((6, 6)), np.diag([2.0, 2, 2, 0.1, 0.2, 0.3]))
    np.testing.assert_array_equal(r.omega_rad_s, np.zeros(6))


def test_mac_of_a_mode_set_with_itself_is_identity_mass_weighted(baseline_pump):
    M = mass_matrix_of(baseline_pump)
    r = eigenmodes(stiffness_matrix_numeric(baseline_pump), M)
    np.testing.assert_allclose(mac(r.shapes, r.shapes, M), np.eye(6), atol=1e-12)
    order, values = track_modes(r, r)
    assert order == list(range(6)) and np.allclose(values, 1)


def test_baseline_frequencies_within_printed_digits(baseline_pump):
    r = eigenmodes(stiffness_matrix_numeric(baseline_pump), mass_matrix_of(baseline_pump))
    order = paper_order_baseline(r, PAPER["baseline"])
    np.testing.assert_allclose(r.omega_rad_s[order], PAPER["baseline"], atol=0.005)
    assert [r.dominant_dof[j] for j in order] == ["x", "thy", "z", "thx", "thz", "y"]


@pytest.mark.parametrize("condition", ["condition1", "condition2"])
def test_condition_frequencies_tracked_by_mac(baseline_pump, condition):
    M = mass_matrix_of(baseline_pump)
    base = eigenmodes(stiffness_matrix_numeric(baseline_pump), M)
    border = paper_order_baseline(base, PAPER["baseline"])
    pump = baseline_pump.with_rigidity("suspension", CONDITION_RIGIDITY[condition])
    r = eigenmodes(stiffness_matrix_numeric(pump), M)
    order, values = paper_order(r, base, border)
    ours = r.omega_rad_s[order]
    # f1..f4 follow the mode shapes; the paper's f5/f6 at condition 1 are swapped relative
    # to shape tracking (FINDINGS.md s.4): compare f5, f6 as a set
    np.testing.assert_allclose(ours[:4], PAPER[condition][:4], atol=0.005)
    np.testing.assert_allclose(sorted(ours[4:]), sorted(PAPER[condition][4:]), atol=0.005)
    assert values[:4].min() > 0.9
