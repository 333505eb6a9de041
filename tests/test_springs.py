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


def test_springs_kind_says_when_the_pump_differs_from_the_paper_rule(tmp_path):
    """On a column-model pump the paper rule's kxx of the same geometry is far from the pump's:
    the summary says so, spring by spring, with the numbers of pump_rigidities.csv."""
    from casadi_model.loader import load_study
    from casadi_model.studies import run_study
    from tests.conftest import study_path

    table1 = (study_path("table1")).read_text()
    pump = study_path("pumps/baseline_column")
    study = tmp_path / "springs_column.yaml"
    study.write_text(
        "\n".join(
            f"pump: {pump}" if line.startswith("pump:") else line
            for line in table1.splitlines()
            if not line.startswith("reproduces:")
        )
        + "\n"
    )
    result = run_study(load_study(study))
    verdict = result.summary["pump_against_derived"]
    rows = result.tables["pump_rigidities"].set_index("spring")
    derived = result.summary["derived_rigidity"]
    assert verdict["differs"] and "column model" in verdict["note"]
    spring1 = verdict["springs"]["spring1"]
    assert spring1["source"] == "helical, column model"
    assert spring1["rel_difference"]["kxx"] == pytest.approx(
        rows.loc["spring1", "kxx"] / derived["kxx"] - 1, rel=1e-12
    )
    assert spring1["rel_difference"]["kxx"] < -0.5
    assert f"{rows.loc['spring1', 'kxx']:.5g} N/m" in verdict["note"]
    same = run_study(load_study(study_path("table1"))).summary["pump_against_derived"]
    assert not same["differs"] and same["springs"] == {}


def test_modal_result_carries_k_and_the_pump_its_spring_rigidities(baseline_pump):
    from casadi_model.assembly import mass_matrix_of, stiffness_matrix_numeric
    from casadi_model.loader import load_pump
    from casadi_model.modal import eigenmodes
    from tests.conftest import study_path

    K, M = stiffness_matrix_numeric(baseline_pump), mass_matrix_of(baseline_pump)
    modal = eigenmodes(K, M)
    np.testing.assert_array_equal(modal.stiffness_matrix, K)
    phi = modal.shapes  # Phi^T K Phi = diag(omega^2) with the K it carries
    np.testing.assert_allclose(
        phi.T @ modal.stiffness_matrix @ phi, np.diag(modal.omega_rad_s**2), atol=1e-6
    )
    column = load_pump(study_path("pumps/baseline_column"))
    rig = column.spring_rigidities()
    assert set(rig) == {s.name for s in column.springs}
    for s in column.springs:
        assert rig[s.name]["kxx"] == s.rigidity.kxx and rig[s.name]["ktz"] == s.rigidity.ktz
    assert rig["spring1"]["source"] == "helical, column model"
    assert rig["spring1"]["axial_load_N"] > 0
    assert baseline_pump.spring_rigidities()["spring1"]["source"] == "given"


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
