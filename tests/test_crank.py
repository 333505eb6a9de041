"""Slider-crank kinematics (Eqs. 1-4)."""

import numpy as np
import pytest

from casadi_model.crank import harmonic_force_amplitudes, piston_kinematics

R, L, W = 5.4774e-3, 4 * 5.4774e-3, 361.0
THETA = np.linspace(0, 2 * np.pi, 721)


def test_exact_displacement_is_eq1():
    x, _, _ = piston_kinematics(THETA, R, L, W, exact=True)
    phi = np.arcsin(R / L * np.sin(THETA))
    np.testing.assert_allclose(x, (R + L) - (R * np.cos(THETA) + L * np.cos(phi)), atol=1e-15)


def test_two_harmonic_forms_are_eqs_2_to_4():
    x, v, a = piston_kinematics(THETA, R, L, W, exact=False)
    np.testing.assert_allclose(
        x, R * (1 - np.cos(THETA)) + R**2 / (2 * L) * np.sin(THETA) ** 2, atol=1e-15
    )
    np.testing.assert_allclose(
        v, R * W * (np.sin(THETA) + R / (2 * L) * np.sin(2 * THETA)), atol=1e-12
    )
    np.testing.assert_allclose(a, R * W**2 * (np.cos(THETA) + R / L * np.cos(2 * THETA)), atol=1e-9)


def test_exact_derivatives_match_finite_differences():
    x, v, a = piston_kinematics(THETA, R, L, W, exact=True)
    dt = THETA[1] / W
    np.testing.assert_allclose(np.gradient(x, dt)[5:-5], v[5:-5], rtol=1e-3, atol=1e-4 * v.max())
    np.testing.assert_allclose(np.gradient(v, dt)[5:-5], a[5:-5], rtol=1e-3, atol=1e-3 * a.max())


def test_approximation_error_is_third_order_in_lambda():
    errs = []
    for lam in (0.25, 0.125):
        xe, _, ae = piston_kinematics(THETA, R, R / lam, W, exact=True)
        xa, _, aa = piston_kinematics(THETA, R, R / lam, W, exact=False)
        errs.append(np.abs(ae - aa).max() / (R * W**2))
    assert errs[0] / errs[1] == pytest.approx(8.0, rel=0.15)  # error ~ lambda^3


def test_force_amplitudes():
    a1, a2 = harmonic_force_amplitudes(0.10779, R, L, W)
    assert a1 == pytest.approx(0.10779 * R * W**2)
    assert a2 == pytest.approx(a1 / 4)
