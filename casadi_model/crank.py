"""Slider-crank kinematics (Eqs. 1-4) and the shaking force it puts on the pump.

The crank angle is ``theta = Omega t`` with the crank at top dead centre (TDC) at t = 0.
``R`` is the crank radius, ``L`` the connecting-rod length, ``lambda = R / L``.

* Exact piston displacement from TDC (Eq. 1, with ``sin(phi) = lambda sin(theta)``):
  ``x = R (1 - cos theta) + L (1 - sqrt(1 - lambda^2 sin^2 theta))``; velocity and
  acceleration are its exact time derivatives (CasADi algorithmic differentiation of this one
  formula, never a second hand-written copy).
* Two-harmonic approximation (Eqs. 2-4): ``x = R (1 - cos theta) + R^2/(2L) sin^2 theta``,
  ``v = R Omega (sin theta + lambda/2 sin 2 theta)``,
  ``a = R Omega^2 (cos theta + lambda cos 2 theta)``.
* Shaking force on the pump (FINDINGS.md section 5): ``F(t) = m_r a(t)`` along the cylinder
  axis x, with moment ``-b F(t)`` about y (``b`` the distance of the cylinder axis from the
  CoM); harmonic ``h`` has amplitude ``A_1 = m_r R Omega^2``, ``A_2 = m_r R Omega^2 lambda``
  and acts on the direction ``[1, 0, 0, 0, -b, 0]`` as ``A_h cos(h Omega t)``.

Examples
--------
>>> a1, a2 = harmonic_force_amplitudes(0.10779, 5.45e-3, 2.18e-2, 361.0)
>>> round(float(a1), 3), round(float(a2), 3)
(76.558, 19.14)
"""

from __future__ import annotations

import functools

import casadi as ca
import numpy as np


def harmonic_force_amplitudes(reciprocating_mass, crank_radius, rod_length, speed):
    """Zero-peak amplitudes (N) of the first and second harmonic of ``m_r a(t)``.

    Works on numbers and on CasADi symbols alike.

    Parameters
    ----------
    reciprocating_mass : float or casadi.SX
        m_r (kg).
    crank_radius, rod_length : float or casadi.SX
        R and L (m).
    speed : float or casadi.SX
        Crank speed Omega (rad/s).

    Returns
    -------
    F1, F2 : float or casadi.SX
        ``m_r R Omega^2`` and ``m_r R^2 / L Omega^2`` (N).
    """
    a1 = reciprocating_mass * crank_radius * speed**2
    return a1, a1 * crank_radius / rod_length


def shaking_force_direction(cylinder_offset):
    """Generalised-force direction of the piston force: ``[1, 0, 0, 0, -b, 0]``.

    Parameters
    ----------
    cylinder_offset : float or casadi.SX
        b, the cylinder axis's distance from the centre of mass (m): the arm of the x force
        about y.

    Returns
    -------
    casadi.DM or casadi.SX
        6 x 1, in the DOF order x, y, z, theta_x, theta_y, theta_z.
    """
    return ca.vertcat(1, 0, 0, 0, -cylinder_offset, 0)


def piston_position_expr(theta, R, L, exact=True):
    """Piston displacement from TDC (SX): Eq. 1 exactly, or its two-harmonic form (Eq. 2).

    Parameters
    ----------
    theta : casadi.SX or float
        Crank angle from top dead centre (rad).
    R, L : casadi.SX or float
        Crank radius and rod length (m).
    exact : bool
        Eq. 1 (True) or its two-harmonic expansion (Eq. 2).

    Returns
    -------
    casadi.SX or float
        The piston's displacement (m).
    """
    if exact:
        return R * (1 - ca.cos(theta)) + L * (1 - ca.sqrt(1 - (R / L) ** 2 * ca.sin(theta) ** 2))
    return R * (1 - ca.cos(theta)) + R**2 / (2 * L) * ca.sin(theta) ** 2


@functools.cache
def _kinematics_functions():
    theta = ca.SX.sym("theta")
    R = ca.SX.sym("R")
    L = ca.SX.sym("L")
    w = ca.SX.sym("Omega")
    exact = piston_position_expr(theta, R, L, exact=True)
    approx = piston_position_expr(theta, R, L, exact=False)
    out = {}
    for name, x in (("exact", exact), ("approx", approx)):
        dx = ca.jacobian(x, theta)
        ddx = ca.jacobian(dx, theta)
        # time derivatives with theta = Omega t
        out[name] = ca.Function(
            f"piston_{name}",
            [theta, R, L, w],
            [x, w * dx, w**2 * ddx],
            ["theta", "R", "L", "Omega"],
            ["x", "v", "a"],
        )
    return out


def piston_kinematics(theta, crank_radius, rod_length, speed, exact=True):
    """Piston displacement from TDC (m), velocity (m/s) and acceleration (m/s^2).

    Parameters
    ----------
    theta : array_like
        Crank angle(s) (rad), TDC at 0.
    crank_radius, rod_length : float
        ``R`` and ``L`` (m).
    speed : float
        Crank speed ``Omega`` (rad/s).
    exact : bool
        Exact kinematics (Eq. 1) or the two-harmonic approximation (Eqs. 2-4).

    Returns
    -------
    x, v, a : numpy.ndarray

    Examples
    --------
    >>> x, v, a = piston_kinematics([0.0, np.pi], 0.005, 0.02, 100.0)
    >>> [round(float(t), 6) for t in x]  # TDC and BDC: 0 and the stroke 2R
    [0.0, 0.01]
    """
    theta = np.atleast_1d(np.asarray(theta, dtype=float))
    f = _kinematics_functions()["exact" if exact else "approx"].map(theta.size)
    res = f(theta[None, :], crank_radius, rod_length, speed)
    return tuple(np.asarray(r).ravel() for r in res)


@functools.lru_cache(maxsize=8)
def _slope_function(n: int) -> ca.Function:
    theta, R, L = ca.SX.sym("theta"), ca.SX.sym("R"), ca.SX.sym("L")
    slope = ca.jacobian(piston_position_expr(theta, R, L, exact=True), theta)
    return ca.Function("piston_slope", [theta, R, L], [slope]).map(n)


def piston_slope(theta, crank_radius, rod_length) -> np.ndarray:
    """``dx/dtheta`` (m/rad) of the exact piston displacement (Eq. 1), by CasADi's derivative
    of the same formula as :func:`piston_kinematics` (whose velocity is ``Omega dx/dtheta``).

    Parameters
    ----------
    theta : array_like
        Crank angles (rad).
    crank_radius, rod_length : float
        R and L (m).

    Returns
    -------
    numpy.ndarray
        ``dx/dtheta`` at each angle (m/rad).

    Examples
    --------
    >>> piston_slope([np.pi / 2], 0.005, 0.02).round(9).tolist()  # R at 90 deg
    [0.005]
    """
    theta = np.atleast_1d(np.asarray(theta, dtype=float))
    f = _slope_function(theta.size)
    return np.asarray(f(theta[None, :], crank_radius, rod_length)).ravel()
