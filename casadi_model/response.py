"""Steady-state response at one speed: static sag, harmonic amplitudes, time reconstruction,
energies and the force transmitted to the housing.

Equations (SI units; amplitudes are **zero-peak**):

* static gravity sag ``x_s = K^-1 F_g``;
* harmonic ``h`` of the piston force ``F_h cos(h Omega t)`` (crank at top dead centre at t = 0)
  drives the amplitude ``X_h = (K - (h Omega)^2 M + i h Omega C)^-1 F_h``; undamped (``C = 0``)
  ``X_h`` is real, the signed coefficient of ``cos(h Omega t)``; damped, it is complex and is
  reported as magnitude ``|X_h|`` and phase ``arg X_h`` (``x = |X| cos(h Omega t + phase)``);
* ``x(t) = x_s + sum_h Re(X_h exp(i h Omega t))``;
* ``C`` is modal damping with one ratio ``zeta`` for every mode:
  ``C = M Phi diag(2 zeta omega_j) Phi^T M`` (``Phi`` mass-normalised), default ``zeta = 0`` as in
  the paper.

All of it is one CasADi Function of ``(p, C)`` (:func:`response_function`), built from the
:class:`~casadi_model.assembly.PumpModel` expressions; the complex solve is the real 12x12 system
``[[A, -h Omega C], [h Omega C, A]] [X_re; X_im] = [F_h; 0]`` with ``A = K - (h Omega)^2 M``.

Examples
--------
>>> from pathlib import Path
>>> from casadi_model.loader import load_pump
>>> pump = load_pump(Path(__file__).parents[1] / "studies" / "pumps" / "baseline.yaml")
>>> r = steady_state(pump)
>>> round(float(r.static[2]) * 1e3, 4)  # z sag (mm)
-1.6144
>>> abs(r.energy["paper_kinetic_J"] / 1.051 - 1) < 0.003  # paper: 1.051 J
True
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .assembly import (
    DOF,
    DOF_UNITS,
    ModelKey,
    complex_system_solve_expr,
    has_spring_damping,
    model_for,
    model_key,
    parameter_vector,
)
from .energy import ENERGY_OUTPUTS, complex_energy_exprs
from .errors import ModelError
from .lazy import lazy_module
from .modal import ModalResult, eigenmodes
from .pump import Pump

pd = lazy_module("pandas")

RESONANCE_REL = 1e-9
RESPONSE_OUTPUTS = (
    "x_static",
    "X_re",
    "X_im",
    "F_h",
    "T_re",
    "T_im",
    "S_re",
    "S_im",
    *ENERGY_OUTPUTS,
)
DOF_COLUMNS = tuple(f"{d}_{u}" for d, u in zip(DOF, DOF_UNITS))


def complex_amplitude_expr(K, M, C, w, F):
    """``(X_re, X_im)`` of ``(K - w^2 M + i w C) X = F`` as SX (real 12x12 solve).

    Parameters
    ----------
    K, M, C : casadi.SX
        Stiffness, mass and viscous damping matrices (n x n).
    w : casadi.SX or float
        Circular frequency of the harmonic (rad/s).
    F : casadi.SX
        Force vector (n x 1).

    Returns
    -------
    X_re, X_im : casadi.SX
        Real and imaginary parts of the amplitude (n x 1).
    """
    A = K - w**2 * M
    big = ca.vertcat(ca.horzcat(A, -w * C), ca.horzcat(w * C, A))
    sol = ca.solve(big, ca.vertcat(F, ca.SX.zeros(6, 1)))
    return sol[0:6], sol[6:12]


@functools.lru_cache(maxsize=64)
def response_function(key: ModelKey) -> ca.Function:
    """``(p, C) -> (x_static, X_re, X_im, F_h, T_re, T_im, <ENERGY_OUTPUTS>)``.

    ``X_*`` and ``T_*`` (transmitted ``(K + i h Omega C) X_h``) are 6 x H, column j for
    ``harmonics[j]``; ``S_*`` (3 n_springs x H) stack the force each spring transmits,
    ``(K_i X_h)[0:3]`` with ``K_i`` the spring's Eq. 8 block (springs only, no damper share);
    the energy outputs follow :func:`casadi_model.energy.complex_energy_exprs`. ``key`` is the
    pump's :func:`~casadi_model.assembly.model_key` (an undamped pump without loads: those go to
    :func:`spring_damped_response_function`).

    Parameters
    ----------
    key : ModelKey
        The model's key (:func:`casadi_model.assembly.model_key` of a pump).

    Returns
    -------
    casadi.Function
        Cached per key.
    """
    model = model_for(key)
    n_springs = key.n_springs
    C = ca.SX.sym("C", 6, 6)
    w = model.speed
    res, ims, t_res, t_ims = [], [], [], []
    for j, h in enumerate(model.harmonics):
        xr, xi = complex_amplitude_expr(model.K, model.M, C, h * w, model.F_h[:, j])
        res.append(xr)
        ims.append(xi)
        t_res.append(model.K @ xr - h * w * (C @ xi))
        t_ims.append(model.K @ xi + h * w * (C @ xr))
    X_re, X_im = ca.horzcat(*res), ca.horzcat(*ims)
    if 1 in model.harmonics:
        x1_re = X_re[:, model.harmonics.index(1)]
    else:
        x1_re = complex_amplitude_expr(model.K, model.M, C, w, model.F_1)[0]
    energy = complex_energy_exprs(model, C, X_re, X_im, x1_re)
    blocks = [model.spring_blocks[i][0:3, :] for i in range(n_springs)]
    S_re = ca.vertcat(*[b @ X_re for b in blocks])
    S_im = ca.vertcat(*[b @ X_im for b in blocks])
    outs = [
        model.x_static,
        X_re,
        X_im,
        model.F_h,
        ca.horzcat(*t_res),
        ca.horzcat(*t_ims),
        S_re,
        S_im,
        *energy,
    ]
    return ca.Function("response", [model.p, C], outs, ["p", "C"], list(RESPONSE_OUTPUTS))


def modal_damping_matrix(modal: ModalResult, damping_ratio: float) -> np.ndarray:
    """``C = M Phi diag(2 zeta omega_j) Phi^T M`` for one modal damping ratio ``zeta``.

    Parameters
    ----------
    modal : ModalResult
        Mass-normalised modes and the mass matrix they are normalised with.
    damping_ratio : float
        Modal damping ratio zeta of every mode.

    Returns
    -------
    numpy.ndarray
        The (6, 6) viscous damping matrix (N s/m, N m s/rad).

    Examples
    --------
    >>> m = eigenmodes(np.diag([4.0, 9.0]), np.eye(2))
    >>> modal_damping_matrix(m, 0.1).round(6).tolist()  # 2 zeta omega on the diagonal
    [[0.4, 0.0], [0.0, 0.6]]
    """
    M, phi = modal.mass_matrix, modal.shapes
    return M @ phi @ np.diag(2.0 * damping_ratio * modal.omega_rad_s) @ phi.T @ M


def modal_of(pump: Pump) -> ModalResult:
    """Modes of a pump from M and K evaluated through the model's CasADi Functions.

    Parameters
    ----------
    pump : Pump
        The pump (its model through :func:`casadi_model.assembly.model_for`).

    Returns
    -------
    ModalResult
        The same as :func:`casadi_model.modal_analysis` of the pump.
    """
    model = model_for(pump)
    p = parameter_vector(pump)
    return eigenmodes(model.evaluate("stiffness_matrix", p), model.evaluate("mass_matrix", p))


def resonances_at(modal: ModalResult, speed: float, harmonics, rel: float = RESONANCE_REL):
    """``(mode, h)`` pairs with ``|h speed - omega_mode| <= rel * omega_mode`` (mode from 0).

    Parameters
    ----------
    modal : ModalResult
        The pump's modes.
    speed : float
        Crank speed Omega (rad/s).
    harmonics : sequence of int
        The harmonics h of the excitation.
    rel : float
        Relative distance counted as a resonance.

    Returns
    -------
    list of (int, int)
        ``(mode, h)`` of every resonance at this speed.

    Examples
    --------
    >>> m = eigenmodes(np.diag([4.0, 9.0]), np.eye(2))
    >>> resonances_at(m, 1.5, (1, 2)), resonances_at(m, 1.6, (1, 2))
    ([(1, 2)], [])
    """
    out = []
    for h in harmonics:
        for j, wn in enumerate(modal.omega_rad_s):
            if wn > 0 and abs(h * speed - wn) <= rel * wn:
                out.append((j, h))
    return out


@dataclass(frozen=True)
class SteadyState:
    """Steady-state response of one pump at one speed (SI units, zero-peak amplitudes).

    Attributes
    ----------
    speed_rad_s : float
    harmonics : tuple of int
    damping_ratio : float
    static : (6,) static sag ``K^-1 F_g`` (m, rad)
    amplitude : (6, H) complex amplitudes, column j for ``harmonics[j]`` (real when undamped)
    force : (6, H) harmonic force amplitudes (N, N m)
    transmitted : (6, H) complex force/moment amplitudes transmitted to the housing (N, N m)
    spring_forces : (n_springs, 3, H) complex force amplitude each spring transmits (N)
    spring_names : tuple of str
    energy : dict of the :data:`~casadi_model.energy.ENERGY_OUTPUTS` (J, N, N m)

    Examples
    --------
    >>> r = SteadyState(2.0, (1,), 0.0, np.zeros(6), np.ones((6, 1)) + 0j,
    ...                 np.zeros((6, 1)), np.zeros((6, 1)), np.zeros((0, 3, 1)))
    >>> r.to_frame()["harmonic"].tolist(), float(r.magnitude[0, 0])
    ([0, 1], 1.0)
    """

    speed_rad_s: float
    harmonics: tuple[int, ...]
    damping_ratio: float
    static: np.ndarray
    amplitude: np.ndarray
    force: np.ndarray
    transmitted: np.ndarray
    spring_forces: np.ndarray
    spring_names: tuple[str, ...] = ()
    energy: dict = field(default_factory=dict)

    @property
    def magnitude(self) -> np.ndarray:
        """``|X_h|`` (6, H)."""
        return np.abs(self.amplitude)

    @property
    def transmitted_force_N(self) -> np.ndarray:
        """Amplitude of the transmitted force per harmonic, ``sqrt(sum |T_i|^2)`` (H,)."""
        return np.sqrt((np.abs(self.transmitted[0:3]) ** 2).sum(axis=0))

    @property
    def transmitted_moment_Nm(self) -> np.ndarray:
        """Amplitude of the transmitted moment about the CoM per harmonic (H,)."""
        return np.sqrt((np.abs(self.transmitted[3:6]) ** 2).sum(axis=0))

    def spring_force_frame(self) -> pd.DataFrame:
        """One row per spring and harmonic: ``spring, harmonic, fx_amp_N, fy_amp_N, fz_amp_N,
        force_amp_N`` (zero-peak magnitudes; ``force_amp_N`` of the 3-vector).

        Returns
        -------
        pandas.DataFrame
        """
        rows = []
        for i, name in enumerate(self.spring_names):
            for j, h in enumerate(self.harmonics):
                f = self.spring_forces[i, :, j]
                rows.append(
                    {
                        "spring": name,
                        "harmonic": h,
                        "fx_amp_N": abs(f[0]),
                        "fy_amp_N": abs(f[1]),
                        "fz_amp_N": abs(f[2]),
                        "force_amp_N": float(np.sqrt((np.abs(f) ** 2).sum())),
                    }
                )
        return pd.DataFrame(rows)

    @property
    def is_damped(self) -> bool:
        """True when the amplitudes are complex (modal damping here)."""
        return self.damping_ratio > 0

    @property
    def phase_rad(self) -> np.ndarray:
        """``arg X_h`` (6, H), radians; 0 or pi when undamped."""
        return np.angle(self.amplitude)

    def displacement(self, t) -> np.ndarray:
        """``x(t) = x_s + sum_h Re(X_h exp(i h Omega t))`` as an (n, 6) array.

        Parameters
        ----------
        t : array_like
            Times (s).

        Returns
        -------
        numpy.ndarray
            (n, 6) displacements (m, rad).

        Examples
        --------
        >>> r = SteadyState(2.0, (1,), 0.0, np.zeros(6), np.ones((6, 1)) + 0j,
        ...                 np.zeros((6, 1)), np.zeros((6, 1)), np.zeros((0, 3, 1)))
        >>> r.displacement([0.0, np.pi / 2])[:, 0].round(12).tolist()
        [1.0, -1.0]
        """
        t = np.atleast_1d(np.asarray(t, dtype=float))
        x = np.tile(self.static, (t.size, 1))
        for j, h in enumerate(self.harmonics):
            x += np.real(np.exp(1j * h * self.speed_rad_s * t)[:, None] * self.amplitude[:, j])
        return x

    def to_frame(self) -> pd.DataFrame:
        """Rows ``harmonic`` 0 (static sag) and each harmonic's amplitude, DOF columns with
        units (``x_m`` ... ``thz_rad``); damped, the amplitude rows hold magnitudes and
        ``*_phase_rad`` columns the phases.

        Returns
        -------
        pandas.DataFrame
        """
        rows = [{"harmonic": 0, **dict(zip(DOF_COLUMNS, self.static + 0.0))}]  # no -0
        damped = self.is_damped
        for j, h in enumerate(self.harmonics):
            amp = (self.magnitude[:, j] if damped else self.amplitude[:, j].real) + 0.0
            row = {"harmonic": h, **dict(zip(DOF_COLUMNS, amp))}
            if damped:
                row.update({f"{d}_phase_rad": v for d, v in zip(DOF, self.phase_rad[:, j])})
            rows.append(row)
        frame = pd.DataFrame(rows)
        return frame.fillna(0.0) if damped else frame


def steady_state(
    pump: Pump, speed: float | None = None, damping_ratio: float = 0.0, source: str = "<pump>"
) -> SteadyState:
    """Steady-state response of ``pump`` at ``speed`` (its ``excitation.speed`` by default).

    A pump with extra loads or per-spring damping is solved by
    :func:`spring_damped_steady_state` (the non-proportionally damped complex system).

    Parameters
    ----------
    pump : Pump
    speed : float, optional
        Crank speed Omega (rad/s).
    damping_ratio : float
        Modal damping ratio of every mode (0: undamped, as in the paper).
    source : str
        Named in error messages (the study file).

    Returns
    -------
    SteadyState
        Static sag, complex amplitudes per harmonic, energies and transmitted forces.

    Raises
    ------
    ModelError
        Undamped, when ``h * speed`` is within 1e-9 (relative) of a natural frequency.
    """
    if pump.excitation.loads or has_spring_damping(pump):
        return spring_damped_steady_state(pump, speed, damping_ratio, source)
    if speed is not None:
        pump = pump.with_excitation(speed=float(speed))
    speed = pump.excitation.speed
    harmonics = tuple(pump.excitation.harmonics)
    modal = modal_of(pump)
    if damping_ratio == 0.0:
        hits = resonances_at(modal, speed, harmonics)
        if hits:
            j, h = hits[0]
            raise ModelError(
                f"{source}: speed: {speed:g} rad/s puts harmonic {h} within "
                f"{RESONANCE_REL:g} (relative) of natural frequency mode {j + 1} "
                f"({modal.omega_rad_s[j]:.6f} rad/s, {modal.dominant_dof[j]}-dominant): the "
                "undamped response is unbounded; choose another speed or set damping_ratio > 0"
            )
    C = modal_damping_matrix(modal, damping_ratio)
    f = response_function(model_key(pump))
    out = dict(zip(RESPONSE_OUTPUTS, (np.asarray(v) for v in f(parameter_vector(pump), C))))
    return SteadyState(
        speed_rad_s=float(speed),
        harmonics=harmonics,
        damping_ratio=float(damping_ratio),
        static=out["x_static"].ravel(),
        amplitude=out["X_re"] + 1j * out["X_im"],
        force=out["F_h"],
        transmitted=out["T_re"] + 1j * out["T_im"],
        spring_forces=(out["S_re"] + 1j * out["S_im"]).reshape(len(pump.springs), 3, -1),
        spring_names=tuple(s.name for s in pump.springs),
        energy={k: float(out[k].item()) for k in ENERGY_OUTPUTS},
    )


# ------------------------------------------ per-spring damping: the non-proportional system

SPRING_DAMPED_OUTPUTS = (
    "x_static",
    "X_re",
    "X_im",
    "F_re",
    "F_im",
    "T_re",
    "T_im",
    "S_re",
    "S_im",
    "dissipated_J",
    "input_work_J",
    *ENERGY_OUTPUTS,
)


def _spring_forces_expr(model, i, w, xr, xi):
    """``(re, im)`` of spring ``i``'s force ``((1 + i eta_i) K_i + i w C_i) X`` (3-vectors)."""
    _, _, eta, _ = model.spring_parameters(i)
    k = model.spring_blocks[i][0:3, :]
    b = eta * k + w * model.damper_blocks[i][0:3, :]
    return k @ xr - b @ xi, k @ xi + b @ xr


@functools.lru_cache(maxsize=64)
def spring_damped_response_function(key: ModelKey) -> ca.Function:
    """``(p, C) -> SPRING_DAMPED_OUTPUTS``: the steady state with per-spring damping.

    Solves ``(K - (h Omega)^2 M + i (H + h Omega (C_springs + C))) X_h = F_h + i F_h_im`` for
    each harmonic, with ``H = sum eta_i K_i`` (hysteretic loss factors) and ``C_springs`` the
    springs' viscous dampers (both from ``p``, see :class:`~casadi_model.assembly.PumpModel`),
    ``C`` an extra viscous matrix (e.g. :func:`modal_damping_matrix`, or zeros).

    Outputs beside :func:`response_function`'s: ``F_re, F_im`` (6 x H) the complex forces;
    ``T_*`` the force transmitted through springs and dampers, ``(K + i B_h) X_h``; ``S_*``
    (3 n x H) each spring's force including its damper; ``dissipated_J`` (1 x H) the energy the
    damping dissipates per cycle of each harmonic, ``pi X^H B_h X``; ``input_work_J`` (1 x H)
    the work of the force per cycle, ``pi (F_im . X_re - F_re . X_im)`` (equal in steady state);
    the energy outputs with the transmitted force and moment of ``T``.

    Parameters
    ----------
    key : ModelKey
        The model's key (:func:`casadi_model.assembly.model_key` of a pump).

    Returns
    -------
    casadi.Function
        Cached per key.
    """
    model = model_for(key)
    n_springs = key.n_springs
    C = ca.SX.sym("C", 6, 6)
    w = model.speed
    cols = {k: [] for k in ("xr", "xi", "tr", "ti", "sr", "si", "wd", "wi")}
    force = moment = 0
    for j, h in enumerate(model.harmonics):
        B = model.H + h * w * (model.C_springs + C)
        fr, fi = model.F_h[:, j], model.F_h_im[:, j]
        xr, xi = complex_system_solve_expr(model.K, model.M, B, h * w, fr, fi)
        tr, ti = model.K @ xr - B @ xi, model.K @ xi + B @ xr
        springs = [_spring_forces_expr(model, i, h * w, xr, xi) for i in range(n_springs)]
        for key, val in (
            ("xr", xr),
            ("xi", xi),
            ("tr", tr),
            ("ti", ti),
            ("sr", ca.vertcat(*[s[0] for s in springs])),
            ("si", ca.vertcat(*[s[1] for s in springs])),
            ("wd", ca.pi * (ca.dot(xr, B @ xr) + ca.dot(xi, B @ xi))),
            ("wi", ca.pi * (ca.dot(fi, xr) - ca.dot(fr, xi))),
        ):
            cols[key].append(val)
        force += ca.norm_2(ca.vertcat(tr[0:3], ti[0:3]))
        moment += ca.norm_2(ca.vertcat(tr[3:6], ti[3:6]))
    X_re, X_im = ca.horzcat(*cols["xr"]), ca.horzcat(*cols["xi"])
    if 1 in model.harmonics:
        x1_re = X_re[:, model.harmonics.index(1)]
    else:
        B1 = model.H + w * (model.C_springs + C)
        x1_re = complex_system_solve_expr(model.K, model.M, B1, w, model.F_1, model.F_1_im)[0]
    energy = complex_energy_exprs(model, model.C_springs + C, X_re, X_im, x1_re)[:-2]
    outs = [
        model.x_static,
        X_re,
        X_im,
        model.F_h,
        model.F_h_im,
        *(ca.horzcat(*cols[k]) for k in ("tr", "ti", "sr", "si", "wd", "wi")),
        *energy,
        force,
        moment,
    ]
    return ca.Function(
        "spring_damped_response", [model.p, C], outs, ["p", "C"], list(SPRING_DAMPED_OUTPUTS)
    )


@dataclass(frozen=True)
class SpringDampedSteadyState(SteadyState):
    """A :class:`SteadyState` of the non-proportionally damped system (per-spring damping),
    with the energy dissipated and the work of the force per cycle of each harmonic (J)."""

    dissipated_J: np.ndarray = field(default_factory=lambda: np.zeros(0))
    input_work_J: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def is_damped(self) -> bool:
        return True


def spring_damped_steady_state(
    pump: Pump, speed: float | None = None, damping_ratio: float = 0.0, source: str = "<pump>"
) -> SpringDampedSteadyState:
    """Steady state with each spring's own damping (``loss_factor``, viscous ``c``), extra
    loads and their phases, and optionally modal ``damping_ratio`` on top.

    Parameters
    ----------
    pump : Pump
    speed : float, optional
        Crank speed Omega (rad/s); the pump's ``excitation.speed`` by default.
    damping_ratio : float
        Modal damping ratio added to the springs' damping (0: none).
    source : str
        Named in error messages (the study file).

    Returns
    -------
    SpringDampedSteadyState
        As :class:`SteadyState`, the amplitudes complex.

    Raises
    ------
    ModelError
        Without any damping, when a harmonic is within 1e-9 of a natural frequency.

    Examples
    --------
    >>> from dataclasses import replace
    >>> from pathlib import Path
    >>> from casadi_model.loader import load_pump
    >>> pump = load_pump(Path(__file__).parents[1] / "studies" / "pumps" / "baseline.yaml")
    >>> pump = replace(pump, springs=tuple(replace(s, loss_factor=0.05) for s in pump.springs))
    >>> r = spring_damped_steady_state(pump)
    >>> bool(abs(r.dissipated_J[0] / r.input_work_J[0] - 1) < 1e-9)
    True
    """
    if speed is not None:
        pump = pump.with_excitation(speed=float(speed))
    e = pump.excitation
    harmonics = model_key(pump).harmonics
    modal = modal_of(pump)
    if damping_ratio == 0.0 and not has_spring_damping(pump):
        hits = resonances_at(modal, e.speed, harmonics)
        if hits:
            j, h = hits[0]
            raise ModelError(
                f"{source}: speed: {e.speed:g} rad/s puts harmonic {h} at natural frequency "
                f"mode {j + 1} ({modal.omega_rad_s[j]:.6f} rad/s) with no damping: the response "
                "is unbounded; give the springs damping or set damping_ratio > 0"
            )
    C = modal_damping_matrix(modal, damping_ratio)
    f = spring_damped_response_function(model_key(pump))
    out = dict(zip(SPRING_DAMPED_OUTPUTS, (np.asarray(v) for v in f(parameter_vector(pump), C))))
    return SpringDampedSteadyState(
        speed_rad_s=float(e.speed),
        harmonics=harmonics,
        damping_ratio=float(damping_ratio),
        static=out["x_static"].ravel(),
        amplitude=out["X_re"] + 1j * out["X_im"],
        force=out["F_re"] + 1j * out["F_im"],
        transmitted=out["T_re"] + 1j * out["T_im"],
        spring_forces=(out["S_re"] + 1j * out["S_im"]).reshape(len(pump.springs), 3, -1),
        spring_names=tuple(s.name for s in pump.springs),
        energy={k: float(out[k].item()) for k in ENERGY_OUTPUTS},
        dissipated_J=out["dissipated_J"].ravel(),
        input_work_J=out["input_work_J"].ravel(),
    )


def helical_design_frame(pump: Pump, response: SteadyState) -> pd.DataFrame:
    """Design checks of every spring that gives its coil geometry in a steady state: the static
    load plus the axial load amplitude of ``response`` (see :mod:`casadi_model.spring_checks`).

    Parameters
    ----------
    pump : Pump
    response : SteadyState
        The pump's steady state (gives the spring forces, speed and harmonics).

    Returns
    -------
    pandas.DataFrame
        :func:`casadi_model.spring_checks.spring_check_frame`.
    """
    from .spring_checks import spring_check_frame, steady_amplitudes

    amplitudes = steady_amplitudes(pump, response)
    return spring_check_frame(pump, amplitudes, response.speed_rad_s, response.harmonics)
