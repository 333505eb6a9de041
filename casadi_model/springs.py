"""The Eq. 8 stiffness block of one spring, with its orientation (CasADi SX).

Sources
-------
* Eq. 8 of the paper: the 6x6 stiffness of one spring of diagonal rigidities at position
  ``r = (rx, ry, rz)`` from the centre of mass, ``K = [[k, -k S(r)], [S(r) k, kt - S(r) k S(r)]]``
  with ``S(r)`` the cross-product matrix (``S(r) v = r x v``). It is ``T^T k6 T`` with
  ``k6 = diag(k, kt)`` and ``T = [[I, -S(r)], [0, I]]`` the rigid-body transfer from the
  centre of mass to the spring point (``u_spring = u + theta x r``).
* An inclined spring: its rigidities are diagonal in its own axes, whose
  directions in pump coordinates are the columns of a rotation ``R3``; the block is
  ``T^T (R k6 R^T) T`` with ``R = diag(R3, R3)`` (a standard change of basis of a stiffness
  tensor, e.g. Harris' Shock and Vibration Handbook, ch. 3, "Vibration of a resiliently
  supported rigid body").

Orientation angles
------------------
Three angles per spring enter ``p`` (``tilt_rad``, ``azimuth_rad``, ``roll_rad``):

* the spring's own z axis (the ``kzz`` direction) is
  ``a = (sin(tilt) cos(azimuth), sin(tilt) sin(azimuth), cos(tilt))``: ``tilt`` from pump z,
  ``azimuth`` from pump x towards pump y;
* its own x axis before roll is pump x projected onto the plane normal to ``a``,
  ``x0 = (e_x - a_x a) / |e_x - a_x a|`` (pump y projected, ``x0 = e_y - a_y a`` normalised,
  where ``a`` is parallel to pump x); own ``y0 = a x x0``;
* ``roll`` turns ``x0, y0`` about ``a`` by the right-hand rule:
  ``x = cos(roll) x0 + sin(roll) y0``, ``y = -sin(roll) x0 + cos(roll) y0``.

This is the ``axis: [ax, ay, az]`` + ``roll_rad`` construction of a pump file, so a file's
axis maps to ``tilt = atan2(hypot(ax, ay), az)``, ``azimuth = atan2(ay, ax)``.
All angles zero give ``R3 = I`` exactly and the block of Eq. 8 unchanged.

Worked example: ``axis: [0, -0.2588, 0.9659]`` (a spring leaning 15 degrees towards -y) is
``tilt = 15 deg``, ``azimuth = -90 deg``; its own x stays pump x (pump x is already normal to
the axis), its own y is ``a x e_x = (0, 0.9659, 0.2588)``.

Examples
--------
>>> import numpy as np
>>> R = np.asarray(ca.evalf(rotation_from_angles(np.pi / 2, 0.0, 0.0)))  # axis = pump x
>>> R.round(12).tolist()  # columns: own x = pump y, own y = pump z, own z = pump x
[[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
>>> R = np.asarray(ca.evalf(rotation_from_angles(np.radians(15), -np.pi / 2, 0.0)))
>>> R[:, 0].round(4).tolist(), R[:, 1].round(4).tolist()
([1.0, 0.0, 0.0], [0.0, 0.9659, 0.2588])
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from .helical import helical_spring_rigidities, wire_second_moment  # noqa: F401  (re-export)

ORIENTATION_PARAMETERS = ("tilt_rad", "azimuth_rad", "roll_rad")
PARALLEL_TOL = 1e-12  # 1 - a_x^2 below this: the axis is parallel to pump x


def cross_matrix(r):
    """The cross-product matrix ``S(r)`` with ``S(r) @ v = r x v`` (CasADi SX or numbers).

    Parameters
    ----------
    r : sequence of 3 or casadi.SX
        The vector (m).

    Returns
    -------
    casadi.SX or numpy.ndarray
        The 3 x 3 skew-symmetric matrix.
    """
    rx, ry, rz = r[0], r[1], r[2]
    return ca.vertcat(
        ca.horzcat(0, -rz, ry),
        ca.horzcat(rz, 0, -rx),
        ca.horzcat(-ry, rx, 0),
    )


def axis_from_angles(tilt, azimuth):
    """The spring's own z axis ``(sin t cos az, sin t sin az, cos t)`` (SX 3-vector).

    Parameters
    ----------
    tilt : float or casadi.SX
        Angle of the axis from pump z (rad).
    azimuth : float or casadi.SX
        Angle of its horizontal projection from pump x towards y (rad).

    Returns
    -------
    casadi.SX
        The unit axis (3 x 1).
    """
    return ca.vertcat(ca.sin(tilt) * ca.cos(azimuth), ca.sin(tilt) * ca.sin(azimuth), ca.cos(tilt))


def rotation_from_angles(tilt, azimuth, roll):
    """``R3(tilt, azimuth, roll)``: columns the spring's own x, y, z axes in pump coordinates.

    Parameters
    ----------
    tilt, azimuth, roll : float or casadi.SX
        Angles (rad), defined in the module docstring.

    Returns
    -------
    casadi.SX
        3x3 rotation (det +1).

    Examples
    --------
    >>> np.asarray(ca.evalf(rotation_from_angles(0, 0, 0))).tolist()
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    """
    a = axis_from_angles(tilt, azimuth)
    ex = ca.vertcat(1, 0, 0) - a[0] * a
    ey = ca.vertcat(0, 1, 0) - a[1] * a
    parallel = 1 - a[0] ** 2 < PARALLEL_TOL
    x_base = ca.if_else(parallel, ey / ca.norm_2(ey), ex / ca.sqrt(1 - a[0] ** 2))
    y_base = ca.cross(a, x_base)
    x = ca.cos(roll) * x_base + ca.sin(roll) * y_base
    y = -ca.sin(roll) * x_base + ca.cos(roll) * y_base
    return ca.horzcat(x, y, a)


def angles_from_axis(axis, roll: float = 0.0) -> tuple[float, float, float]:
    """``(tilt, azimuth, roll)`` of a file's ``axis: [ax, ay, az]`` (any length > 0).

    >>> [round(v, 6) for v in angles_from_axis([1.0, 0.0, 0.0])]
    [1.570796, 0.0, 0.0]

    Parameters
    ----------
    axis : sequence of 3 float
        The spring's own z direction in pump coordinates.
    roll : float
        Its roll about that axis (rad).

    Returns
    -------
    tuple of float
        ``(tilt, azimuth, roll)`` (rad).
    """
    ax, ay, az = (float(v) for v in axis)
    return math.atan2(math.hypot(ax, ay), az), math.atan2(ay, ax), float(roll)


def angles_from_rotation(rotation) -> tuple[float, float, float]:
    """``(tilt, azimuth, roll)`` reproducing an orthonormal ``rotation`` (columns x, y, z).

    >>> R = np.asarray(ca.evalf(rotation_from_angles(0.3, -1.2, 0.7)))
    >>> [round(v, 12) for v in angles_from_rotation(R)]
    [0.3, -1.2, 0.7]

    Parameters
    ----------
    rotation : (3, 3) array_like
        Columns the spring's own x, y, z in pump coordinates.

    Returns
    -------
    tuple of float
        ``(tilt, azimuth, roll)`` (rad).
    """
    R = np.asarray(rotation, dtype=float)
    tilt, azimuth, _ = angles_from_axis(R[:, 2])
    base = np.asarray(ca.evalf(rotation_from_angles(tilt, azimuth, 0.0)))
    roll = math.atan2(float(R[:, 0] @ base[:, 1]), float(R[:, 0] @ base[:, 0]))
    return tilt, azimuth, roll


def orthonormalised(rotation, tol: float = 1e-6) -> np.ndarray | None:
    """The nearest rotation (polar factor) to ``rotation`` when it is orthonormal within
    ``tol`` with det +1, else ``None``.

    >>> orthonormalised([[1, 0, 0], [0, 1, 0], [0, 0, 1 + 1e-8]]).round(12).tolist()[2]
    [0.0, 0.0, 1.0]
    >>> orthonormalised([[1, 0, 0], [0, 1, 0], [0, 0, -1]]) is None
    True

    Parameters
    ----------
    rotation : (3, 3) array_like
        A file's ``rotation``.
    tol : float
        Largest entry of ``R^T R - I`` accepted.

    Returns
    -------
    numpy.ndarray or None
        The orthonormalised rotation, or ``None`` when ``rotation`` is not one.
    """
    R = np.asarray(rotation, dtype=float)
    if R.shape != (3, 3) or not np.all(np.isfinite(R)):
        return None
    if np.abs(R.T @ R - np.eye(3)).max() > tol or np.linalg.det(R) <= 0:
        return None
    u, _, vt = np.linalg.svd(R)
    return u @ vt


def spring_stiffness_block(params, angles=None):
    """Eq. 8: the 6x6 stiffness matrix of one spring, in CasADi SX, optionally inclined.

    Parameters
    ----------
    params : casadi.SX or sequence
        ``(kxx, kyy, kzz, ktx, kty, ktz, rx, ry, rz)``: rigidities in the spring's own axes.
    angles : casadi.SX or sequence, optional
        ``(tilt, azimuth, roll)`` (rad, see the module docstring); ``None``: the spring's axes
        are the pump's (today's Eq. 8).

    Returns
    -------
    casadi.SX
        6x6 symmetric matrix ``T^T (R k6 R^T) T``, DOF order ``(x, y, z, theta_x, theta_y,
        theta_z)``.

    Examples
    --------
    >>> k = ca.evalf(spring_stiffness_block([1.0, 2.0, 3.0, 0, 0, 0, 0.1, 0.2, 0.3]))
    >>> float(k[0, 4]), float(k[1, 3]), float(k[3, 3])  # rz Kxx, -rz Kyy, ry^2 Kzz + rz^2 Kyy
    (0.3, -0.6, 0.3)
    >>> k = ca.evalf(spring_stiffness_block([1.0, 1.0, 3.0, 0, 0, 0, 0, 0, 0], [np.pi / 2, 0, 0]))
    >>> float(k[0, 0]), float(k[2, 2])  # axis along pump x: kxx and kzz swap
    (3.0, 1.0)
    """
    p = ca.SX(ca.vcat([params[i] for i in range(9)])) if not isinstance(params, ca.SX) else params
    return transfer_block(
        oriented_diagonal(p[0:3], angles), oriented_diagonal(p[3:6], angles), p[6:9]
    )


def oriented_diagonal(diagonal, angles=None):
    """``R3 diag(k) R3^T`` (SX 3x3); ``diag(k)`` itself when ``angles`` is ``None``.

    Parameters
    ----------
    diagonal : sequence of 3
        Rigidities in the spring's own axes (SX or numbers).
    angles : sequence of 3, optional
        ``(tilt, azimuth, roll)`` of the spring (rad).

    Returns
    -------
    casadi.SX
        The 3 x 3 rigidity in pump axes.
    """
    k = ca.diag(ca.vcat([diagonal[i] for i in range(3)]))
    if angles is None:
        return k
    R = rotation_from_angles(angles[0], angles[1], angles[2])
    return R @ k @ R.T


def transfer_block(k, kt, r):
    """``T^T diag(k, kt) T`` for 3x3 ``k`` (translation) and ``kt`` (rotation) at point ``r``:
    ``[[k, -k S], [S k, kt - S k S]]`` (``S = S(r)``; for symmetric ``k``, ``S^T = -S``).

    Parameters
    ----------
    k, kt : casadi.SX
        3 x 3 translational (N/m) and rotational (N m/rad) rigidities in pump axes.
    r : sequence of 3
        The spring's position from the centre of mass (m).

    Returns
    -------
    casadi.SX
        The spring's 6 x 6 block of K (Eq. 8 for an upright spring).
    """
    s = cross_matrix(r)
    top = ca.horzcat(k, -k @ s)
    bottom = ca.horzcat(s @ k, kt - s @ k @ s)
    return ca.vertcat(top, bottom)
