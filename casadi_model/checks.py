"""Physical checks of a pump, made with the model: mass properties that a body can have, and
springs that hold it in all six DOF.

The loader calls these after schema validation, and :func:`casadi_model.variants.apply_variant`
on every changed pump; a failure is a one-line :class:`StudyError` naming the file and key.

Examples
--------
>>> from casadi_model.pump import MassProperties
>>> mass_properties_from_mapping({"m": 6.159, "inertia": {"Ixx": 0.010618, "Iyy": 0.025819,
...     "Izz": 0.02388, "Ixy": 0, "Ixz": 0.005343, "Iyz": 0}}, "pump.yaml", "mass").m
6.159
"""

from __future__ import annotations

import numpy as np

from .assembly import mass_matrix_numeric, stiffness_matrix_numeric
from .errors import StudyError
from .pump import INERTIA_KEYS, MassProperties, Pump


def mass_properties_from_mapping(raw: dict, file, key: str) -> MassProperties:
    """Mass properties from a pump file's ``mass`` mapping (``m`` + ``inertia`` or ``matrix``),
    refused unless the inertia tensor is positive definite and obeys the triangle inequality.

    Parameters
    ----------
    raw : dict
        The ``mass`` mapping: ``m`` (kg) with ``inertia`` (``Ixx .. Iyz``, kg m^2), or ``matrix``
        (the 6x6 Eq. 7 mass matrix, SI).
    file : str or os.PathLike
        The pump file, named in an error.
    key : str
        The key of ``raw`` in the file, named in an error.

    Returns
    -------
    MassProperties
        The mass (kg) and the inertia tensor's entries (kg m^2) about the CoM.

    Raises
    ------
    StudyError
        A matrix not of Eq. 7's form or unsymmetric, a mass <= 0, an inertia tensor not positive
        definite or its principal moments breaking the triangle inequality.
    """
    if "matrix" in raw:
        mat = np.asarray(raw["matrix"], dtype=float)
        m = mat[0, 0]
        expected = np.zeros((6, 6))
        expected[:3, :3] = m * np.eye(3)
        expected[3:, 3:] = mat[3:, 3:]
        if not np.allclose(mat, expected, rtol=0, atol=1e-12 * max(1.0, abs(m))):
            raise StudyError(
                file,
                key + ".matrix",
                "an Eq. 7 mass matrix (translation block m*I, no translation-"
                "rotation coupling: the origin is the centre of mass)",
                None,
                message="expected an Eq. 7 mass matrix (translation block m*I and no "
                "translation-rotation coupling, since the origin is the centre of "
                "mass)",
            )
        if not np.allclose(mat, mat.T, rtol=0, atol=1e-14):
            raise StudyError(
                file,
                key + ".matrix",
                "a symmetric matrix",
                None,
                message="expected a symmetric matrix, got an unsymmetric one",
            )
        props = MassProperties(
            m=m,
            Ixx=mat[3, 3],
            Iyy=mat[4, 4],
            Izz=mat[5, 5],
            Ixy=-mat[3, 4],
            Ixz=-mat[3, 5],
            Iyz=-mat[4, 5],
        )
        where = key + ".matrix"
    else:
        props = MassProperties(
            m=float(raw["m"]), **{k: float(raw["inertia"][k]) for k in INERTIA_KEYS}
        )
        where = key + ".inertia"
    if not props.m > 0:
        raise StudyError(
            file, key + (".matrix[0][0]" if "matrix" in raw else ".m"), "a mass > 0 in kg", props.m
        )
    eig = np.linalg.eigvalsh(mass_matrix_numeric(props)[3:, 3:])
    if eig.min() <= 0:
        raise StudyError(
            file,
            where,
            "a positive definite inertia tensor",
            None,
            message="expected a positive definite inertia tensor, got principal "
            f"moments {', '.join(f'{v:.6g}' for v in eig)} kg m^2",
        )
    principal = np.sort(eig)
    if principal[0] + principal[1] < principal[2] * (1 - 1e-9):
        raise StudyError(
            file,
            where,
            "principal moments obeying the triangle inequality",
            None,
            message="expected a physical inertia tensor (principal moments obeying the "
            "triangle inequality "
            "I1 + I2 >= I3), got principal moments "
            f"{', '.join(f'{v:.6g}' for v in principal)} kg m^2",
        )
    return props


def check_held(pump: Pump, file, key: str) -> None:
    """A pump file must hold the pump in all six DOF: K positive definite.

    Parameters
    ----------
    pump : Pump
        The pump.
    file : str or os.PathLike
        The pump file, named in an error.
    key : str
        The key named in an error.

    Raises
    ------
    StudyError
        A stiffness matrix with a non-positive diagonal entry or a (numerically) singular one;
        the message names the free DOF.
    """
    k = stiffness_matrix_numeric(pump)
    scale = np.sqrt(np.outer(np.diag(k), np.diag(k)))
    with np.errstate(divide="ignore", invalid="ignore"):
        kn = np.where(scale > 0, k / np.where(scale > 0, scale, 1), 0.0)
    eig, vec = np.linalg.eigh(kn)
    dof = ("x", "y", "z", "theta_x", "theta_y", "theta_z")
    if np.any(np.diag(k) <= 0) or eig.min() <= 1e-10:
        free = vec[:, int(np.argmin(eig))]
        if np.any(np.diag(k) <= 0):
            names = [dof[i] for i in range(6) if k[i, i] <= 0]
        else:
            names = [dof[i] for i in np.argsort(-np.abs(free))[:2]]
        raise StudyError(
            file,
            key,
            "springs that hold the pump in all six DOF",
            None,
            message="expected springs that hold the pump in all six DOF (K positive "
            f"definite), got a singular stiffness matrix: free motion along "
            f"{', '.join(names)}",
        )
