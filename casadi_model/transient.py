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

import functools
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .assembly import HEAD_PARAMETERS, ModelKey, model_for, model_key, parameter_vector
from .crank import _kinematics_functions, shaking_force_direction
from .errors import ModelError, SolverError, StudyError, integrator_failure
from .lazy import lazy_module
from .loads import load_force_expr
from .modal import ModalResult
from .progress import progress
from .pump import Pump
from .response import DOF_COLUMNS, modal_damping_matrix, modal_of
from .sweeps.forces import driven_modes
from .transient_peaks import Peak, PeakTracker, Resolution, fastest_period_s, fine_factor

pd = lazy_module("pandas")

RADIAL = ("radial_xy", "radial")
EXACT_HARMONICS = (1, 2)
CHUNKS = 50
#: integration steps in one CVODES call at most (bounds memory on a long, finely resolved run)
MAX_CHUNK_STEPS = 20000
# The ODE is not stiff (natural frequencies <= 200 rad/s, excitation 2 x 361 rad/s): Adams with
# functional iteration is about 3x faster than CVODES's default BDF at the same tolerances
# (benchmarks/bench_transient.py).
CVODES_OPTIONS = {
    "linear_multistep_method": "adams",
    "nonlinear_solver_iteration": "functional",
    "disable_internal_warnings": True,  # a failure is one line of ours, not SUNDIALS prints
    "show_eval_warnings": False,  # nor CasADi's warnings of the right-hand side's NaNs
}
#: CVODES tolerances of a transient unless a study sets its own (``tolerances``)
TOLERANCES = {"reltol": 1e-12, "abstol": 1e-15}
_M_R, _R, _L, _B = (
    HEAD_PARAMETERS.index(f"excitation.{k}")
    for k in ("reciprocating_mass", "crank_radius", "rod_length", "cylinder_offset")
)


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


def piston_force_expr(model, theta, omega, alpha, force: str = "exact"):
    """Generalised piston force (6-vector SX, N and N m) at angle, speed and acceleration.

    Parameters
    ----------
    model : PumpModel
        The symbolic model.
    theta, omega, alpha : casadi.SX
        Crank angle (rad), speed (rad/s) and acceleration (rad/s^2).
    force : {"exact", "harmonics"}
        The exact slider-crank inertia force, or the pump's harmonics at the instantaneous
        speed.

    Returns
    -------
    casadi.SX
        The 6-vector (N, N m).
    """
    p = model.p
    direction = shaking_force_direction(p[_B])
    if force == "exact":
        # s, ds/dtheta, d2s/dtheta2 of the exact kinematics (crank.py's one formula, Omega = 1)
        _, ds, dds = _kinematics_functions()["exact"](theta, p[_R], p[_L], 1)
        crank = p[_M_R] * (dds * omega**2 + ds * alpha) * direction
        if not model.load_harmonics:
            return crank
        crank = crank * model.crank_flag
        for j, h in enumerate(model.load_harmonics):  # Re((F_re + i F_im) exp(i h theta))
            re, im = load_force_expr(model.load_parameters(j))
            crank += re * ca.cos(h * theta) - im * ca.sin(h * theta)
        return crank
    F = ca.substitute(model.F_h, model.speed, omega)
    total = ca.SX.zeros(6)
    for j, h in enumerate(model.harmonics):
        total += F[:, j] * ca.cos(h * theta)
        if model.load_harmonics:  # the loads' phases
            total -= model.F_h_im[:, j] * ca.sin(h * theta)
    return total


def force_harmonics(pump: Pump, force: str) -> tuple[int, ...]:
    """Harmonics of a force model: 1 and 2 for ``exact``, the pump's for ``harmonics``, with
    the harmonics of its extra loads.

    Parameters
    ----------
    pump : Pump
        The pump.
    force : {"exact", "harmonics"}
        The force model.

    Returns
    -------
    tuple of int
    """
    e = pump.excitation
    if force != "exact":
        return tuple(e.solved_harmonics)
    return EXACT_HARMONICS + tuple(sorted(set(e.load_harmonics) - set(EXACT_HARMONICS)))


def damping_expr(model, C):
    """The viscous damping of the equations of motion: ``C`` plus the springs' own dampers
    (``C_springs``, when the pump's springs are damped).

    Parameters
    ----------
    model : PumpModel
        The symbolic model.
    C : casadi.SX
        Extra viscous damping (e.g. modal), 6 x 6.

    Returns
    -------
    casadi.SX
        The 6 x 6 viscous damping matrix.
    """
    return C + model.C_springs if model.damped else C


def equations_of_motion(model, z, theta, omega, alpha, C, force: str = "exact"):
    """``(dz/dt, [work rate, dissipation rate])`` as SX, at crank angle, speed, acceleration.

    ``z = [x, x']``; ``M x'' = F_g + F_p(theta, Omega, alpha) - K x - C x'``. Any of
    ``theta, omega, alpha`` may be expressions of time (:func:`profile_exprs`) or states /
    decision variables of a collocation.

    Parameters
    ----------
    model : PumpModel
        The symbolic model.
    z : casadi.SX
        The state ``[x, x']`` (12).
    theta, omega, alpha : casadi.SX
        Crank angle, speed and acceleration.
    C : casadi.SX
        Extra viscous damping, 6 x 6.
    force : {"exact", "harmonics"}
        The force model.

    Returns
    -------
    dz : casadi.SX
        ``dz/dt`` (12).
    rates : casadi.SX
        The work rate of the piston force and the dissipation rate (W).
    """
    x, v = z[:6], z[6:]
    applied = model.F_g + piston_force_expr(model, theta, omega, alpha, force)
    damper = damping_expr(model, C) @ v
    rhs = ca.vertcat(v, ca.solve(model.M, applied - model.K @ x - damper))
    return rhs, ca.vertcat(ca.dot(applied, v), ca.dot(v, damper))


class TransientModel:
    """SX equations of motion of a pump driven through a profile of ``n_knots`` knots.

    Attributes
    ----------
    z : 12-state ``[x, x']``; t : time; p : the model's parameter vector;
    t_k, w_k : profile knots; C : 6x6 damping matrix symbol (``vec(C)`` is an input)
    rhs : SX ``dz/dt``; quad : SX ``[work of F_g + F_p, dissipation x'^T C x']`` (W)
    functions : ``rhs`` (z, t, p, t_k, w_k, C) -> dz, ``transmitted`` (z, p, C) -> (f, |f|)
    """

    def __init__(self, key: ModelKey, n_knots: int, force: str):
        model = model_for(key)
        self.model, self.force, self.n_knots = model, force, n_knots
        self.z, self.t = ca.SX.sym("z", 12), ca.SX.sym("t")
        self.t_k, self.w_k = ca.SX.sym("t_k", n_knots), ca.SX.sym("w_k", n_knots)
        self.C = ca.SX.sym("C", 6, 6)
        self.p = model.p
        x, v = self.z[:6], self.z[6:]
        theta, omega, alpha = profile_exprs(self.t, self.t_k, self.w_k)
        self.rhs, self.quad = equations_of_motion(model, self.z, theta, omega, alpha, self.C, force)
        damper = damping_expr(model, self.C) @ v
        f = (model.K @ (x - model.x_static) + damper)[0:3]
        args, names = (
            [self.z, self.t, self.p, self.t_k, self.w_k, self.C],
            ["z", "t", "p", "t_k", "Omega_k", "C"],
        )
        self.functions = {
            "rhs": ca.Function("transient_rhs", args, [self.rhs], names, ["dz"]),
            "transmitted": ca.Function(
                "transmitted",
                [self.z, self.p, self.C],
                [f, ca.norm_2(f)],
                ["z", "p", "C"],
                ["f", "f_N"],
            ),
        }

    def parameter_symbol(self):
        """``[p, t_k, Omega_k, vec(C), t_offset]``: the integrator's parameter vector."""
        return ca.vertcat(self.p, self.t_k, self.w_k, ca.vec(self.C), self.t_offset)

    @functools.cached_property
    def t_offset(self):
        return ca.SX.sym("t_offset")


@functools.lru_cache(maxsize=32)
def transient_model(key: ModelKey, n_knots: int, force: str = "exact") -> TransientModel:
    """A cached :class:`TransientModel` of the model of ``key``
    (:func:`~casadi_model.assembly.model_key`).

    Parameters
    ----------
    key : ModelKey
        The model's key.
    n_knots : int
        Knots of the speed profile.
    force : {"exact", "harmonics"}
        The force model.

    Returns
    -------
    TransientModel
    """
    return TransientModel(key, n_knots, force)


def transient_model_for(pump: Pump, profile: SpeedProfile, force: str = "exact"):
    """The cached :class:`TransientModel` of a pump (its whole model: inclined springs, loads,
    spring dampers), profile size and force model.

    Parameters
    ----------
    pump : Pump
        The pump.
    profile : SpeedProfile
        Its speed profile (the knot count sizes the model).
    force : {"exact", "harmonics"}
        The force model.

    Returns
    -------
    TransientModel

    Raises
    ------
    ModelError
        When a spring has a hysteretic loss factor: it has no time-domain form (give the
        spring viscous ``c`` instead, or use a steady-state kind).
    """
    lossy = [s.name for s in pump.springs if s.loss_factor]
    if lossy:
        raise ModelError(
            f"{pump.source}: springs {', '.join(lossy)}: a hysteretic loss_factor has no "
            "time-domain form, so a transient cannot integrate it; give the springs viscous "
            "c instead, or use kind response/sweep"
        )
    return transient_model(model_key(pump), profile.size, force)


def integrator_for(
    tm: TransientModel,
    tau_grid,
    reltol: float = TOLERANCES["reltol"],
    abstol: float = TOLERANCES["abstol"],
    options: dict | None = None,
) -> ca.Function:
    """CVODES integrator of the transient over ``tau_grid`` (starting at 0), time
    ``t = t_offset + tau``; parameter :meth:`TransientModel.parameter_symbol`; quadratures
    ``[work, dissipated]`` (J) from the start of the call; ``options`` CVODES options over
    :data:`CVODES_OPTIONS` (Adams, functional iteration).

    Parameters
    ----------
    tm : TransientModel
        The transient model.
    tau_grid : array_like
        Output times from the start of the call (s), from 0.
    reltol, abstol : float
        CVODES tolerances.
    options : dict, optional
        CVODES options over :data:`CVODES_OPTIONS`.

    Returns
    -------
    casadi.Function
    """
    tau = ca.SX.sym("tau")
    t = tm.t_offset + tau
    dae = {
        "x": tm.z,
        "t": tau,
        "p": tm.parameter_symbol(),
        "ode": ca.substitute(tm.rhs, tm.t, t),
        "quad": ca.substitute(tm.quad, tm.t, t),
    }
    grid = [float(s) for s in np.asarray(tau_grid, dtype=float)]
    opts = {
        "reltol": reltol,
        "abstol": abstol,
        "max_num_steps": 10_000_000,
        **CVODES_OPTIONS,
        **(options or {}),
    }
    return ca.integrator("pump_transient", "cvodes", dae, grid[0], grid[1:], opts)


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
    t = np.linspace(profile.t_s[0], profile.t_s[-1], samples)
    params = np.concatenate([p, profile.parameters(), C.ravel(order="F")])
    points = tuple(clearance)
    harmonics = force_harmonics(pump, force)
    period = fastest_period_s(modal.omega_rad_s, harmonics, float(np.max(profile.speed_rad_s)))
    fine = fine_factor((t[-1] - t[0]) / (samples - 1), period)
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
    exc = (
        np.asarray(clearance_function(points).map(samples)(u.T)).T
        if points
        else np.zeros((samples, 0))
    )
    _, f_N = tm.functions["transmitted"].map(samples)(Z.T, p, C)
    direction = np.asarray(ca.evalf(shaking_force_direction(pump.excitation.cylinder_offset)))
    cross = crossings(profile, modal, driven_modes(modal, direction), harmonics)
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
        peaks=[
            Peak(v, tp, float(profile.speed([tp])[0]), float(profile.acceleration([tp])[0]))
            for v, tp in tracker.peaks
        ]
        if tracker
        else [],
        resolution=Resolution(float((t[-1] - t[0]) / (samples - 1)), period, fine),
    )
