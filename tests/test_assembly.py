"""M (Eq. 7), K (Eq. 8 summed over springs), forces: random pumps against an independent
implementation, and the invariants."""

import numpy as np
import pytest

from casadi_model.assembly import (
    mass_matrix_of,
    model_for,
    parameter_layout,
    parameter_vector,
    stiffness_matrix_numeric,
)
from casadi_model.paper import K_PRINTED, PUBLISHED
from casadi_model.pump import Excitation, MassProperties, Pump, Rigidity, Spring
from tests.test_springs import eq8_as_printed


def random_pump(rng, n_springs=None):
    n = n_springs or int(rng.integers(1, 9))
    springs = tuple(
        Spring(
            name=f"s{i}",
            position=tuple(rng.uniform(-0.1, 0.1, 3)),
            rigidity=Rigidity(*rng.uniform(1e3, 5e4, 3), *rng.uniform(0.1, 5, 3)),
            group="g" if i % 2 else None,
        )
        for i in range(n)
    )
    a = rng.uniform(0.005, 0.03, 3)
    mass = MassProperties(
        float(rng.uniform(1, 10)),
        a[0] + a[1],
        a[1] + a[2],
        a[0] + a[2],
        *rng.uniform(-0.002, 0.002, 3),
    )
    exc = Excitation(
        float(rng.uniform(50, 500)), 0.1, 0.005, 0.02, float(rng.uniform(-0.03, 0.03)), (1, 2)
    )
    return Pump(mass=mass, gravity=9.81, springs=springs, excitation=exc)


@pytest.mark.parametrize("seed", range(25))
def test_random_pump_k_matches_independent_sum_of_eq8(seed):
    pump = random_pump(np.random.default_rng(seed))
    expected = sum(eq8_as_printed(*s.parameters()) for s in pump.springs)
    K = stiffness_matrix_numeric(pump)
    np.testing.assert_allclose(K, expected, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(K, K.T, atol=1e-9)
    assert np.linalg.eigvalsh(K).min() > -1e-8 * np.abs(K).max()


@pytest.mark.parametrize("seed", range(10))
def test_random_pump_mass_matrix_is_eq7(seed):
    pump = random_pump(np.random.default_rng(100 + seed))
    m = pump.mass
    expected = np.zeros((6, 6))
    expected[:3, :3] = m.m * np.eye(3)
    expected[3:, 3:] = [[m.Ixx, -m.Ixy, -m.Ixz], [-m.Ixy, m.Iyy, -m.Iyz], [-m.Ixz, -m.Iyz, m.Izz]]
    np.testing.assert_array_equal(mass_matrix_of(pump), expected)


def test_baseline_reproduces_every_printed_k_entry(baseline_pump):
    K = stiffness_matrix_numeric(baseline_pump)
    for i in range(6):
        for j in range(6):
            pub = K_PRINTED[min(i, j)][max(i, j)]
            half = PUBLISHED[
                f"K[{'x y z thx thy thz'.split()[min(i, j)]},{'x y z thx thy thz'.split()[max(i, j)]}]"
            ].half_unit
            assert abs(K[i, j] - float(pub)) <= half, (i, j, K[i, j], pub)


def test_rigid_body_without_springs_has_singular_k():
    rng = np.random.default_rng(3)
    pump = random_pump(rng, 1)
    zero = Spring("free", (0.0, 0.0, 0.0), Rigidity(0, 0, 0, 0, 0, 0))
    free = Pump(pump.mass, 9.81, (zero,), pump.excitation)
    K = stiffness_matrix_numeric(free)
    np.testing.assert_array_equal(K, np.zeros((6, 6)))


def test_single_axial_spring_off_axis_leaves_free_directions():
    # one spring with only kzz: K has rank 1 -- the library handles a semi-definite K
    pump = random_pump(np.random.default_rng(4), 1)
    s = Spring("z", (0.02, 0.01, -0.05), Rigidity(0, 0, 1000.0, 0, 0, 0))
    K = stiffness_matrix_numeric(Pump(pump.mass, 9.81, (s,), pump.excitation))
    assert np.linalg.matrix_rank(K, tol=1e-9) == 1


def test_parameter_layout_names_and_vector_agree(baseline_pump):
    layout = parameter_layout(baseline_pump)
    p = parameter_vector(baseline_pump)
    assert layout.size == p.size == len(layout.names) == 13 + 9 * 5 + 10 * 5 + 1  # + tail
    assert p[layout.index("shockloop.kzz")] == 7490.0
    assert p[layout.index("excitation.speed")] == 361.0
    assert layout.spring_index(4, "rz") == layout.index("shockloop.rz")


def test_gravity_and_harmonic_forces(baseline_pump):
    model = model_for(baseline_pump.with_excitation(harmonics=(1, 2)))
    p = parameter_vector(baseline_pump)
    Fg = model.evaluate("gravity_force", p).ravel()
    np.testing.assert_allclose(Fg, [0, 0, -6.159 * 9.81, 0, 0, 0])
    F = model.evaluate("harmonic_force", p)
    e = baseline_pump.excitation
    a1 = e.reciprocating_mass * e.crank_radius * e.speed**2
    np.testing.assert_allclose(F[:, 0], a1 * np.array([1, 0, 0, 0, -e.cylinder_offset, 0]))
    np.testing.assert_allclose(F[:, 1], F[:, 0] * e.crank_radius / e.rod_length)


@pytest.mark.parametrize("seed", range(10))
def test_steady_state_solves_the_equations_of_motion(seed):
    pump = random_pump(np.random.default_rng(200 + seed), 6)
    model = model_for(pump.with_excitation(harmonics=(1, 2)))
    p = parameter_vector(pump)
    K, M = model.evaluate("stiffness_matrix", p), model.evaluate("mass_matrix", p)
    X, F = model.evaluate("harmonic_amplitudes", p), model.evaluate("harmonic_force", p)
    w = pump.excitation.speed
    for j, h in enumerate((1, 2)):
        np.testing.assert_allclose(
            (K - (h * w) ** 2 * M) @ X[:, j], F[:, j], rtol=1e-9, atol=1e-9 * np.abs(F).max()
        )
        # energy balance of the undamped steady state: 2 (PE - KE) amplitudes = F . X
        pe = 0.5 * X[:, j] @ K @ X[:, j]
        ke = 0.5 * (h * w) ** 2 * X[:, j] @ M @ X[:, j]
        assert pe - ke == pytest.approx(0.5 * F[:, j] @ X[:, j], rel=1e-8, abs=1e-14)
    xs = model.evaluate("static_displacement", p).ravel()
    np.testing.assert_allclose(K @ xs, model.evaluate("gravity_force", p).ravel(), atol=1e-9)


def test_static_limit_of_the_harmonic_response(baseline_pump):
    model = model_for(baseline_pump)
    p = parameter_vector(baseline_pump)
    K = model.evaluate("stiffness_matrix", p)
    p[8] = 1e-3  # Omega -> 0: the response tends to K^-1 F
    X = model.evaluate("harmonic_amplitudes", p)[:, 0]
    F = model.evaluate("harmonic_force", p)[:, 0]
    np.testing.assert_allclose(X, np.linalg.solve(K, F), rtol=1e-7)
