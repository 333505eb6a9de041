"""The equations of motion of a pump driven through a speed profile, and their integrator.

Equations of motion (DOF measured from the unloaded position, as in :mod:`time_history`):
``M x'' + C x' + K x = F_g + F_p(t)``, the piston force ``F_p`` ``exact`` or ``harmonics``
(see :mod:`casadi_model.transient`). :func:`integrator_for` wraps the ODE (state ``[x, x']``,
quadratures: the work of gravity and the piston force and the energy dissipated by ``C``) in a
CasADi CVODES integrator whose parameter is ``[p, t_k, Omega_k, vec(C), t_offset]``.
"""

from __future__ import annotations

import functools

import casadi as ca
import numpy as np

from .assembly import HEAD_PARAMETERS, ModelKey, model_for, model_key
from .crank import _kinematics_functions, shaking_force_direction
from .errors import ModelError
from .loads import load_force_expr
from .pump import Pump
from .speed_profile import SpeedProfile, profile_exprs

EXACT_HARMONICS = (1, 2)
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
