"""Clearance points of the pump and their excursions (CasADi SX).

A clearance point ``r`` (pump frame, from the CoM) moves as ``u + theta x r`` (small
rotations), ``u`` the displacement from the static equilibrium; its excursion is the signed
component along a unit ``direction`` (one-sided gap) or the norm in the xy plane
(``radial_xy``) or in space (``radial``); :func:`clearance_function`. Used by
:mod:`casadi_model.transient`.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from .errors import StudyError

RADIAL = ("radial_xy", "radial")


@dataclass(frozen=True)
class ClearancePoint:
    """A point of the pump (``point_m`` from the CoM, pump frame) and its gap to the shell.

    ``direction``: a unit 3-vector (one-sided gap along it) or ``radial_xy`` / ``radial``.
    """

    name: str
    point_m: tuple[float, float, float]
    direction: tuple[float, float, float] | str
    gap_m: float

    @property
    def column(self) -> str:
        return f"{self.name}_excursion_m"


def clearance_function(points: tuple[ClearancePoint, ...]) -> ca.Function:
    """``u (6, displacement from static) -> excursions (n_points)`` as a CasADi Function.

    Parameters
    ----------
    points : tuple of ClearancePoint
        The clearance points.

    Returns
    -------
    casadi.Function

    Examples
    --------
    >>> pt = ClearancePoint("top", (0.0, 0.0, 0.1), "radial_xy", 0.005)
    >>> f = clearance_function((pt,))
    >>> float(f([0.001, 0, 0, 0, 0.01, 0]))  # x + thy * z = 0.001 + 0.001
    0.002
    """
    u = ca.SX.sym("u", 6)
    out = []
    for pt in points:
        d = u[0:3] + ca.cross(u[3:6], ca.DM(pt.point_m))
        if pt.direction == "radial_xy":
            out.append(ca.norm_2(d[0:2]))
        elif pt.direction == "radial":
            out.append(ca.norm_2(d))
        else:
            n = np.asarray(pt.direction, dtype=float)
            out.append(ca.dot(d, ca.DM(n / np.linalg.norm(n))))
    return ca.Function("clearance", [u], [ca.vertcat(*out)], ["u"], ["excursion_m"])


def clearance_points_from(entries, source, key: str = "clearance") -> tuple:
    """:class:`ClearancePoint` s from a study's ``[{name, point_m, direction, gap_m}, ...]``:
    directions a non-zero 3-vector or ``radial_xy`` / ``radial``, names unique (a one-line
    :class:`StudyError` naming ``key[i].direction`` or ``key[i].name`` otherwise).

    Parameters
    ----------
    entries : list of dict
        The study's ``clearance`` entries (SI).
    source : str
        The study file (for messages).
    key : str
        The key of the list (for messages).

    Returns
    -------
    tuple of ClearancePoint

    Examples
    --------
    >>> p, = clearance_points_from([{"name": "top", "point_m": [0, 0, 0.09],
    ...                              "direction": "radial_xy", "gap_m": 0.006}], "s.yaml")
    >>> p.name, p.gap_m
    ('top', 0.006)
    """
    out, seen = [], set()
    for i, c in enumerate(entries):
        d, k = c["direction"], f"{key}[{i}]"
        if isinstance(d, str) and d not in RADIAL:
            raise StudyError(source, k + ".direction", "a 3-vector or 'radial_xy' or 'radial'", d)
        with np.errstate(over="ignore"):
            length = 1.0 if isinstance(d, str) else np.linalg.norm(np.asarray(d, dtype=float))
        if not 0 < length < np.inf:
            raise StudyError(
                source,
                k + ".direction",
                "a non-zero 3-vector of finite length",
                None,
                message=f"expected a non-zero 3-vector of finite length, got length {length:.3g} "
                "(only its direction counts: scale it)",
            )
        if c["name"] in seen:
            raise StudyError(source, k + ".name", "a name not used before", c["name"])
        seen.add(c["name"])
        direction = d if isinstance(d, str) else tuple(float(v) for v in d)
        out.append(
            ClearancePoint(
                c["name"], tuple(float(v) for v in c["point_m"]), direction, float(c["gap_m"])
            )
        )
    return tuple(out)
