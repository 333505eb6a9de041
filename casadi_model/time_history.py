"""Time histories from rest: a CasADi integrator (CVODES) and the exact modal solution.

The pump starts at rest at the origin (the unloaded position, x(0) = 0, x'(0) = 0) and at
t = 0 gravity and the piston force of the pump's harmonics are switched on (crank at top dead
centre at t = 0):

``M x'' + C x' + K x = F_g + sum_h Re((F_h + i F_h_im) exp(i h Omega t))``

with ``C`` the springs' viscous dampers (0 without; a hysteretic loss factor has no time-domain
form and is refused) and ``F_h_im`` the phases of extra loads.

* :func:`integrate` solves it with CasADi's CVODES integrator on the model's SX expressions
  (state ``[x, x']``, the ODE ``x'' = M^-1 (F(t) - K x)``).
* :func:`exact_response` is the closed-form modal superposition: with mass-normalised shapes
  ``Phi`` and ``g = Phi^T F``, each modal coordinate is
  ``q_j = g_g,j / w_j^2 (1 - cos w_j t)
  + sum_h g_h,j (cos h Omega t - cos w_j t) / (w_j^2 - (h Omega)^2)``
  (at exact resonance the limit ``g_h,j t sin(w_j t) / (2 w_j)``); with dampers the
  first-order closed form of :func:`damped_exact_response`.

So z oscillates between 0 and twice the static sag, and the free vibration started by the
step never decays (no damping): the motion is steady state plus free vibration at the natural
frequencies. Displacements in m, rotations in rad.

Examples
--------
>>> from pathlib import Path
>>> from casadi_model.loader import load_pump
>>> pump = load_pump(Path(__file__).parents[1] / "studies" / "pumps" / "baseline.yaml")
>>> th = time_history(pump, t_end_s=0.05, samples=51)
>>> th.max_error_relative()["translations"] < 1e-8
True
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from .assembly import DOF, has_spring_damping, model_for, parameter_vector
from .errors import ModelError, SolverError, integrator_failure
from .lazy import lazy_module
from .modal import ModalResult
from .pump import Pump
from .response import DOF_COLUMNS, modal_of

pd = lazy_module("pandas")

TIME_COLUMNS = ("t_s", *DOF_COLUMNS)
GROUPS = {"translations": (0, 1, 2), "rotations": (3, 4, 5)}


def integrator_for(pump: Pump, t_grid, reltol: float = 1e-12, abstol: float = 1e-15):
    """A CasADi CVODES integrator of ``M x'' + K x = F(t)`` over ``t_grid`` (parameter ``p``).

    Parameters
    ----------
    pump : Pump
        The pump.
    t_grid : array_like
        Output times (s), from 0.
    reltol, abstol : float
        CVODES tolerances.

    Returns
    -------
    casadi.Function
    """
    model = model_for(pump)
    x = ca.SX.sym("x", 6)
    v = ca.SX.sym("v", 6)
    t = ca.SX.sym("t")
    force = model.F_g
    for j, h in enumerate(model.harmonics):  # Re[(F_re + i F_im) e^{i h Omega t}]
        force = force + model.F_h[:, j] * ca.cos(h * model.speed * t)
        if model.load_harmonics:  # phased extra loads
            force = force - model.F_h_im[:, j] * ca.sin(h * model.speed * t)
    damper = model.C_springs @ v if model.damped else 0  # the springs' viscous dampers
    acc = ca.solve(model.M, force - model.K @ x - damper)
    dae = {"x": ca.vertcat(x, v), "p": model.p, "t": t, "ode": ca.vertcat(v, acc)}
    grid = [float(s) for s in np.asarray(t_grid, dtype=float)]
    opts = {
        "reltol": reltol,
        "abstol": abstol,
        "max_num_steps": 10_000_000,
        "disable_internal_warnings": True,  # a failure is our one line, not SUNDIALS prints
        "show_eval_warnings": False,
    }
    return ca.integrator("pump_from_rest", "cvodes", dae, grid[0], grid[1:], opts)


def integrate(pump: Pump, t_grid, reltol: float = 1e-12, abstol: float = 1e-15) -> np.ndarray:
    """Displacements (n, 6) at ``t_grid`` (starting at 0) from CVODES, pump at rest at t = 0.

    Parameters
    ----------
    pump : Pump
        The pump.
    t_grid : array_like
        Output times (s), from 0.
    reltol, abstol : float
        CVODES tolerances.

    Returns
    -------
    numpy.ndarray
        (n, 6) displacements (m, rad).
    """
    t_grid = np.asarray(t_grid, dtype=float)
    _refuse_hysteretic(pump)
    f = integrator_for(pump, t_grid, reltol, abstol)
    try:
        xf = np.asarray(f(x0=np.zeros(12), p=parameter_vector(pump))["xf"])
    except RuntimeError as exc:
        why = integrator_failure(exc)
        raise SolverError(f"CVODES failed: {why}", status=why.split(":")[0], log=str(exc)) from None
    return np.vstack([np.zeros((1, 6)), xf[:6].T])


def _refuse_hysteretic(pump: Pump) -> None:
    lossy = [s.name for s in pump.springs if s.loss_factor]
    if lossy:
        raise ModelError(
            f"{pump.source}: springs {', '.join(lossy)}: a hysteretic loss_factor has no "
            "time-domain form, so a time history cannot integrate it; give the springs "
            "viscous c instead, or use kind response/sweep"
        )


def damped_exact_response(pump: Pump, t) -> np.ndarray:
    """The closed-form solution (n, 6) with the springs' viscous dampers, from rest unloaded.

    First order ``z' = A z + b(t)``, ``z = [x, x']``, ``A = [[0, I], [-M^-1 K, -M^-1 C]]``:
    ``z(t) = z_p(t) + V exp(Lambda t) V^-1 (z(0) - z_p(0))`` with the particular solution
    ``z_p = [x_s, 0] + sum_h Re(Z_h exp(i h Omega t))``, ``(i h Omega - A) Z_h = [0;
    M^-1 (F_h + i F_h_im)]`` and ``A = V Lambda V^-1`` (numpy; the damped modes are complex).

    Parameters
    ----------
    pump : Pump
        A pump whose springs carry viscous dampers.
    t : array_like
        Times (s).

    Returns
    -------
    numpy.ndarray
        (n, 6) displacements (m, rad).
    """
    t = np.asarray(t, dtype=float)
    model = model_for(pump)
    p = parameter_vector(pump)
    M, K = model.evaluate("mass_matrix", p), model.evaluate("stiffness_matrix", p)
    C = np.asarray(model.functions["damping_matrices"](p)[1])
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((6, 6)), np.eye(6)], [-Minv @ K, -Minv @ C]])
    F_h, F_im = (np.asarray(v) for v in model.functions["harmonic_force_complex"](p))
    x_s = model.evaluate("static_displacement", p).ravel()
    zp = np.tile(np.concatenate([x_s, np.zeros(6)]), (t.size, 1)).astype(complex)
    zp0 = zp[0].copy()
    for j, h in enumerate(model.harmonics):
        wh = h * pump.excitation.speed
        b = np.concatenate([np.zeros(6), Minv @ (F_h[:, j] + 1j * F_im[:, j])])
        Z = np.linalg.solve(1j * wh * np.eye(12) - A, b)
        zp += np.outer(np.exp(1j * wh * t), Z)
        zp0 += Z
    lam, V = np.linalg.eig(A)
    c = np.linalg.solve(V, -zp0.real)  # z(0) = 0
    z = zp.real + ((V[None, :, :] * np.exp(np.outer(t, lam))[:, None, :]) @ c).real
    return z[:, :6]


def exact_response(pump: Pump, t) -> np.ndarray:
    """The closed-form modal solution (n, 6) at times ``t`` (see module docstring); with the
    springs' viscous dampers :func:`damped_exact_response`.

    Parameters
    ----------
    pump : Pump
        The pump.
    t : array_like
        Times (s).

    Returns
    -------
    numpy.ndarray
        (n, 6) displacements (m, rad).
    """
    _refuse_hysteretic(pump)
    if has_spring_damping(pump):
        return damped_exact_response(pump, t)
    t = np.asarray(t, dtype=float)
    model = model_for(pump)
    p = parameter_vector(pump)
    modal = modal_of(pump)
    phi, w = modal.shapes, modal.omega_rad_s
    speed = pump.excitation.speed
    g_g = phi.T @ model.evaluate("gravity_force", p).ravel()
    F_h, F_im = (np.asarray(v) for v in model.functions["harmonic_force_complex"](p))
    q = (g_g / w**2)[None, :] * (1 - np.cos(np.outer(t, w)))
    for j, h in enumerate(model.harmonics):
        q += _cosine_from_rest(phi.T @ F_h[:, j], w, h * speed, t)
        q += _sine_from_rest(-(phi.T @ F_im[:, j]), w, h * speed, t)
    return q @ phi.T


def _cosine_from_rest(g, w, wh, t):
    """Modal responses from rest to ``g cos(wh t)`` (n_t, n_modes), resonance by its limit."""
    q = np.zeros((t.size, w.size))
    for k in range(w.size):
        if g[k] == 0.0:
            continue
        if abs(w[k] - wh) <= 1e-9 * w[k]:
            q[:, k] = g[k] * t * np.sin(w[k] * t) / (2 * w[k])
        else:
            q[:, k] = g[k] * (np.cos(wh * t) - np.cos(w[k] * t)) / (w[k] ** 2 - wh**2)
    return q


def _sine_from_rest(g, w, wh, t):
    """Modal responses from rest to ``g sin(wh t)``: ``g (sin wh t - (wh/w) sin w t) /
    (w^2 - wh^2)``, at resonance ``g (sin w t - w t cos w t) / (2 w^2)``."""
    q = np.zeros((t.size, w.size))
    for k in range(w.size):
        if g[k] == 0.0:
            continue
        if abs(w[k] - wh) <= 1e-9 * w[k]:
            q[:, k] = g[k] * (np.sin(w[k] * t) - w[k] * t * np.cos(w[k] * t)) / (2 * w[k] ** 2)
        else:
            q[:, k] = g[k] * (np.sin(wh * t) - wh / w[k] * np.sin(w[k] * t)) / (w[k] ** 2 - wh**2)
    return q


@dataclass(frozen=True)
class TimeHistory:
    """A time history from rest: integrator and exact solution at the same times.

    Attributes
    ----------
    t_s : (n,) times (s)
    x : (n, 6) CVODES solution (m, rad)
    exact : (n, 6) exact modal solution (m, rad)
    speed_rad_s : float
    static : (6,) static sag ``K^-1 F_g``
    modal : ModalResult of the pump
    gravity_force : (6,) F_g (N)
    """

    t_s: np.ndarray
    x: np.ndarray
    exact: np.ndarray
    speed_rad_s: float
    static: np.ndarray
    modal: ModalResult
    gravity_force: np.ndarray

    def to_frame(self) -> pd.DataFrame:
        """Columns ``t_s, x_m, y_m, z_m, thx_rad, thy_rad, thz_rad`` (the integrator's)."""
        return pd.DataFrame(np.column_stack([self.t_s, self.x]), columns=list(TIME_COLUMNS))

    def max_error_relative(self) -> dict[str, float]:
        """Max |integrator - exact| over the window, relative to each DOF group's peak."""
        out = {}
        for name, idx in GROUPS.items():
            peak = np.abs(self.exact[:, idx]).max()
            err = np.abs(self.x[:, idx] - self.exact[:, idx]).max()
            out[name] = float(err / peak) if peak > 0 else float(err)
        return out

    def peak(self) -> dict[str, float]:
        """Max |value| of each DOF over the window."""
        return {d: float(np.abs(self.x[:, i]).max()) for i, d in enumerate(DOF)}

    def dominant_frequency_rad_s(self, dof: int, pad: int = 16) -> float:
        """Angular frequency of the largest spectral peak of one DOF (mean removed, Hann
        window, zero-padded FFT), rad/s."""
        y = self.x[:, dof] - self.x[:, dof].mean()
        n = y.size
        spec = np.abs(np.fft.rfft(y * np.hanning(n), pad * n))
        freqs = np.fft.rfftfreq(pad * n, self.t_s[1] - self.t_s[0]) * 2 * np.pi
        return float(freqs[int(np.argmax(spec))])


def time_history(
    pump: Pump, t_end_s: float, samples: int, reltol: float = 1e-12, abstol: float = 1e-15
) -> TimeHistory:
    """Integrate from rest over ``[0, t_end_s]`` at ``samples`` equally spaced times and
    evaluate the exact solution at the same times.

    Parameters
    ----------
    pump : Pump
    t_end_s : float
        End of the window (s).
    samples : int
        Number of output times, including t = 0.
    reltol, abstol : float
        CVODES tolerances.

    Returns
    -------
    TimeHistory
        CVODES and exact solutions at the same times.
    """
    t = np.linspace(0.0, t_end_s, samples)
    model = model_for(pump)
    p = parameter_vector(pump)
    return TimeHistory(
        t,
        integrate(pump, t, reltol, abstol),
        exact_response(pump, t),
        float(pump.excitation.speed),
        model.evaluate("static_displacement", p).ravel(),
        modal_of(pump),
        model.evaluate("gravity_force", p).ravel(),
    )
