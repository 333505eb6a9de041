"""Spring rigidities (FINDINGS.md s.1) and the Eq. 8 block of one spring."""

import math

import casadi as ca
import numpy as np
import pytest

from casadi_model.paper import PUBLISHED
from casadi_model.springs import (
    helical_spring_rigidities,
    spring_stiffness_block,
    wire_second_moment,
)

TABLE1 = dict(wire_diameter=1.2e-3, mean_radius=7.0e-3, active_coils=1, E=206842e6, G=79290e6)


def eq8_as_printed(kxx, kyy, kzz, ktx, kty, ktz, rx, ry, rz):
    """Eq. 8 typed entry by entry from the paper (an independent oracle)."""
    return np.array(
        [
            [kxx, 0, 0, 0, rz * kxx, -ry * kxx],
            [0, kyy, 0, -rz * kyy, 0, rx * kyy],
            [0, 0, kzz, ry * kzz, -rx * kzz, 0],
            [
                0,
                -rz * kyy,
                ry * kzz,
                ktx + ry**2 * kzz + rz**2 * kyy,
                -rx * ry * kzz,
                -rx * rz * kyy,
            ],
            [
                rz * kxx,
                0,
                -rx * kzz,
                -rx * ry * kzz,
                kty + rz**2 * kxx + rx**2 * kzz,
                -ry * rz * kxx,
            ],
            [
                -ry * kxx,
                rx * kyy,
                0,
                -rx * rz * kyy,
                -ry * rz * kxx,
                ktz + ry**2 * kxx + rx**2 * kyy,
            ],
        ],
        dtype=float,
    )


def test_table1_geometry_gives_the_papers_rounded_rigidities():
    kxx, kyy, kzz, *_ = helical_spring_rigidities(**TABLE1)
    for ours, key in ((kxx, "rigidity.kxx"), (kzz, "rigidity.kzz")):
        assert abs(ours - PUBLISHED[key].value) <= PUBLISHED[key].half_unit
    # the text prints Kyy = 19358, a transposition of 19538 (Kxx = Kyy for a helical spring)
    assert kyy == kxx and PUBLISHED["rigidity.kyy"].text == "19358"


def test_wire_second_moment_matches_table1():
    pub = PUBLISHED["table1.wire_second_moment_mm4"]
    assert abs(wire_second_moment(1.2e-3) * 1e12 - pub.value) <= pub.half_unit


def test_shear_rigidity_identity_E_I_over_pi_r3():
    kxx = helical_spring_rigidities(**TABLE1)[0]
    assert kxx == pytest.approx(TABLE1["E"] * wire_second_moment(1.2e-3) / (math.pi * 7e-3**3))


def test_closed_form_flexural_rigidity_is_near_given_value():
    # G I / r is the nearest closed form to the given 1.1551 N m/rad (-0.19 %)
    gi_r = TABLE1["G"] * wire_second_moment(1.2e-3) / 7e-3
    assert gi_r / PUBLISHED["rigidity.ktheta"].value - 1 == pytest.approx(-0.0019, abs=5e-4)


def test_rigidities_scale_with_coils_and_geometry():
    one = np.array(helical_spring_rigidities(**TABLE1)[:3])
    three = np.array(helical_spring_rigidities(**{**TABLE1, "active_coils": 3})[:3])
    np.testing.assert_allclose(three, one / 3)
    thick = np.array(helical_spring_rigidities(**{**TABLE1, "wire_diameter": 2.4e-3})[:3])
    np.testing.assert_allclose(thick, one * 16)


@pytest.mark.parametrize("seed", range(20))
def test_spring_block_matches_eq8_as_printed(seed):
    rng = np.random.default_rng(seed)
    params = np.concatenate(
        [rng.uniform(0, 5e4, 3), rng.uniform(0, 5, 3), rng.uniform(-0.1, 0.1, 3)]
    )
    ours = np.asarray(ca.evalf(spring_stiffness_block(list(params))))
    np.testing.assert_allclose(ours, eq8_as_printed(*params), rtol=1e-13, atol=1e-10)
    assert np.allclose(ours, ours.T)
    assert np.linalg.eigvalsh(ours).min() > -1e-8 * np.abs(ours).max()


def test_spring_at_the_centre_of_mass_adds_only_its_diagonal():
    k = np.asarray(ca.evalf(spring_stiffness_block([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 0.0, 0.0, 0.0])))
    np.testing.assert_array_equal(k, np.diag([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]))


def test_table1_study_compares_every_table1_number():
    from casadi_model.loader import load_study
    from casadi_model.studies import run_study
    from tests.conftest import study_path

    comp = run_study(load_study(study_path("table1"))).tables["paper_comparison"]
    status = dict(zip(comp.quantity.str.split(":").str[0], comp.status))
    assert status == {
        "rigidity.kxx": "pass",
        "rigidity.kyy": "miss",
        "rigidity.kzz": "pass",
        "rigidity.ktheta": "miss",
        "table1.wire_second_moment_mm4": "pass",
        "table1.reciprocating_mass": "miss",
    }
    assert comp.note[comp.status == "miss"].str.len().min() > 40  # every miss explained


@pytest.mark.parametrize("seed", range(5))
def test_zero_orientation_angles_reproduce_eq8_as_printed_exactly(seed):
    rng = np.random.default_rng(50 + seed)
    params = np.concatenate(
        [rng.uniform(0, 5e4, 3), rng.uniform(0, 5, 3), rng.uniform(-0.1, 0.1, 3)]
    )
    ours = np.asarray(ca.evalf(spring_stiffness_block(list(params), [0.0, 0.0, 0.0])))
    plain = np.asarray(ca.evalf(spring_stiffness_block(list(params))))
    np.testing.assert_array_equal(ours, plain)
    np.testing.assert_allclose(ours, eq8_as_printed(*params), rtol=1e-13, atol=1e-10)


def test_axis_along_pump_y_is_eq8_with_permuted_rigidities():
    # axis = pump y: own x = pump x, own y = z x x = -pump z, own z = pump y
    from casadi_model.springs import angles_from_axis

    params = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 0.02, -0.03, 0.05]
    k = np.asarray(ca.evalf(spring_stiffness_block(params, angles_from_axis([0, 1, 0]))))
    np.testing.assert_allclose(
        k, eq8_as_printed(1.0, 3.0, 2.0, 4.0, 6.0, 5.0, *params[6:]), atol=1e-14
    )
