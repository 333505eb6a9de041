"""Start and stop: the pump driven through a speed profile, and the clearance it needs.

The crank speed ``Omega(t)`` is piecewise linear through the knots ``(t_k, Omega_k)`` of a
profile; the crank angle is its integral, ``theta(t) = int_{t_0}^t Omega``, with the crank at top
dead centre at the profile's first time (``t_0 = 0`` in the study files). Both are written in
closed form as CasADi SX expressions of the knots (a sum of ramps), so the knots can be
parameters of a later optimisation.

Equations of motion (DOF measured from the unloaded position, as in :mod:`time_history`):

``M x'' + C x' + K x = F_g + F_p(t)``

with M, K(p), F_g from :class:`~casadi_model.assembly.PumpModel` and ``C`` the modal damping
matrix (:func:`~casadi_model.response.modal_damping_matrix`, an input of the right-hand side; 0
as in the paper). The piston force ``F_p`` acts on the direction ``[1, 0, 0, 0, -b, 0]``
(:func:`~casadi_model.crank.shaking_force_direction`, ``b`` the cylinder offset) with magnitude

* ``force: exact`` (default): ``m_r s''(theta) Omega^2 + m_r s'(theta) dOmega/dt``, with
  ``s(theta)`` the exact piston displacement from top dead centre (crank.py, Eq. 1). With the
  piston position from the crank centre ``x_p(theta) = R cos theta + sqrt(L^2 - R^2 sin^2
  theta) = R + L - s(theta)`` this is ``-m_r (x_p'' Omega^2 + x_p' dOmega/dt)``: the reaction of
  the piston's acceleration on the pump, with the sign of the steady-state model, whose first
  harmonic at constant speed is exactly ``m_r R Omega^2 cos theta`` (the steady-state
  harmonic 1); its even harmonics are ``lambda cos 2 theta`` plus terms of order ``lambda^3``.
  Its harmonics, for resonance crossings, are 1 and 2.
* ``force: harmonics``: the pump's harmonics ``sum_h A_h(Omega) cos(h theta)`` with the
  instantaneous speed and angle (the model's ``F_h`` with its speed entry replaced by
  ``Omega(t)``; no angular-acceleration term).

:func:`integrator_for` wraps the ODE (state ``[x, x']``, quadratures: the work of gravity and
the piston force and the energy dissipated by ``C``) in a CasADi CVODES integrator whose
parameter is ``[p, t_k, Omega_k, vec(C), t_offset]``; the integrator is a CasADi Function, so
its sensitivities with respect to every parameter come by algorithmic differentiation.

A clearance point ``r`` (pump frame, from the CoM) moves as ``u + theta x r`` (small
rotations), ``u`` the displacement from the static equilibrium; its excursion is the signed
component along a unit ``direction`` (one-sided gap) or the norm in the xy plane
(``radial_xy``) or in space (``radial``); :func:`clearance_function`.

The transmitted force is the dynamic part of what the springs and dampers pass to the shell,
``f = [K (x - x_s) + C x']_{x,y,z}`` (the static weight share ``K x_s = -F_g`` removed), and
``transmitted_force_N`` its Euclidean norm: at steady state its peak is the sweep's
``transmitted_force_N`` for one harmonic.

Examples
--------
>>> from pathlib import Path
>>> from casadi_model.loader import load_pump
>>> pump = load_pump(Path(__file__).parents[1] / "studies" / "pumps" / "baseline.yaml")
>>> prof = SpeedProfile((0.0, 0.05), (0.0, 100.0))
>>> tr = transient(pump, prof, samples=11)
>>> tr.x.shape, round(float(tr.speed_rad_s[-1]), 6)
((11, 6), 100.0)
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .assembly import model_for, parameter_vector
from .clearance_points import RADIAL, ClearancePoint, clearance_function, clearance_points_from
from .crank import shaking_force_direction
from .errors import SolverError, integrator_failure
from .lazy import lazy_module
from .modal import ModalResult
from .progress import progress
from .pump import Pump
from .response import DOF_COLUMNS, modal_damping_matrix, modal_of
from .speed_profile import SpeedProfile, profile_exprs, profile_function, speed_profile_from
from .sweeps.forces import driven_modes
from .transient_model import (
    CVODES_OPTIONS,
    EXACT_HARMONICS,
    TOLERANCES,
    TransientModel,
    damping_expr,
    equations_of_motion,
    force_harmonics,
    integrator_for,
    piston_force_expr,
    transient_model,
    transient_model_for,
)
from .transient_peaks import Peak, PeakTracker, Resolution, fastest_period_s, fine_factor

# the profile, the clearance points and the model moved to their own modules; their names stay
# importable from here
__all__ = [
    "CHUNKS",
    "CVODES_OPTIONS",
    "EXACT_HARMONICS",
    "MAX_CHUNK_STEPS",
    "RADIAL",
    "TOLERANCES",
    "ClearancePoint",
    "SpeedProfile",
    "Transient",
    "TransientModel",
    "clearance_function",
    "clearance_points_from",
    "crossings",
    "damping_expr",
    "equations_of_motion",
    "force_harmonics",
    "initial_state",
    "integrator_for",
    "phase_of",
    "piston_force_expr",
    "profile_exprs",
    "profile_function",
    "speed_profile_from",
    "transient",
    "transient_model",
    "transient_model_for",
]

pd = lazy_module("pandas")

CHUNKS = 50
#: integration steps in one CVODES call at most (bounds memory on a long, finely resolved run)
MAX_CHUNK_STEPS = 20000


def crossings(profile: SpeedProfile, modal: ModalResult, driven, harmonics) -> list[dict]:
    """Each time ``h Omega(t)`` passes a driven natural frequency, in time order.

    Parameters
    ----------
    profile : SpeedProfile
        The speed profile.
    modal : ModalResult
        The pump's modes.
    driven : sequence of bool
        The modes the force drives.
    harmonics : sequence of int
        The harmonics h.

    Returns
    -------
    list of dict
        ``{t_s, speed_rad_s, mode (from 1), harmonic, omega_rad_s, phase}`` per crossing,
        in time order.

    Examples
    --------
    >>> from casadi_model.modal import eigenmodes
    >>> m = eigenmodes(np.diag([100.0]), np.eye(1))
    >>> c = crossings(SpeedProfile((0.0, 1.0, 2.0), (0.0, 20.0, 0.0)), m, [True], (1,))
    >>> [(round(e["t_s"], 3), e["phase"]) for e in c]
    [(0.5, 'run_up'), (1.5, 'coast_down')]
    """
    t, w = np.asarray(profile.t_s, float), np.asarray(profile.speed_rad_s, float)
    out = []
    for j in np.flatnonzero(driven):
        for h in harmonics:
            target = modal.omega_rad_s[j] / h
            for i in range(t.size - 1):
                lo, hi = sorted((w[i], w[i + 1]))
                if w[i] == w[i + 1] or not lo < target <= hi:
                    continue
                ti = t[i] + (target - w[i]) / (w[i + 1] - w[i]) * (t[i + 1] - t[i])
                out.append(
                    {
                        "t_s": float(ti),
                        "speed_rad_s": float(target),
                        "mode": int(j + 1),
                        "harmonic": int(h),
                        "omega_rad_s": float(modal.omega_rad_s[j]),
                        "phase": "run_up" if w[i + 1] > w[i] else "coast_down",
                    }
                )
    return sorted(out, key=lambda c: (c["t_s"], c["mode"], c["harmonic"]))


@dataclass(frozen=True)
class Transient:
    """A transient through a speed profile (SI units).

    Attributes
    ----------
    t_s, speed_rad_s : (n,) output times and crank speed
    x, v : (n, 6) displacements from the unloaded position and velocities
    static : (6,) static equilibrium ``K^-1 F_g``
    excursion : (n, k) excursion of each clearance point from its static position (m)
    transmitted_N : (n,) norm of the dynamic transmitted force (N)
    work_J, dissipated_J : (n,) cumulative work of gravity + piston force and dissipation
    points : the clearance points; crossings : list of dicts (see :func:`crossings`)
    M, K : (6, 6) matrices (for energies)
    alpha_rad_s2 : (n,) angular acceleration of the crank
    """

    t_s: np.ndarray
    speed_rad_s: np.ndarray
    x: np.ndarray
    v: np.ndarray
    static: np.ndarray
    excursion: np.ndarray
    transmitted_N: np.ndarray
    work_J: np.ndarray
    dissipated_J: np.ndarray
    points: tuple[ClearancePoint, ...]
    crossings: list = field(default_factory=list)
    M: np.ndarray | None = None
    K: np.ndarray | None = None
    alpha_rad_s2: np.ndarray | None = None
    peaks: list = field(default_factory=list)
    resolution: Resolution | None = None

    def phase(self, k: int) -> str:
        """``run_up``, ``at_speed`` or ``coast_down`` at output sample ``k``."""
        return phase_of(0.0 if self.alpha_rad_s2 is None else self.alpha_rad_s2[k])

    def to_frame(self) -> pd.DataFrame:
        """``t_s, speed_rad_s``, the DOF columns, one excursion per point, transmitted force."""
        cols = {"t_s": self.t_s, "speed_rad_s": self.speed_rad_s}
        # + 0.0 turns -0.0 into 0.0: a "-0" cell would not survive a CSV round trip unchanged
        cols.update({c: self.x[:, i] + 0.0 for i, c in enumerate(DOF_COLUMNS)})
        cols.update({p.column: self.excursion[:, i] for i, p in enumerate(self.points)})
        cols["transmitted_force_N"] = self.transmitted_N
        return pd.DataFrame(cols)

    def mechanical_energy_J(self) -> np.ndarray:
        """Kinetic plus elastic energy (elastic measured from the unloaded position), J."""
        ke = 0.5 * np.einsum("ni,ij,nj->n", self.v, self.M, self.v)
        pe = 0.5 * np.einsum("ni,ij,nj->n", self.x, self.K, self.x)
        return ke + pe

    def energy_residual_J(self) -> np.ndarray:
        """``work - (E(t) - E(0)) - dissipated``: zero for an exact solution."""
        e = self.mechanical_energy_J()
        return self.work_J - (e - e[0]) - self.dissipated_J

    def clearance_summary(self) -> dict:
        """Per point: ``max_excursion_m``, ``time_of_max_s``, ``speed_at_max_rad_s``,
        ``phase_at_max``, ``gap_m``, ``margin_m`` (gap - max) and ``knocks`` (margin < 0)."""
        out = {}
        for i, pt in enumerate(self.points):
            if self.peaks:  # from the integration grid and its dense output
                peak, t_max, w_max, a_max = self.peaks[i]
            else:
                k = int(np.argmax(self.excursion[:, i]))
                peak, t_max, w_max = self.excursion[k, i], self.t_s[k], self.speed_rad_s[k]
                a_max = 0.0 if self.alpha_rad_s2 is None else self.alpha_rad_s2[k]
            peak = float(peak)
            out[pt.name] = {
                "max_excursion_m": peak,
                "time_of_max_s": float(t_max),
                "speed_at_max_rad_s": float(w_max),
                "phase_at_max": phase_of(a_max),
                "gap_m": pt.gap_m,
                "margin_m": pt.gap_m - peak,
                "knocks": bool(peak > pt.gap_m),
            }
        return out


def phase_of(alpha: float) -> str:
    """``run_up``, ``at_speed`` or ``coast_down`` for a crank acceleration (rad/s^2).

    Parameters
    ----------
    alpha : float
        Crank acceleration (rad/s^2).

    Returns
    -------
    str
    """
    return "run_up" if alpha > 0 else "coast_down" if alpha < 0 else "at_speed"


def initial_state(static: np.ndarray, initial: str) -> np.ndarray:
    """``[x, x']`` at the start: at rest at the static equilibrium or at the origin.

    Parameters
    ----------
    static : numpy.ndarray
        The static displacement (6).
    initial : {"static", "unloaded"}
        Where the pump starts.

    Returns
    -------
    numpy.ndarray
        ``[x, x']`` (12).
    """
    return np.concatenate([static if initial == "static" else np.zeros(6), np.zeros(6)])


def _integrate_chunks(
    tm: TransientModel, t: np.ndarray, z0, params, tol, label, fine=1, peaks=None
):
    """Integrate over the uniform grid ``t`` in about :data:`CHUNKS` segments (one CVODES call
    each, the same for every run so results never depend on the progress bar), each output
    step cut into ``fine`` integration steps whose states go to ``peaks`` (a
    :class:`~casadi_model.transient_peaks.PeakTracker`) chunk by chunk; the states and
    quadratures on ``t``."""
    n = t.size
    size = max(1, min(-(-(n - 1) // CHUNKS), MAX_CHUNK_STEPS // fine))
    dt = (t[-1] - t[0]) / (n - 1)
    starts = list(range(0, n - 1, size))
    cache = {}
    zs, qs = [np.asarray(z0, float)[:, None]], [np.zeros((2, 1))]
    for s in progress(starts, label):
        k = min(size, n - 1 - s)
        if k not in cache:
            cache[k] = integrator_for(tm, dt / fine * np.arange(k * fine + 1), **tol)
        start = zs[-1][:, -1]
        try:
            res = cache[k](x0=start, p=np.concatenate([params, [t[s]]]))
        except RuntimeError as exc:
            why = integrator_failure(exc)
            raise SolverError(
                f"CVODES failed at t = {t[s]:.6g} s: {why}", status=why.split(":")[0], log=str(exc)
            ) from None
        xf, qf = np.asarray(res["xf"]), np.asarray(res["qf"])
        if peaks is not None:
            peaks.add(t[s] + dt / fine * np.arange(k * fine + 1), np.hstack([start[:, None], xf]).T)
        zs.append(xf[:, fine - 1 :: fine])
        qs.append(qs[-1][:, -1:] + qf[:, fine - 1 :: fine])
    return np.hstack(zs).T, np.hstack(qs).T


def _output_grid(profile: SpeedProfile, samples: int, modal: ModalResult, harmonics):
    """The output times, the fastest period resolved and the integration steps per output step."""
    t = np.linspace(profile.t_s[0], profile.t_s[-1], samples)
    period = fastest_period_s(modal.omega_rad_s, harmonics, float(np.max(profile.speed_rad_s)))
    return t, period, fine_factor((t[-1] - t[0]) / (samples - 1), period)


def _excursions(points: tuple, u: np.ndarray) -> np.ndarray:
    """Each clearance point's excursion (columns) at the displacements ``u`` (rows)."""
    n = u.shape[0]
    return np.asarray(clearance_function(points).map(n)(u.T)).T if points else np.zeros((n, 0))


def _crossings_of(pump: Pump, profile: SpeedProfile, modal: ModalResult, harmonics) -> list:
    """The resonance crossings of the modes the piston force drives (:func:`crossings`)."""
    direction = np.asarray(ca.evalf(shaking_force_direction(pump.excitation.cylinder_offset)))
    return crossings(profile, modal, driven_modes(modal, direction), harmonics)


def _peaks_of(tracker, profile: SpeedProfile) -> list:
    """The tracker's peaks with the speed and acceleration at their times (none without)."""
    if not tracker:
        return []
    return [
        Peak(v, tp, float(profile.speed([tp])[0]), float(profile.acceleration([tp])[0]))
        for v, tp in tracker.peaks
    ]


def transient(
    pump: Pump,
    profile: SpeedProfile,
    samples: int,
    damping_ratio: float = 0.0,
    force: str = "exact",
    initial: str = "static",
    clearance=(),
    reltol: float = TOLERANCES["reltol"],
    abstol: float = TOLERANCES["abstol"],
    label: str = "transient",
) -> Transient:
    """Integrate the pump through ``profile`` and evaluate clearances and transmitted force.

    Parameters
    ----------
    pump : Pump
    profile : SpeedProfile
    samples : int
        Equally spaced output times over the profile, both ends included.
    damping_ratio : float
        Modal damping ratio of every mode (0: undamped, as in the paper).
    force : {"exact", "harmonics"}
    initial : {"static", "unloaded"}
        At rest at the static equilibrium, or at rest unloaded with gravity applied at t_0.
    clearance : sequence of ClearancePoint
    reltol, abstol : float
        CVODES tolerances.
    label : str
        Progress-bar label.

    Returns
    -------
    Transient
        The histories, clearances, crossings, transmitted force and energy balance.
    """
    tm = transient_model_for(pump, profile, force)
    model = model_for(pump)
    p = parameter_vector(pump)
    modal = modal_of(pump)
    C = modal_damping_matrix(modal, damping_ratio)
    static = model.evaluate("static_displacement", p).ravel()
    params = np.concatenate([p, profile.parameters(), C.ravel(order="F")])
    points = tuple(clearance)
    harmonics = force_harmonics(pump, force)
    t, period, fine = _output_grid(profile, samples, modal, harmonics)
    tracker = PeakTracker(clearance_function(points), static, len(points)) if points else None
    Z, Q = _integrate_chunks(
        tm,
        t,
        initial_state(static, initial),
        params,
        {"reltol": reltol, "abstol": abstol},
        label,
        fine,
        tracker,
    )
    u = Z[:, :6] - static
    exc = _excursions(points, u)
    _, f_N = tm.functions["transmitted"].map(samples)(Z.T, p, C)
    cross = _crossings_of(pump, profile, modal, harmonics)
    return Transient(
        t,
        profile.speed(t),
        Z[:, :6],
        Z[:, 6:],
        static,
        exc,
        np.asarray(f_N).ravel(),
        Q[:, 0],
        Q[:, 1],
        points,
        cross,
        modal.mass_matrix,
        model.evaluate("stiffness_matrix", p),
        profile.acceleration(t),
        peaks=_peaks_of(tracker, profile),
        resolution=Resolution(float((t[-1] - t[0]) / (samples - 1)), period, fine),
    )
