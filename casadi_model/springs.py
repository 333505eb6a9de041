"""Spring rigidities from helical geometry, and the Eq. 8 stiffness block of one spring.

Sources
-------
* Rigidities: FINDINGS.md section 1. With wire diameter ``d``, mean coil radius ``r``,
  ``n`` active coils, Young's modulus ``E`` and shear modulus ``G`` (the equivalent-rod,
  Haringx-type rigidities per unit length that reproduce the paper with ``n = 1``):

  - compressive (axial, z): ``kzz = G d^4 / (64 r^3 n)``
  - shear (lateral, x and y): ``kxx = kyy = E d^4 / (64 r^3 n) = E I / (pi r^3 n)``
    with ``I = pi d^4 / 64`` the wire's second moment of area.

  The flexural and torsional rigidities (``ktx``, ``kty``, ``ktz``, N m/rad) have no closed
  form in the paper and are given directly (the paper's 1.1551 N m/rad; ``G I / r`` = 1.15297
  is the nearest closed form, -0.19 %).
* Eq. 8 of the paper: the 6x6 stiffness of one spring of diagonal rigidities at position
  ``r = (rx, ry, rz)`` from the centre of mass, ``K = [[k, -k S(r)], [S(r) k, kt - S(r) k S(r)]]``
  with ``S(r)`` the cross-product matrix (``S(r) v = r x v``).

Examples
--------
>>> kxx, kyy, kzz, *_ = helical_spring_rigidities(1.2e-3, 7.0e-3, 1, 2.06842e11, 7.929e10)
>>> round(kxx, 1), round(kzz, 1)
(19538.4, 7489.8)
"""

from __future__ import annotations

import math

import casadi as ca


def wire_second_moment(wire_diameter: float) -> float:
    """Second moment of area of a round wire, ``I = pi d^4 / 64`` (m^4).

    >>> round(wire_second_moment(1.2e-3) * 1e12, 6)  # mm^4, Table 1 gives 0.101788
    0.101788
    """
    return math.pi * wire_diameter**4 / 64.0


def helical_spring_rigidities(wire_diameter, mean_radius, active_coils, E, G,
                              ktx=0.0, kty=0.0, ktz=0.0):
    """The six rigidities of a helical spring from its geometry.

    Parameters
    ----------
    wire_diameter : float
        Wire diameter ``d`` (m).
    mean_radius : float
        Mean coil radius ``r`` (m).
    active_coils : float
        Number of active coils ``n``.
    E, G : float
        Young's and shear moduli of the wire (Pa).
    ktx, kty, ktz : float
        Flexural and torsional rigidities, given directly (N m/rad).

    Returns
    -------
    tuple of float
        ``(kxx, kyy, kzz, ktx, kty, ktz)``: N/m for the first three, N m/rad for the rest.

    Examples
    --------
    >>> [round(v, 1) for v in helical_spring_rigidities(1.2e-3, 7e-3, 1, 2.06842e11, 7.929e10)[:3]]
    [19538.4, 19538.4, 7489.8]
    """
    base = wire_diameter**4 / (64.0 * mean_radius**3 * active_coils)
    shear = E * base
    return (shear, shear, G * base, float(ktx), float(kty), float(ktz))


def cross_matrix(r):
    """The cross-product matrix ``S(r)`` with ``S(r) @ v = r x v`` (CasADi SX or numbers)."""
    rx, ry, rz = r[0], r[1], r[2]
    return ca.vertcat(
        ca.horzcat(0, -rz, ry),
        ca.horzcat(rz, 0, -rx),
        ca.horzcat(-ry, rx, 0),
    )


def spring_stiffness_block(params):
    """Eq. 8: the 6x6 stiffness matrix of one spring, in CasADi SX.

    Parameters
    ----------
    params : casadi.SX or sequence
        ``(kxx, kyy, kzz, ktx, kty, ktz, rx, ry, rz)``.

    Returns
    -------
    casadi.SX
        6x6 symmetric matrix, DOF order ``(x, y, z, theta_x, theta_y, theta_z)``.

    Examples
    --------
    >>> import numpy as np
    >>> k = ca.evalf(spring_stiffness_block([1.0, 2.0, 3.0, 0, 0, 0, 0.1, 0.2, 0.3]))
    >>> float(k[0, 4]), float(k[1, 3]), float(k[3, 3])  # rz Kxx, -rz Kyy, ry^2 Kzz + rz^2 Kyy
    (0.3, -0.6, 0.3)
    """
    p = ca.SX(ca.vcat([params[i] for i in range(9)])) if not isinstance(params, ca.SX) else params
    k = ca.diag(p[0:3])
    kt = ca.diag(p[3:6])
    s = cross_matrix(p[6:9])
    top = ca.horzcat(k, -k @ s)
    bottom = ca.horzcat(s @ k, kt - s @ k @ s)
    return ca.vertcat(top, bottom)
