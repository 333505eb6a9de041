"""Inclined springs and per-spring damping against independent numpy
implementations written here: a rigid-body transformation of each spring's 6x6 stiffness, and a
direct complex solve of the non-proportionally damped system."""

from dataclasses import replace

import casadi as ca
import numpy as np
import pytest

from casadi_model.assembly import (
    mass_matrix_of,
    model_for,
    parameter_layout,
    parameter_vector,
    stiffness_matrix_numeric,
)
from casadi_model.errors import StudyError
from casadi_model.loader import pump_from_mapping
from casadi_model.modal import eigenmodes
from casadi_model.pump import MassProperties, pump_to_mapping
from casadi_model.response import spring_damped_steady_state, steady_state
from casadi_model.springs import (
    angles_from_axis,
    angles_from_rotation,
    rotation_from_angles,
    spring_stiffness_block,
)


# ----------------------------------------------------------------- independent numpy oracle
def np_cross(r):
    return np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]], dtype=float)


def np_axis_frame(axis, roll=0.0):
    """The axis rule of an inclined spring, written from its definition: own z = axis; own x = pump x
    projected onto the plane normal to it (pump y where the axis is along x); y = z x x; then
    roll about z by Rodrigues' formula."""
    z = np.asarray(axis, float) / np.linalg.norm(axis)
    ref = np.array([1.0, 0, 0]) if abs(abs(z[0]) - 1) > 1e-9 else np.array([0, 1.0, 0])
    x = ref - ref.dot(z) * z
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    Kz = np_cross(z)
    turn = np.eye(3) + np.sin(roll) * Kz + (1 - np.cos(roll)) * Kz @ Kz
    return np.column_stack([turn @ x, turn @ y, z])


def np_spring_block(k6, r, R3):
    """Rigid-body transformation: spring point displacement u + theta x r = T q, force in own
    axes R^T; K = T^T R diag(k6) R^T T."""
    T = np.block([[np.eye(3), -np_cross(r)], [np.zeros((3, 3)), np.eye(3)]])
    R = np.block([[R3, np.zeros((3, 3))], [np.zeros((3, 3)), R3]])
    return T.T @ R @ np.diag(k6) @ R.T @ T


def random_axis(rng):
    a = rng.normal(size=3)
    return a / np.linalg.norm(a)


def inclined(pump, orientations):
    return replace(
        pump, springs=tuple(replace(s, orientation=o) for s, o in zip(pump.springs, orientations))
    )


# ----------------------------------------------------------------------- orientation tests
def test_zero_angles_give_todays_eq8_block_exactly():
    rng = np.random.default_rng(0)
    for _ in range(10):
        params = list(np.concatenate([rng.uniform(0, 5e4, 6), rng.uniform(-0.1, 0.1, 3)]))
        a = np.asarray(ca.evalf(spring_stiffness_block(params)))
        b = np.asarray(ca.evalf(spring_stiffness_block(params, [0.0, 0.0, 0.0])))
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("seed", range(10))
def test_isotropic_spring_is_unchanged_by_any_rotation(seed):
    rng = np.random.default_rng(seed)
    k, kt = rng.uniform(1e3, 5e4), rng.uniform(0.1, 5)
    params = [k, k, k, kt, kt, kt, *rng.uniform(-0.1, 0.1, 3)]
    angles = [rng.uniform(0, np.pi), rng.uniform(-np.pi, np.pi), rng.uniform(-np.pi, np.pi)]
    a = np.asarray(ca.evalf(spring_stiffness_block(params)))
    b = np.asarray(ca.evalf(spring_stiffness_block(params, angles)))
    np.testing.assert_allclose(b, a, rtol=1e-12, atol=1e-9 * abs(a).max())


def test_axis_along_pump_x_swaps_kxx_and_kzz(baseline_pump):
    data = pump_to_mapping(baseline_pump)
    data["springs"] = [{**s, "axis": [1, 0, 0]} for s in data["springs"]]
    tilted = pump_from_mapping(data, "x.yaml")
    # own z = pump x, own x = pump y, own y = pump z: the same as an upright spring of
    # rigidities (kzz, kxx, kyy, ktz, ktx, kty)
    swapped = baseline_pump.with_rigidity(
        "suspension", {"kxx": 7490, "kzz": 19538, "ktx": 0, "ktz": 1.1551}
    )
    swapped = swapped.with_rigidity(
        "shockloop", {"kxx": 7490, "kzz": 19538, "ktx": 0, "ktz": 1.1551}
    )
    np.testing.assert_allclose(
        stiffness_matrix_numeric(tilted), stiffness_matrix_numeric(swapped), rtol=1e-12, atol=1e-9
    )
    k = np.asarray(
        ca.evalf(
            spring_stiffness_block(
                [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 0, 0, 0], angles_from_axis([1, 0, 0])
            )
        )
    )
    np.testing.assert_allclose(np.diag(k), [3.0, 1.0, 2.0, 6.0, 4.0, 5.0], atol=1e-15)


@pytest.mark.parametrize("seed", range(8))
def test_rotation_from_angles_reproduces_the_axis_rule(seed):
    rng = np.random.default_rng(seed)
    axis, roll = random_axis(rng), rng.uniform(-np.pi, np.pi)
    R = np.asarray(ca.evalf(rotation_from_angles(*angles_from_axis(axis, roll))))
    np.testing.assert_allclose(R, np_axis_frame(axis, roll), atol=1e-13)
    np.testing.assert_allclose(angles_from_rotation(R), angles_from_axis(axis, roll), atol=1e-12)


@pytest.mark.parametrize("axis", [[1, 0, 0], [-1, 0, 0], [0, 0, -1], [0, 1, 0], [0, 0, 1]])
def test_rotation_on_the_special_axes(axis):
    R = np.asarray(ca.evalf(rotation_from_angles(*angles_from_axis(axis, 0.3))))
    np.testing.assert_allclose(R, np_axis_frame(axis, 0.3), atol=1e-13)
    assert np.linalg.det(R) == pytest.approx(1.0)


@pytest.mark.parametrize("seed", range(10))
def test_random_inclined_layouts_match_an_independent_implementation(baseline_pump, seed):
    rng = np.random.default_rng(100 + seed)
    springs = []
    expected = np.zeros((6, 6))
    for s in baseline_pump.springs:
        axis, roll = random_axis(rng), rng.uniform(-np.pi, np.pi)
        k6 = np.concatenate([rng.uniform(1e3, 5e4, 3), rng.uniform(0.1, 5, 3)])
        r = rng.uniform(-0.1, 0.1, 3)
        springs.append(
            replace(
                s,
                position=tuple(r),
                orientation=angles_from_axis(axis, roll),
                rigidity=type(s.rigidity)(*k6),
            )
        )
        expected += np_spring_block(k6, r, np_axis_frame(axis, roll))
    K = stiffness_matrix_numeric(replace(baseline_pump, springs=tuple(springs)))
    np.testing.assert_allclose(K, expected, rtol=1e-12, atol=1e-10 * abs(expected).max())


def rotated_pump(pump, Q):
    """The whole pump turned by Q: inertia Q I Q^T, positions Q r, spring frames Q R."""
    I = mass_matrix_of(pump)[3:, 3:]
    Ir = Q @ I @ Q.T
    mass = MassProperties(
        pump.mass.m, Ir[0, 0], Ir[1, 1], Ir[2, 2], -Ir[0, 1], -Ir[0, 2], -Ir[1, 2]
    )
    springs = []
    for s in pump.springs:
        R = np.asarray(ca.evalf(rotation_from_angles(*s.orientation)))
        springs.append(
            replace(
                s,
                position=tuple(Q @ np.asarray(s.position)),
                orientation=angles_from_rotation(Q @ R),
            )
        )
    return replace(pump, mass=mass, springs=tuple(springs))


@pytest.mark.parametrize("seed", range(5))
def test_rotating_the_whole_pump_rotates_K_and_keeps_the_frequencies(baseline_pump, seed):
    rng = np.random.default_rng(seed)
    base = inclined(
        baseline_pump,
        [angles_from_axis(random_axis(rng), rng.uniform(-3, 3)) for _ in baseline_pump.springs],
    )
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    Q *= np.sign(np.linalg.det(Q))
    turned = rotated_pump(base, Q)
    Q6 = np.block([[Q, np.zeros((3, 3))], [np.zeros((3, 3)), Q]])
    K, K2 = stiffness_matrix_numeric(base), stiffness_matrix_numeric(turned)
    np.testing.assert_allclose(K2, Q6 @ K @ Q6.T, rtol=1e-10, atol=1e-9 * abs(K).max())
    w1 = eigenmodes(K, mass_matrix_of(base)).omega_rad_s
    w2 = eigenmodes(K2, mass_matrix_of(turned)).omega_rad_s
    np.testing.assert_allclose(w2, w1, rtol=1e-10)


def test_angles_are_named_in_the_parameter_vector(baseline_pump):
    pump = inclined(baseline_pump, [(0.2, 0.3, 0.4)] + [(0.0, 0.0, 0.0)] * 4)
    layout, p = parameter_layout(pump), parameter_vector(pump)
    assert p[layout.index("spring1.tilt_rad")] == 0.2
    assert p[layout.index("spring1.roll_rad")] == 0.4
    assert layout.tail_index(0, "azimuth_rad") == layout.index("spring1.azimuth_rad")
    assert layout.spring_index(4, "rz") == layout.index("shockloop.rz") == 13 + 44
    assert len(set(layout.names)) == layout.size == p.size


# ------------------------------------------------------------------------ file keys (bad input)
def spring_file(baseline_pump, **extra):
    data = pump_to_mapping(baseline_pump)
    data["springs"][0].update(extra)
    return data


def test_file_axis_and_rotation_round_trip(baseline_pump):
    R = np_axis_frame([0.2, -0.3, 0.9], 0.5)
    a = pump_from_mapping(spring_file(baseline_pump, axis=[0.2, -0.3, 0.9], roll_rad=0.5), "f")
    b = pump_from_mapping(spring_file(baseline_pump, rotation=R.tolist()), "f")
    np.testing.assert_allclose(a.springs[0].orientation, b.springs[0].orientation, atol=1e-12)
    c = pump_from_mapping(pump_to_mapping(a), "f")
    np.testing.assert_allclose(c.springs[0].orientation, a.springs[0].orientation, atol=1e-12)


@pytest.mark.parametrize(
    "extra, key, words",
    [
        ({"axis": [0, 0, 0]}, "springs[0].axis", "non-zero axis"),
        ({"rotation": [[1, 0, 0], [0, 1, 0], [0, 0.01, 1]]}, "springs[0].rotation", "orthonormal"),
        ({"rotation": [[1, 0, 0], [0, 1, 0], [0, 0, -1]]}, "springs[0].rotation", "determinant +1"),
        ({"axis": [0, 0, 1], "rotation": np.eye(3).tolist()}, "springs[0].rotation", "not both"),
        ({"rotation": np.eye(3).tolist(), "roll_rad": 0.1}, "springs[0].roll_rad", "no roll_rad"),
        ({"axis": [0, 1]}, "springs[0].axis", "a list of 3"),
        ({"damping": {"c": [1, 2, 3]}}, "springs[0].damping.c", "a list of 6"),
        ({"damping": {"loss_factor": -0.1}}, "springs[0].damping.loss_factor", "loss factor"),
    ],
)
def test_bad_mount_keys_are_one_line_errors(baseline_pump, extra, key, words):
    with pytest.raises(StudyError) as err:
        pump_from_mapping(spring_file(baseline_pump, **extra), "pump.yaml")
    msg = str(err.value)
    assert msg.startswith(f"pump.yaml: {key}: ") and words in msg and "\n" not in msg


def test_rotation_within_tolerance_is_reorthonormalised(baseline_pump):
    R = np.eye(3) + 4e-7 * np.array([[0, 1, 0], [0, 0, 0], [0, 0, 1]])
    pump = pump_from_mapping(spring_file(baseline_pump, rotation=R.tolist()), "f")
    np.testing.assert_allclose(pump.springs[0].orientation, 0.0, atol=1e-6)


# --------------------------------------------------------------------------- per-spring damping
def np_damped_solve(pump, w, eta, c6):
    """Direct complex solve: (K + i sum eta_i K_i + i w sum C_i - w^2 M) X = F, with each
    spring's viscous block built like its stiffness (own axes, rigid-body transfer)."""
    Z = -(w**2) * mass_matrix_of(pump) + 0j
    for s, e, c in zip(pump.springs, eta, c6):
        R3 = np.asarray(ca.evalf(rotation_from_angles(*s.orientation)))
        Ks = np_spring_block(np.asarray(s.rigidity.as_tuple()), np.asarray(s.position), R3)
        Cs = np_spring_block(np.asarray(c), np.asarray(s.position), R3)
        Z += (1 + 1j * e) * Ks + 1j * w * Cs
    F = model_for(pump).evaluate("harmonic_force", parameter_vector(pump))[:, 0]
    return np.linalg.solve(Z, F), Z


def damped(pump, eta, c6):
    return replace(
        pump,
        springs=tuple(
            replace(s, loss_factor=e, viscous=tuple(c)) for s, e, c in zip(pump.springs, eta, c6)
        ),
    )


def test_vanishing_loss_factor_gives_the_undamped_response(baseline_pump):
    pump = damped(baseline_pump, [1e-12] * 5, [(0,) * 6] * 5)
    a = spring_damped_steady_state(pump)
    b = steady_state(baseline_pump)
    np.testing.assert_allclose(a.amplitude, b.amplitude, rtol=1e-9, atol=1e-18)
    np.testing.assert_allclose(a.transmitted_force_N, b.transmitted_force_N, rtol=1e-9)
    assert a.energy["paper_total_J"] == pytest.approx(b.energy["paper_total_J"], rel=1e-9)


def test_equal_loss_factors_equal_a_proportional_complex_stiffness_solve(baseline_pump):
    eta = 0.08
    pump = damped(inclined(baseline_pump, [(0.3, 1.0, 0.2)] * 5), [eta] * 5, [(0,) * 6] * 5)
    r = spring_damped_steady_state(pump)
    K, M = stiffness_matrix_numeric(pump), mass_matrix_of(pump)
    F = r.force[:, 0]
    X = np.linalg.solve((1 + 1j * eta) * K - pump.excitation.speed**2 * M, F)
    np.testing.assert_allclose(r.amplitude[:, 0], X, rtol=1e-10)


@pytest.mark.parametrize("seed", range(4))
def test_viscous_and_hysteretic_springs_match_a_direct_complex_solve(baseline_pump, seed):
    rng = np.random.default_rng(seed)
    eta = rng.uniform(0, 0.1, 5)
    c6 = [rng.uniform(0, 30, 6) for _ in range(5)]
    base = inclined(
        baseline_pump, [angles_from_axis(random_axis(rng), rng.uniform(-3, 3)) for _ in range(5)]
    )
    pump = damped(base, eta, c6)
    w = rng.uniform(100, 500)
    r = spring_damped_steady_state(pump, speed=w)
    X, Z = np_damped_solve(pump.with_excitation(speed=w), w, eta, c6)
    np.testing.assert_allclose(r.amplitude[:, 0], X, rtol=1e-9)
    # transmitted force includes the dampers: (K + i B) X = Z X + w^2 M X
    T = (Z + w**2 * mass_matrix_of(pump)) @ X
    np.testing.assert_allclose(r.transmitted[:, 0], T, rtol=1e-9)
    np.testing.assert_allclose(r.spring_forces.sum(axis=0)[:, 0], T[0:3], rtol=1e-9)
    # energy dissipated per cycle equals the work of the force
    assert r.dissipated_J[0] > 0
    assert r.dissipated_J[0] == pytest.approx(r.input_work_J[0], rel=1e-9)
    assert r.input_work_J[0] == pytest.approx(
        -np.pi * np.imag(np.conj(r.force[:, 0]) @ X), rel=1e-9
    )


def test_spring_damped_frame_reports_magnitudes_and_phases(baseline_pump):
    r = spring_damped_steady_state(damped(baseline_pump, [0.05] * 5, [(0,) * 6] * 5))
    frame = r.to_frame()
    assert "z_phase_rad" in frame.columns
    assert frame.loc[1, "x_m"] == pytest.approx(abs(r.amplitude[0, 0]))


def test_modal_damping_in_the_new_solve_equals_todays_modal_solve(baseline_pump):
    a = spring_damped_steady_state(baseline_pump, damping_ratio=0.03)
    b = steady_state(baseline_pump, damping_ratio=0.03)
    np.testing.assert_allclose(a.amplitude, b.amplitude, rtol=1e-10)
    np.testing.assert_allclose(a.transmitted, b.transmitted, rtol=1e-10)
    for k in b.energy:
        assert a.energy[k] == pytest.approx(b.energy[k], rel=1e-10)


def test_model_for_lists_the_inclined_springs(baseline_pump):
    from casadi_model.assembly import model_key

    pump = inclined(
        baseline_pump,
        [(0.2, 0.0, 0.0), (0.0, 1.3, 0.0), (0.0, 0.0, 0.1), (0.0, 0.0, 0.0), (1.0, 2.0, 3.0)],
    )
    assert model_key(pump) == (5, (1,), (), (0, 2, 4), False)
    assert model_for(pump).inclined == (0, 2, 4)
    # azimuth alone (tilt 0) is no rotation: the upright block is exact
    turned = inclined(baseline_pump, [(0.0, 1.3, 0.0)] * 5)
    np.testing.assert_array_equal(
        stiffness_matrix_numeric(turned), stiffness_matrix_numeric(baseline_pump)
    )
    R = np.asarray(ca.evalf(rotation_from_angles(0.0, 1.3, 0.0)))
    np.testing.assert_allclose(R, np.eye(3), atol=1e-16)


def test_steady_state_of_an_inclined_pump_agrees_with_the_direct_complex_solve(baseline_pump):
    rng = np.random.default_rng(7)
    pump = inclined(baseline_pump, [angles_from_axis(random_axis(rng), 0.3) for _ in range(5)])
    a = steady_state(pump)
    b = spring_damped_steady_state(pump)
    np.testing.assert_allclose(a.amplitude, b.amplitude, rtol=1e-10)
    np.testing.assert_allclose(a.spring_forces, b.spring_forces, rtol=1e-9, atol=1e-12)
    X, _ = np_damped_solve(pump, pump.excitation.speed, [0.0] * 5, [(0,) * 6] * 5)
    np.testing.assert_allclose(a.amplitude[:, 0], X, rtol=1e-10)


def test_energies_and_casadi_sweep_of_an_inclined_pump_use_its_inclined_stiffness(baseline_pump):
    from casadi_model.energy import energies
    from casadi_model.sweeps import casadi_sweep, modal_sweep

    rng = np.random.default_rng(11)
    pump = inclined(baseline_pump, [angles_from_axis(random_axis(rng), 0.0) for _ in range(5)])
    e = energies(pump)
    r = steady_state(pump)
    for k in ("paper_total_J", "cycle_mean_total_J", "transmitted_force_N"):
        assert e[k] == pytest.approx(r.energy[k], rel=1e-10)
    assert e["paper_total_J"] != pytest.approx(energies(baseline_pump)["paper_total_J"], rel=1e-3)
    speeds = [250.0, 361.0, 420.0]
    direct, modal = casadi_sweep(pump, speeds), modal_sweep(pump, speeds)
    np.testing.assert_allclose(
        direct["transmitted_force_N"], modal.values["transmitted_force_N"], rtol=1e-8
    )
