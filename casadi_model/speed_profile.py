"""The crank speed of a start or stop: a piecewise-linear profile and its CasADi form.

The crank speed ``Omega(t)`` is piecewise linear through the knots ``(t_k, Omega_k)`` of a
profile; the crank angle is its integral, ``theta(t) = int_{t_0}^t Omega``, with the crank at top
dead centre at the profile's first time (``t_0 = 0`` in the study files). Both are written in
closed form as CasADi SX expressions of the knots (a sum of ramps), so the knots can be
parameters of a later optimisation. Used by :mod:`casadi_model.transient`.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .errors import StudyError


@dataclass(frozen=True)
class SpeedProfile:
    """A piecewise-linear crank speed: knots ``t_s`` (s, increasing) and ``speed_rad_s``.

    Examples
    --------
    >>> p = SpeedProfile((0.0, 1.0, 2.0), (0.0, 10.0, 10.0))
    >>> p.speed([0.5, 1.5]).tolist(), p.angle([1.0, 2.0]).tolist()
    ([5.0, 10.0], [5.0, 15.0])
    """

    t_s: tuple[float, ...]
    speed_rad_s: tuple[float, ...]

    @property
    def size(self) -> int:
        return len(self.t_s)

    @property
    def duration_s(self) -> float:
        return float(self.t_s[-1] - self.t_s[0])

    def parameters(self) -> np.ndarray:
        """``[t_k..., Omega_k...]``, the profile's entries of the integrator parameter."""
        return np.concatenate([np.asarray(self.t_s, float), np.asarray(self.speed_rad_s, float)])

    def _evaluate(self, t, output: int) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        f = profile_function(self.size).map(t.size)
        res = f(t[None, :], np.asarray(self.t_s, float), np.asarray(self.speed_rad_s, float))
        return np.asarray(res[output]).ravel()

    def angle(self, t) -> np.ndarray:
        """Crank angle (rad) at times ``t``, TDC at the first knot."""
        return self._evaluate(t, 0)

    def speed(self, t) -> np.ndarray:
        """Crank speed (rad/s) at times ``t`` (held at the end values outside the knots)."""
        return self._evaluate(t, 1)

    def acceleration(self, t) -> np.ndarray:
        """Angular acceleration (rad/s^2) at times ``t``."""
        return self._evaluate(t, 2)


def speed_profile_from(knots, source, key: str = "profile") -> SpeedProfile:
    """A :class:`SpeedProfile` from a study's ``[{t_s, speed_rad_s}, ...]`` (validated SI
    numbers); the times must increase strictly (a one-line :class:`StudyError` naming
    ``key[i].t_s`` otherwise).

    Parameters
    ----------
    knots : list of dict
        The study's ``profile`` knots (SI).
    source : str
        The study file (for messages).
    key : str
        The key of the list (for messages).

    Returns
    -------
    SpeedProfile

    Examples
    --------
    >>> speed_profile_from([{"t_s": 0, "speed_rad_s": 0}, {"t_s": 0.3, "speed_rad_s": 361}],
    ...                    "s.yaml").t_s
    (0.0, 0.3)
    """
    for i in range(1, len(knots)):
        if not knots[i]["t_s"] > knots[i - 1]["t_s"]:
            raise StudyError(
                source,
                f"{key}[{i}].t_s",
                f"a time > {knots[i - 1]['t_s']:g} s (times must increase)",
                knots[i]["t_s"],
            )
    return SpeedProfile(
        tuple(float(k["t_s"]) for k in knots), tuple(float(k["speed_rad_s"]) for k in knots)
    )


def profile_exprs(t, t_k, w_k):
    """``(theta, Omega, dOmega/dt)`` of a piecewise-linear speed as SX of ``t`` and the knots.

    ``Omega = w_0 + sum_i (s_i - s_{i-1}) ramp(t - t_i)`` with ``s_i`` the slope after knot
    ``i`` (0 before the first and after the last knot), ``theta`` its integral from ``t_0``.

    Parameters
    ----------
    t : casadi.SX
        Time (s).
    t_k, w_k : casadi.SX
        Knot times (s) and speeds (rad/s).

    Returns
    -------
    theta, omega, alpha : casadi.SX
        Crank angle (rad), speed (rad/s) and acceleration (rad/s^2).
    """
    n = t_k.numel()
    slopes = [(w_k[i + 1] - w_k[i]) / (t_k[i + 1] - t_k[i]) for i in range(n - 1)] + [0]
    theta, omega, alpha = w_k[0] * (t - t_k[0]), w_k[0], 0
    previous = 0
    for i in range(n):
        jump = slopes[i] - previous
        ramp = ca.fmax(t - t_k[i], 0)
        theta += jump * ramp**2 / 2
        omega += jump * ramp
        alpha += jump * ca.if_else(t >= t_k[i], 1, 0)
        previous = slopes[i]
    return theta, omega, alpha


@functools.cache
def profile_function(n_knots: int) -> ca.Function:
    """``(t, t_k, Omega_k) -> (theta, Omega, alpha)`` for a profile of ``n_knots`` knots.

    Parameters
    ----------
    n_knots : int
        Knots of the profile.

    Returns
    -------
    casadi.Function
        Cached per knot count.
    """
    t, t_k, w_k = ca.SX.sym("t"), ca.SX.sym("t_k", n_knots), ca.SX.sym("w_k", n_knots)
    return ca.Function(
        "speed_profile",
        [t, t_k, w_k],
        list(profile_exprs(t, t_k, w_k)),
        ["t", "t_k", "Omega_k"],
        ["theta", "Omega", "alpha"],
    )
