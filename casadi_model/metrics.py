"""Mount-system metrics: energy decoupling, mode rotation axes, the torque-roll axis,
the elastic centre.

All quantities are post-processing of a :class:`~casadi_model.modal.ModalResult` and of M and K
evaluated from the model (coordinates at the centre of mass, DOF ``x y z thx thy thz``):

* **Decoupling** (Jeong & Singh, JSV 2000): the kinetic-energy share of each DOF in each mode,
  ``phi_ij (M phi_j)_i / phi_j^T M phi_j`` (:mod:`casadi_model.modal`, as a fraction here); the
  dominant DOF of a mode and its share, the *decoupling ratio* (1 for a perfectly decoupled mode).
* **Rotation axis of a mode**: a mode shape ``(u, theta)`` at the CoM is a screw motion; its
  instantaneous axis has the direction ``theta / |theta|`` and passes through
  ``r_0 = theta x u / |theta|^2`` (the point of it nearest the CoM), with pitch
  ``theta . u / |theta|^2`` (m/rad). A purely translational mode has no axis (``nan``).
* **Torque-roll axis** (TRA): the axis the free pump starts to turn about under a torque about
  the shaft axis z: the rotation part of ``M^-1 (0, 0, 0, 0, 0, 1)``, through the CoM (M is
  block diagonal there, so the CoM does not accelerate). It lies along z only when the inertia
  tensor's z axis is principal (``Ixz = Iyz = 0``); the baseline's ``Ixz`` tilts it. Mounts placed
  so that a mode turns about the TRA decouple the torque response: the angle between the TRA and
  the nearest mode axis measures it.
* **Elastic centre**: the point ``c`` about which the mounts' translational and rotational
  stiffness decouple best. Moving the reference point from the CoM to ``c`` turns the coupling
  block ``K_tr`` into ``K_tr + K_tt [c]x``; ``c`` is its least-squares zero (exact when the
  mounts admit one, e.g. parallel springs of one rigidity), and the residual coupling is reported
  relative to ``||K_tr||``.

Examples
--------
>>> import numpy as np
>>> from casadi_model.modal import eigenmodes
>>> K, M = np.diag([1.0, 2, 3, 4, 5, 6]), np.diag([1.0, 1, 1, 0.1, 0.1, 0.1])
>>> [d["dof"] for d in decoupling(eigenmodes(K, M))][:3]
['x', 'y', 'z']
>>> torque_roll_axis(M).round(12).tolist()
[0.0, 0.0, 1.0]
"""

from __future__ import annotations

import numpy as np

from .assembly import DOF


def cross(v) -> np.ndarray:
    """``[v]x``: the 3x3 matrix with ``[v]x w = v x w``.

    Parameters
    ----------
    v : 3-vector of float
        The vector ``v`` (any unit; the matrix carries it).

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        The skew-symmetric cross-product matrix of ``v``.

    Examples
    --------
    >>> cross([0.0, 0.0, 1.0]) @ np.array([1.0, 0.0, 0.0])
    array([0., 1., 0.])
    """
    x, y, z = (float(c) for c in v)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def decoupling(modal) -> list[dict]:
    """Per mode: ``{mode, dof, share}``, the dominant DOF and its kinetic-energy fraction.

    Parameters
    ----------
    modal : casadi_model.modal.ModalResult

    Returns
    -------
    list of dict
    """
    shares = np.asarray(modal.energy_share_pct) / 100.0
    out = []
    for j, row in enumerate(shares):
        i = int(np.argmax(row))
        out.append({"mode": j + 1, "dof": DOF[i], "share": float(row[i])})
    return out


def rotation_axis(shape) -> dict:
    """The instantaneous screw axis of a mode shape ``(u, theta)`` (module docstring).

    Parameters
    ----------
    shape : 6-vector of float
        A mode shape at the CoM: translations ``u`` (m) then rotations ``theta`` (rad), any scale.

    Returns
    -------
    dict
        ``direction`` (unit 3-vector, its largest component positive), ``point_m`` (nearest
        point to the CoM), ``pitch_m_per_rad``; ``nan`` entries for a pure translation.

    Examples
    --------
    >>> a = rotation_axis([0.0, 0.1, 0.0, 0.0, 0.0, 1.0])  # v = 0.1 y at the CoM, turning about z
    >>> a["direction"], [round(c, 12) for c in a["point_m"]]  # the point at rest: x = -0.1 m
    ([0.0, 0.0, 1.0], [-0.1, 0.0, 0.0])
    """
    v = np.asarray(shape, dtype=float)
    u, theta = v[:3], v[3:]
    norm2 = float(theta @ theta)
    if norm2 <= 1e-24 * max(1.0, float(u @ u)):
        nan = [float("nan")] * 3
        return {"direction": nan, "point_m": nan, "pitch_m_per_rad": float("nan")}
    direction = theta / np.sqrt(norm2)
    direction = direction * np.sign(direction[np.argmax(np.abs(direction))])
    return {
        "direction": (direction + 0.0).tolist(),
        "point_m": (np.cross(theta, u) / norm2 + 0.0).tolist(),
        "pitch_m_per_rad": float(theta @ u / norm2) + 0.0,
    }


def torque_roll_axis(M, shaft=(0.0, 0.0, 1.0)) -> np.ndarray:
    """Unit direction of the TRA: the rotation part of ``M^-1 (0, shaft)`` (largest entry > 0).

    Parameters
    ----------
    M : (6, 6) array_like
        Mass matrix at the CoM (Eq. 7).
    shaft : 3-vector
        Direction of the applied torque (the shaft axis).

    Returns
    -------
    numpy.ndarray, shape (3,)
        Unit direction of the torque roll axis (through the CoM), its largest component positive.
    """
    moment = np.concatenate([np.zeros(3), np.asarray(shaft, dtype=float)])
    rotation = np.linalg.solve(np.asarray(M, dtype=float), moment)[3:]
    rotation = rotation / np.linalg.norm(rotation)
    return rotation * np.sign(rotation[np.argmax(np.abs(rotation))]) + 0.0


def axis_angle_deg(a, b) -> float:
    """Angle (deg, 0..90) between two axes (lines: the sign of a direction is immaterial).

    Parameters
    ----------
    a, b : 3-vector of float
        Directions of the two axes (need not be unit vectors).

    Returns
    -------
    float
        The angle between the lines, in degrees (0..90).

    Examples
    --------
    >>> round(axis_angle_deg([0, 0, 1], [0, 1, 1]), 9)
    45.0
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    c = abs(float(a @ b)) / (np.linalg.norm(a) * np.linalg.norm(b))
    return float(np.degrees(np.arccos(min(1.0, c))))


def tra_summary(modal, M) -> dict:
    """``{direction, mode, angle_deg, angles_deg}``: the TRA and the mode whose rotation axis
    is nearest to it in direction (``mode`` numbered from 1), with every mode's angle.

    Parameters
    ----------
    modal : casadi_model.modal.ModalResult
        Modes whose ``shapes`` are (6, n) at the CoM.
    M : (6, 6) array_like
        Mass matrix at the CoM (Eq. 7).

    Returns
    -------
    dict
        ``direction`` (unit 3-vector of the TRA), ``through`` (``"centre of mass"``), ``mode``
        (nearest mode, from 1), ``angle_deg`` (its angle, deg) and ``angles_deg`` (every mode's
        angle, deg; ``nan`` for a pure translation).
    """
    tra = torque_roll_axis(M)
    angles = []
    for j in range(modal.shapes.shape[1]):
        axis = rotation_axis(modal.shapes[:, j])["direction"]
        angles.append(float("nan") if np.isnan(axis[0]) else axis_angle_deg(tra, axis))
    nearest = int(np.nanargmin(angles))
    return {
        "direction": tra.tolist(),
        "through": "centre of mass",
        "mode": nearest + 1,
        "angle_deg": angles[nearest],
        "angles_deg": angles,
    }


def elastic_centre(K) -> dict:
    """The elastic centre of a 6x6 stiffness matrix at the CoM (module docstring).

    Parameters
    ----------
    K : (6, 6) array_like
        Stiffness matrix at the CoM (N/m, N/rad, N m/rad blocks).

    Returns
    -------
    dict
        ``position_m`` (from the CoM) and ``residual_coupling`` (``||K_tr + K_tt [c]x|| /
        ||K_tr||``, Frobenius; 0 when the mounts decouple exactly there).

    Examples
    --------
    >>> k = np.diag([1.0, 2.0, 3.0])  # one spring at r: K_tr = -K_tt [r]x about the CoM
    >>> r = np.array([0.1, -0.2, 0.3])
    >>> K = np.block([[k, -k @ cross(r)], [cross(r) @ k, -cross(r) @ k @ cross(r)]])
    >>> np.round(elastic_centre(K)["position_m"], 12).tolist()
    [0.1, -0.2, 0.3]
    """
    K = np.asarray(K, dtype=float)
    ktt, ktr = K[:3, :3], K[:3, 3:]
    basis = np.eye(3)
    A = np.column_stack([(ktt @ cross(basis[k])).ravel() for k in range(3)])
    c, *_ = np.linalg.lstsq(A, -ktr.ravel(), rcond=None)
    scale = np.linalg.norm(ktr)
    residual = np.linalg.norm(ktr + ktt @ cross(c)) / scale if scale > 0 else 0.0
    return {"position_m": (c + 0.0).tolist(), "residual_coupling": float(residual)}


def mount_metrics(modal, K, M) -> dict:
    """The summary keys of a modal study: ``decoupling``, ``tra``, ``elastic_centre``, and per
    mode the rotation axis (``mode_axes``).

    Parameters
    ----------
    modal : casadi_model.modal.ModalResult
    K, M : (6, 6) array_like
        Stiffness and mass matrices at the CoM.

    Returns
    -------
    dict
        ``decoupling`` (per ``"mode j"``: ``dof``, ``share``), ``tra`` (:func:`tra_summary`),
        ``elastic_centre`` (:func:`elastic_centre`) and ``mode_axes`` (per ``"mode j"``:
        :func:`rotation_axis`).
    """
    return {
        "decoupling": {
            f"mode {d['mode']}": {"dof": d["dof"], "share": d["share"]} for d in decoupling(modal)
        },
        "tra": tra_summary(modal, M),
        "elastic_centre": elastic_centre(K),
        "mode_axes": {
            f"mode {j + 1}": rotation_axis(modal.shapes[:, j]) for j in range(modal.shapes.shape[1])
        },
    }


def axes_frame(modal):
    """One row per mode: dominant DOF, decoupling ratio, rotation axis (direction, point, pitch).

    Parameters
    ----------
    modal : casadi_model.modal.ModalResult
        Modes whose ``shapes`` are (6, n) at the CoM.

    Returns
    -------
    pandas.DataFrame
        One row per mode: ``mode``, ``dominant_dof``, ``decoupling_ratio`` (kinetic-energy
        fraction, 0..1), ``axis_x/y/z`` (unit direction), ``axis_point_x/y/z_m`` (m, from the CoM)
        and ``pitch_m_per_rad``.
    """
    import pandas as pd

    rows = []
    for d in decoupling(modal):
        axis = rotation_axis(modal.shapes[:, d["mode"] - 1])
        rows.append(
            {
                "mode": d["mode"],
                "dominant_dof": d["dof"],
                "decoupling_ratio": d["share"],
                **{f"axis_{c}": v for c, v in zip("xyz", axis["direction"])},
                **{f"axis_point_{c}_m": v for c, v in zip("xyz", axis["point_m"])},
                "pitch_m_per_rad": axis["pitch_m_per_rad"],
            }
        )
    return pd.DataFrame(rows)
