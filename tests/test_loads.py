"""Extra harmonic loads: a force at a point, phases, the slider-crank switch."""

from dataclasses import replace

import numpy as np
import pytest

from casadi_model.assembly import (
    mass_matrix_of,
    model_for,
    parameter_vector,
    stiffness_matrix_numeric,
)
from casadi_model.errors import StudyError
from casadi_model.loader import pump_from_mapping
from casadi_model.pump import HarmonicLoad, pump_to_mapping
from casadi_model.response import spring_damped_steady_state


def with_loads(pump, loads, slider_crank=True):
    return replace(
        pump, excitation=replace(pump.excitation, loads=tuple(loads), slider_crank=slider_crank)
    )


def complex_force(pump):
    model = model_for(pump)
    re, im = model.function("harmonic_force_complex")(parameter_vector(pump))
    return np.asarray(re) + 1j * np.asarray(im), model.harmonics


def test_force_at_a_point_equals_the_force_at_the_com_plus_its_moment(baseline_pump):
    F, rho = np.array([3.0, -2.0, 5.0]), np.array([0.04, -0.01, 0.07])
    at_point = with_loads(baseline_pump, [HarmonicLoad(2, tuple(F), point_m=tuple(rho))], False)
    at_com = with_loads(
        baseline_pump, [HarmonicLoad(2, tuple(F), moment_Nm=tuple(np.cross(rho, F)))], False
    )
    a, harmonics = complex_force(at_point)
    b, _ = complex_force(at_com)
    assert harmonics == (1, 2)
    np.testing.assert_allclose(a, b, rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(a[:, 1].real, np.concatenate([F, np.cross(rho, F)]), rtol=1e-15)
    ra, rb = spring_damped_steady_state(at_point), spring_damped_steady_state(at_com)
    np.testing.assert_allclose(ra.amplitude, rb.amplitude, rtol=1e-12, atol=1e-20)


def test_loads_of_one_harmonic_add_as_complex_amplitudes(baseline_pump):
    f1, f2 = np.array([1.0, 0.5, 0.0]), np.array([0.0, 2.0, -1.0])
    p1, p2 = 0.4, 2.1
    two = with_loads(
        baseline_pump,
        [HarmonicLoad(1, tuple(f1), phase_rad=p1), HarmonicLoad(1, tuple(f2), phase_rad=p2)],
        False,
    )
    F, _ = complex_force(two)
    total = f1 * np.exp(1j * p1) + f2 * np.exp(1j * p2)
    np.testing.assert_allclose(F[0:3, 0], total, rtol=1e-14)
    # the undamped response to the phased load: X = (K - Omega^2 M)^-1 F, complex
    w = two.excitation.speed
    A = stiffness_matrix_numeric(two) - w**2 * mass_matrix_of(two)
    r = spring_damped_steady_state(two)
    np.testing.assert_allclose(r.amplitude[:, 0], np.linalg.solve(A, F[:, 0]), rtol=1e-10)
    model = model_for(two)
    p = parameter_vector(two)
    X = model.evaluate("harmonic_amplitudes", p)[:, 0]
    np.testing.assert_allclose(X, np.linalg.solve(A, F[:, 0].real), rtol=1e-10)


def test_two_equal_loads_in_quadrature_make_one_of_root_two_at_45_degrees(baseline_pump):
    quad = with_loads(
        baseline_pump,
        [HarmonicLoad(1, (1.0, 0, 0)), HarmonicLoad(1, (1.0, 0, 0), phase_rad=np.pi / 2)],
        False,
    )
    one = with_loads(
        baseline_pump, [HarmonicLoad(1, (np.sqrt(2), 0, 0), phase_rad=np.pi / 4)], False
    )
    np.testing.assert_allclose(complex_force(quad)[0], complex_force(one)[0], atol=1e-15)


def test_slider_crank_off_without_loads_gives_zero_response(baseline_pump):
    off = with_loads(baseline_pump, [], slider_crank=False)
    r = spring_damped_steady_state(off)
    assert np.all(r.force == 0) and np.all(r.amplitude == 0) and np.all(r.transmitted == 0)
    assert r.energy["cycle_mean_total_J"] == 0.0
    np.testing.assert_allclose(r.static, spring_damped_steady_state(baseline_pump).static)


def test_a_load_on_its_own_harmonic_is_solved_beside_the_crank(baseline_pump):
    pump = with_loads(baseline_pump, [HarmonicLoad(3, moment_Nm=(0, 0, 0.5))])
    r = spring_damped_steady_state(pump)
    assert r.harmonics == (1, 3)
    w = 3 * pump.excitation.speed
    A = stiffness_matrix_numeric(pump) - w**2 * mass_matrix_of(pump)
    np.testing.assert_allclose(
        r.amplitude[:, 1], np.linalg.solve(A, [0, 0, 0, 0, 0, 0.5]), rtol=1e-10
    )
    crank_only = spring_damped_steady_state(baseline_pump)
    np.testing.assert_allclose(r.amplitude[:, 0], crank_only.amplitude[:, 0], rtol=1e-12)


def test_default_excitation_keeps_todays_force(baseline_pump):
    model = model_for(baseline_pump)
    p = parameter_vector(baseline_pump)
    F = model.evaluate("harmonic_force", p)
    assert F[0, 0] == pytest.approx(0.10779 * 0.0054774 * 361.0**2, rel=1e-15)
    assert np.all(complex_force(baseline_pump)[0].imag == 0)


# ------------------------------------------------------------------------ pump-file keys
def load_file(baseline_pump, loads, **extra):
    data = pump_to_mapping(baseline_pump)
    data["excitation"].update({"loads": loads, **extra})
    return data


def test_loads_from_a_file_and_their_round_trip(baseline_pump):
    data = load_file(
        baseline_pump,
        [{"harmonic": 2, "moment_Nm": [0, 0, 0.3], "phase_rad": 0.5}],
        slider_crank=False,
    )
    pump = pump_from_mapping(data, "p.yaml")
    assert pump.excitation.loads == (HarmonicLoad(2, moment_Nm=(0.0, 0.0, 0.3), phase_rad=0.5),)
    assert not pump.excitation.slider_crank
    assert pump_from_mapping(pump_to_mapping(pump), "p.yaml") == pump


@pytest.mark.parametrize(
    "load, key, words",
    [
        ({"harmonic": 1, "force_N": [1, 2]}, "excitation.loads[0].force_N", "a list of 3"),
        (
            {"harmonic": 1, "moment_Nm": [1, 2, 3, 4]},
            "excitation.loads[0].moment_Nm",
            "a list of 3 numbers, got a list of 4",
        ),
        ({"harmonic": 1, "point_m": [0, 0, 5]}, "excitation.loads[0].point_m[2]", "metres"),
        (
            {"harmonic": 1, "phase_rad": "quarter"},
            "excitation.loads[0].phase_rad",
            "an angle in rad",
        ),
        ({"harmonic": 0}, "excitation.loads[0].harmonic", "integer >= 1"),
        ({"force_N": [1, 0, 0]}, "excitation.loads[0].harmonic", "missing key"),
    ],
)
def test_bad_loads_are_one_line_errors(baseline_pump, load, key, words):
    with pytest.raises(StudyError) as err:
        pump_from_mapping(load_file(baseline_pump, [load]), "pump.yaml")
    msg = str(err.value)
    assert msg.startswith(f"pump.yaml: {key}: ") and words in msg and "\n" not in msg
