"""Clearance peaks of a transient from the integrator, never from the output grid.

The output grid of a transient (``samples`` equally spaced times) is what the user wants to
see; it may be far coarser than the motion (3 samples over a 2.8 s start/stop). The largest
excursion of each clearance point, and so the knock verdict, is found on an *integration
grid* instead: the output grid with each interval cut into ``m`` equal steps, ``m`` the
smallest integer giving at least :data:`POINTS_PER_PERIOD` steps per period of the fastest
motion (the highest natural frequency, or the highest harmonic at the highest speed). The
grid's largest sample is then refined on the cubic Hermite interpolant of the state (the
integrator's positions and velocities at both ends of the two steps beside it: its dense
output, error of order ``h^4``), so the peak does not depend on where the grid falls.

The integration grid is visited chunk by chunk (:class:`PeakTracker`), so memory stays
bounded by a chunk however long the profile.

Examples
--------
>>> fine_factor(0.5, 0.01)  # a 0.5 s output step, a 10 ms fastest period: 1600 steps
1600
>>> fine_factor(1e-4, 0.01)
1
"""

from __future__ import annotations

import math
from typing import NamedTuple

import casadi as ca
import numpy as np

#: integration steps per period of the fastest motion, at least
POINTS_PER_PERIOD = 32
#: points on the Hermite interpolant of each of the two steps beside a grid peak
REFINE_POINTS = 65


class Peak(NamedTuple):
    """A clearance point's largest excursion (m), its time (s), crank speed (rad/s) and crank
    acceleration (rad/s^2) then."""

    value: float
    time: float
    speed: float
    alpha: float


class Resolution(NamedTuple):
    """The output step, the fastest period and the integration steps per output step.

    Examples
    --------
    >>> Resolution(0.5, 0.01, 1600).under_resolved, Resolution(1e-4, 0.01, 1).under_resolved
    (True, False)
    """

    output_dt_s: float
    fastest_period_s: float
    fine: int

    @property
    def under_resolved(self) -> bool:
        """True when the output grid is coarser than the fastest period (its table and figures
        miss the motion; the peaks, from the integration grid, do not)."""
        return self.output_dt_s > self.fastest_period_s

    def warning(self) -> str:
        """The one-line warning of an under-resolved output grid."""
        return (
            f"the output grid (step {self.output_dt_s:.3g} s) is coarser than the fastest "
            f"period of the motion ({self.fastest_period_s:.3g} s): the table and figures miss "
            f"it; the peaks and the knock verdict come from the integrator ({self.fine} steps "
            "per output step); raise samples to see the motion"
        )


def fastest_period_s(omega_modes, harmonics, top_speed_rad_s: float) -> float:
    """The period of the fastest motion: the highest natural frequency or the highest
    harmonic of the highest crank speed.

    Parameters
    ----------
    omega_modes : sequence of float
        Natural circular frequencies (rad/s).
    harmonics : sequence of int
        Harmonic orders of the excitation.
    top_speed_rad_s : float
        The highest crank speed (rad/s; its sign is ignored).

    Returns
    -------
    float
        The period (s) of the fastest of those motions.

    Examples
    --------
    >>> round(fastest_period_s([100.0, 200.0], (1, 2), 361.0), 6)  # 2 x 361 rad/s
    0.008702
    """
    fastest = max(max(omega_modes), max(harmonics) * abs(top_speed_rad_s))
    return 2 * math.pi / fastest


def fine_factor(output_dt_s: float, period_s: float) -> int:
    """Integration steps per output step for :data:`POINTS_PER_PERIOD` steps a period.

    Parameters
    ----------
    output_dt_s : float
        The output time step (s).
    period_s : float
        The period of the fastest motion (s), :func:`fastest_period_s`.

    Returns
    -------
    int
        Integration steps per output step, at least 1.
    """
    return max(1, math.ceil(output_dt_s * POINTS_PER_PERIOD / period_s - 1e-9))


def hermite(za: np.ndarray, zb: np.ndarray, h: float, s: np.ndarray) -> np.ndarray:
    """Positions (len(s), 6) on the cubic Hermite interpolant between the states ``za`` and
    ``zb`` (``[x, x']``, 12 each) a step ``h`` apart, at fractions ``s`` of the step.

    Parameters
    ----------
    za, zb : numpy.ndarray, shape (12,)
        States ``[x, x']`` at the start and end of the step (m, rad; m/s, rad/s).
    h : float
        The step (s).
    s : numpy.ndarray, shape (k,)
        Fractions of the step, 0..1.

    Returns
    -------
    numpy.ndarray, shape (k, 6)
        The interpolated positions (m, rad).

    Examples
    --------
    >>> za, zb = np.r_[np.zeros(6), np.ones(6)], np.r_[np.ones(6), np.ones(6)]
    >>> float(hermite(za, zb, 1.0, np.array([0.5]))[0, 0])  # x = t exactly
    0.5
    """
    s = np.asarray(s, dtype=float)[:, None]
    h00 = 2 * s**3 - 3 * s**2 + 1
    h10 = s**3 - 2 * s**2 + s
    h01 = -2 * s**3 + 3 * s**2
    h11 = s**3 - s**2
    return h00 * za[:6] + h10 * h * za[6:] + h01 * zb[:6] + h11 * h * zb[6:]


class PeakTracker:
    """The largest excursion of each clearance point over an integration grid fed chunk by
    chunk: :meth:`add` each chunk's times and states, :attr:`peaks` at the end.

    Parameters
    ----------
    clearance : casadi.Function
        ``u (6) -> excursions (k)`` (:func:`casadi_model.transient.clearance_function`).
    static : (6,) array
        The static equilibrium (excursions are of ``x - static``).
    n_points : int
        Number of clearance points.
    """

    def __init__(self, clearance: ca.Function, static: np.ndarray, n_points: int):
        self.clearance = clearance
        self.static = np.asarray(static, dtype=float)
        self.n = n_points
        self.value = np.full(n_points, -np.inf)
        self.time = np.full(n_points, np.nan)
        self._pending = np.zeros(n_points, dtype=bool)  # peak at a chunk's last row
        self._maps: dict[int, ca.Function] = {}

    def _excursions(self, x: np.ndarray) -> np.ndarray:
        n = x.shape[0]
        if n not in self._maps:
            self._maps[n] = self.clearance.map(n)
        return np.asarray(self._maps[n]((x - self.static).T)).T.reshape(n, self.n)

    def _refine(self, i: int, t: np.ndarray, z: np.ndarray, a: int) -> None:
        """Refine point ``i`` on the step ``a .. a+1`` of the chunk."""
        s = np.linspace(0.0, 1.0, REFINE_POINTS)
        h = float(t[a + 1] - t[a])
        e = self._excursions(hermite(z[a], z[a + 1], h, s))[:, i]
        j = int(np.argmax(e))
        if e[j] > self.value[i]:
            self.value[i], self.time[i] = float(e[j]), float(t[a] + s[j] * h)

    def add(self, t: np.ndarray, z: np.ndarray) -> None:
        """One chunk: times ``t`` (n,) and states ``z`` (n, 12), its first row the previous
        chunk's last (row 0 of the first chunk: the initial state)."""
        if not self.n or t.size < 2:
            return
        e = self._excursions(z[:, :6])
        for i in range(self.n):
            if self._pending[i]:
                self._refine(i, t, z, 0)
                self._pending[i] = False
            k = int(np.argmax(e[:, i]))
            if e[k, i] <= self.value[i]:
                continue
            self.value[i], self.time[i] = float(e[k, i]), float(t[k])
            if k > 0:
                self._refine(i, t, z, k - 1)
            if k < t.size - 1:
                self._refine(i, t, z, k)
            else:
                self._pending[i] = True

    @property
    def peaks(self) -> list[tuple[float, float]]:
        """``(max_excursion_m, time_s)`` of each point."""
        return [(float(v), float(t)) for v, t in zip(self.value, self.time)]
