"""Frequency sweeps: the steady-state response over many speeds, vectorised.

For each speed Omega of the grid, the same quantities as :mod:`casadi_model.response` (SI units,
zero-peak amplitudes): the first-harmonic amplitudes of x and theta_y (the paper's Figs. 7-8),
the energies of every convention (:data:`~casadi_model.energy.ENERGY_OUTPUTS`) and the force and
moment transmitted to the housing.

Evaluation is by **modal superposition of the same model**: M, K and the speed-dependent force
vectors come from the model's CasADi Functions (the forces through a mapped Function of
``(p, Omega)``); then, with mass-normalised shapes ``Phi`` and natural frequencies ``omega_j``,

``X_h(Omega) = Phi diag(1 / (omega_j^2 - (h Omega)^2 + 2 i zeta omega_j h Omega)) Phi^T F_h(Omega)``

which is exactly ``(K - (h Omega)^2 M + i h Omega C)^-1 F_h`` for modal damping ``C``
(:func:`~casadi_model.response.modal_damping_matrix`). Modes the force does not drive
(``|phi_j^T F| <= 1e-9 max_k |phi_k^T F|``, the y-theta_x-theta_z block here) contribute exactly
zero and are dropped, so their frequencies are not singular. :func:`casadi_sweep` evaluates the
CasADi response Function mapped over the speeds; tests and the sweep study cross-check the two.

A speed where ``h Omega`` is within 1e-9 (relative) of a driven natural frequency is a
*resonance*: undamped, its amplitudes and energies are unbounded and reported as ``inf``
(never divided by zero). :func:`speed_grid` adds refinement points on both sides of every
resonance, down to 1e-6 relative distance, and the resonance itself, so peaks do not depend on
the grid.

Examples
--------
>>> grid, centre = speed_grid(0.0, 10.0, 11, [5.0], points_per_side=2)
>>> grid.size, int(centre.sum()), float(grid[centre][0])
(15, 1, 5.0)
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import casadi as ca
import numpy as np
import pandas as pd

from .assembly import inclined_springs, model_for, model_key, parameter_vector, pump_model
from .errors import ModelError
from .pump import Pump
from .energy import ENERGY_OUTPUTS
from .modal import ModalResult
from .progress import progress
from .response import (RESONANCE_REL, has_spring_damping, modal_damping_matrix, modal_of,
                       response_function, spring_damped_response_function)

SWEEP_COLUMNS = ("variant", "omega_rad_s", "x_amp_m", "thy_amp_rad", *ENERGY_OUTPUTS,
                 "resonance")
NUMERIC_COLUMNS = ("x_amp_m", "thy_amp_rad", *ENERGY_OUTPUTS)
DRIVEN_REL = 1e-9
CHUNK = 250_000


def speed_grid(start: float, stop: float, count: int, centres, points_per_side: int = 30,
               closest_rel: float = 1e-6, farthest_rel: float = 1e-2):
    """A uniform grid plus refinement around each centre (resonance) speed.

    Parameters
    ----------
    start, stop : float
        Range (rad/s).
    count : int
        Points of the uniform grid.
    centres : sequence of float
        Speeds to refine around (rad/s); each is added itself, and ``points_per_side`` points
        at relative distances log-spaced from ``farthest_rel`` to ``closest_rel`` on each side.
    points_per_side : int
    closest_rel, farthest_rel : float

    Returns
    -------
    speeds : numpy.ndarray
        Sorted, unique speeds within ``[start, stop]``.
    is_centre : numpy.ndarray of bool
        True at the centre speeds.
    """
    parts = [np.linspace(start, stop, count)]
    centres = np.asarray([c for c in centres if start <= c <= stop], dtype=float)
    if points_per_side > 0 and centres.size:
        d = np.geomspace(farthest_rel, closest_rel, points_per_side)
        parts += [np.outer(centres, 1 - d).ravel(), np.outer(centres, 1 + d).ravel()]
    speeds = np.concatenate(parts + [centres])
    speeds = np.unique(speeds[(speeds >= start) & (speeds <= stop)])
    return speeds, np.isin(speeds, centres)


@functools.lru_cache(maxsize=64)
def force_of_speed(n_springs: int, harmonics: tuple[int, ...],
                   load_harmonics: tuple[int, ...] = (), imaginary: bool = False) -> ca.Function:
    """``(p, Omega) -> (F_1, F_h)``: the model's force vectors with the speed replaced (their
    imaginary parts, the extra loads' phases, with ``imaginary``)."""
    model = pump_model(n_springs, harmonics, load_harmonics)
    w = ca.SX.sym("Omega")
    p_w = ca.vertcat(model.p[:8], w, model.p[9:])
    outs = [model.F_1_im, model.F_h_im] if imaginary else [model.F_1, model.F_h]
    f = ca.Function("forces", [model.p], [ca.SX(o) for o in outs])
    return ca.Function("forces_at", [model.p, w], f(p_w), ["p", "Omega"], ["F_1", "F_h"])


def driven_modes(modal: ModalResult, forces: np.ndarray, rel: float = DRIVEN_REL) -> np.ndarray:
    """Bool per mode: does any column of ``forces`` (n x k) drive it (modal participation)?

    Examples
    --------
    >>> from casadi_model.modal import modal_analysis
    >>> driven_modes(modal_analysis(np.diag([1.0, 4.0]), np.eye(2)), np.array([[1.0], [0.0]]))
    array([ True, False])
    """
    forces = np.asarray(forces, dtype=float)
    gamma = np.abs(modal.shapes.T @ forces.reshape(forces.shape[0], -1))
    return (gamma > rel * gamma.max()).any(axis=1)


def resonance_speeds(modal: ModalResult, driven, harmonics) -> list[tuple[float, int, int]]:
    """``(speed, mode, h)`` with ``h speed = omega_mode`` for each driven mode and harmonic."""
    return sorted((float(modal.omega_rad_s[j] / h), j, h) for h in harmonics
                  for j in np.flatnonzero(driven))


@dataclass(frozen=True)
class SweepResult:
    """One variant's sweep (SI units; amplitudes zero-peak).

    Attributes
    ----------
    variant : str
    omega_rad_s : (n,) speeds
    values : dict of column name -> (n,) array, for :data:`NUMERIC_COLUMNS`; ``inf`` at undamped
        resonances
    resonance : (n,) bool
    modal : ModalResult of the variant
    driven : (6,) bool, modes the force drives
    damping_ratio : float

    Examples
    --------
    >>> from casadi_model.loader import load_pump
    >>> s = modal_sweep(load_pump("studies/pumps/baseline.yaml"), [100.0, 200.0], 0.02, "base")
    >>> s.to_frame()[["variant", "omega_rad_s"]].values.tolist()
    [['base', 100.0], ['base', 200.0]]
    """

    variant: str
    omega_rad_s: np.ndarray
    values: dict
    resonance: np.ndarray
    modal: ModalResult
    driven: np.ndarray
    damping_ratio: float = 0.0
    driven_by_harmonic: tuple = ()  # (6,) bool per solved harmonic, when loads make them differ

    def resonances(self, harmonics) -> list[tuple[float, int, int]]:
        """``(speed, mode, h)`` of every resonance: the modes each harmonic drives."""
        if not self.driven_by_harmonic:
            return resonance_speeds(self.modal, self.driven, harmonics)
        return sorted((float(self.modal.omega_rad_s[j] / h), j, h)
                      for h, on in zip(harmonics, self.driven_by_harmonic)
                      for j in np.flatnonzero(on))

    def __getitem__(self, column: str) -> np.ndarray:
        return self.values[column]

    def to_frame(self) -> pd.DataFrame:
        """Columns :data:`SWEEP_COLUMNS` (``resonance`` as 0/1)."""
        data = {"variant": self.variant, "omega_rad_s": self.omega_rad_s}
        data.update({k: self.values[k] for k in NUMERIC_COLUMNS})
        data["resonance"] = self.resonance.astype(int)
        return pd.DataFrame(data, columns=list(SWEEP_COLUMNS))

    def peak_speeds(self, column: str = "x_amp_m") -> np.ndarray:
        """Speeds of the local maxima of a column over finite values (rad/s)."""
        v = np.where(np.isfinite(self.values[column]), self.values[column], np.inf)
        inner = (v[1:-1] > v[:-2]) & (v[1:-1] >= v[2:])
        return self.omega_rad_s[1:-1][inner]


def _modal_chunk(w, F1, Fh, harmonics, phi, omega, keep, zeta, M, K, C, x_s):
    """All :data:`NUMERIC_COLUMNS` for speeds ``w`` (n,), forces (6, n) and (6, H, n)."""
    def amplitude(F, h):
        gamma = (phi.T @ F) * keep[:, None]
        den = omega[:, None] ** 2 - (h * w[None, :]) ** 2  # real when undamped: half the work
        if zeta:
            den = den + 2j * zeta * omega[:, None] * h * w[None, :]
        with np.errstate(divide="ignore", invalid="ignore"):
            q = np.where(gamma != 0, gamma / den, 0.0)
            return phi @ q

    X1 = amplitude(F1, 1)
    out = {"x_amp_m": np.abs(X1[0]), "thy_amp_rad": np.abs(X1[4])}
    x = x_s[:, None] + X1.real
    out["paper_kinetic_J"] = w**2 / 2 * _quadratic(M, x)
    out["paper_potential_J"] = 0.5 * _quadratic(K, x)
    ck = np.zeros_like(w)
    cp = np.zeros_like(w)
    force = np.zeros_like(w)
    moment = np.zeros_like(w)
    for j, h in enumerate(harmonics):
        X = X1 if h == 1 else amplitude(Fh[:, j, :], h)
        ck += (h * w) ** 2 / 4 * _quadratic(M, X)
        cp += 0.25 * _quadratic(K, X)
        T = K @ X + 1j * h * w[None, :] * (C @ X) if zeta else K @ X
        force += np.sqrt((np.abs(T[0:3]) ** 2).sum(axis=0))
        moment += np.sqrt((np.abs(T[3:6]) ** 2).sum(axis=0))
    out["paper_total_J"] = out["paper_kinetic_J"] + out["paper_potential_J"]
    out.update({"cycle_mean_kinetic_J": ck, "cycle_mean_potential_J": cp,
                "cycle_mean_total_J": ck + cp, "transmitted_force_N": force,
                "transmitted_moment_Nm": moment})
    return out


def _mapped_forces(forces: ca.Function, w: np.ndarray, n_harmonics: int,
                   block: int = 8192):
    """Evaluate ``forces`` (Omega -> F_1, F_h) over ``w``: one map of ``block`` speeds, called
    block by block through CasADi's zero-copy buffer interface (a map's construction costs
    more per element than its evaluation). Returns F_1 (6, n) and F_h (6, H, n)."""
    n = w.size
    block = max(1, min(block, n))
    f1 = np.empty((n, 6))  # C-order (n, 6) is CasADi's column-major 6 x n
    fh = np.empty((n * n_harmonics, 6))
    buf, evaluate = forces.map(block).buffer()
    for s in range(0, n, block):
        m = min(block, n - s)
        if m == block:
            arg = np.ascontiguousarray(w[s:s + m], dtype=float)
            o1, oh = f1[s:s + m], fh[s * n_harmonics:(s + m) * n_harmonics]
        else:  # last, partial block: pad
            arg = np.zeros(block)
            arg[:m] = w[s:]
            o1, oh = np.empty((block, 6)), np.empty((block * n_harmonics, 6))
        buf.set_arg(0, memoryview(arg))
        buf.set_res(0, memoryview(o1))
        buf.set_res(1, memoryview(oh))
        evaluate()
        if m != block:
            f1[s:] = o1[:m]
            fh[s * n_harmonics:] = oh[:m * n_harmonics]
    return f1.T, fh.reshape(n, n_harmonics, 6).transpose(2, 1, 0)


def _quadratic(A: np.ndarray, X: np.ndarray) -> np.ndarray:
    """``Re(X^H A X)`` column by column, for real symmetric A (6, 6) and X (6, n)."""
    if np.iscomplexobj(X):
        return np.real(np.sum(X.conj() * (A @ X), axis=0))
    return np.sum(X * (A @ X), axis=0)


def _resonant(w, omega, driven, harmonics):
    """Bool (n,): ``h w`` within :data:`RESONANCE_REL` of a driven frequency, any ``h``."""
    hit = np.zeros(w.shape, dtype=bool)
    for h in harmonics:
        for wn in omega[driven]:
            hit |= np.abs(h * w - wn) <= RESONANCE_REL * wn
    return hit


def modal_sweep(pump: Pump, speeds, damping_ratio: float = 0.0, variant: str = "pump",
                chunk: int = CHUNK) -> SweepResult:
    """Sweep ``pump`` over ``speeds`` (rad/s) by modal superposition (see module docstring).

    Parameters
    ----------
    pump : Pump
    speeds : array_like
        Crank speeds Omega (rad/s).
    damping_ratio : float
        Modal damping ratio of every mode (0: undamped).
    variant : str
        Label of the rows.
    chunk : int
        Speeds evaluated per vectorised block (memory bound).

    Returns
    -------
    SweepResult
    """
    w_all = np.asarray(speeds, dtype=float).ravel()
    if has_spring_damping(pump):
        raise ModelError(f"{pump.source}: a sweep solves modal damping only; per-spring "
                         "damping (loss_factor, c) needs kind response at each speed")
    harmonics = tuple(pump.excitation.solved_harmonics)
    loads = pump.excitation.load_harmonics
    model = model_for(pump)
    p = parameter_vector(pump)
    M = model.evaluate("mass_matrix", p)
    K = model.evaluate("stiffness_matrix", p)
    x_s = model.evaluate("static_displacement", p).ravel()
    modal = modal_of(pump)
    C = modal_damping_matrix(modal, damping_ratio)
    # the model's forces with this pump's numbers folded in: a Function of Omega alone
    w_sym = ca.SX.sym("Omega")
    forces = ca.Function("forces_of_speed", [w_sym],
                         force_of_speed(len(pump.springs), harmonics, loads)(ca.DM(p), w_sym))
    forces_im = ca.Function("forces_im_of_speed", [w_sym], force_of_speed(
        len(pump.springs), harmonics, loads, True)(ca.DM(p), w_sym)) if loads else None
    units = [np.asarray(v) for v in forces(1.0)]
    units += [np.asarray(v) for v in forces_im(1.0)] if loads else []
    driven = driven_modes(modal, np.hstack(units))
    # with extra loads the harmonics drive different modes: resonances per harmonic
    by_h = [driven_modes(modal, np.hstack([u[:, j:j + 1] for u in units[1::2]]))
            for j in range(len(harmonics))] if loads else [driven] * len(harmonics)
    first = (driven_modes(modal, np.hstack(units[0::2])) if loads else driven)
    keep = driven.astype(float)
    values = {k: np.empty_like(w_all) for k in NUMERIC_COLUMNS}
    starts = range(0, w_all.size, chunk)
    for s in progress(starts, f"sweep {variant}", total=len(starts)):
        w = w_all[s:s + chunk]
        F1, Fh = _mapped_forces(forces, w, len(harmonics))
        if loads:  # phased extra loads: complex forces
            F1i, Fhi = _mapped_forces(forces_im, w, len(harmonics))
            F1, Fh = F1 + 1j * F1i, Fh + 1j * Fhi
        with np.errstate(invalid="ignore"):  # inf * 0 at undamped resonances: set below
            out = _modal_chunk(w, F1, Fh, harmonics, modal.shapes, modal.omega_rad_s, keep,
                               damping_ratio, M, K, C, x_s)
        for k in NUMERIC_COLUMNS:
            values[k][s:s + chunk] = out[k]
    res1 = _resonant(w_all, modal.omega_rad_s, first, (1,))
    resh = np.zeros(w_all.shape, dtype=bool)
    for h, on in zip(harmonics, by_h):
        resh |= _resonant(w_all, modal.omega_rad_s, on, (h,))
    if damping_ratio == 0.0:
        for k in NUMERIC_COLUMNS:
            hit = res1 if (k.startswith("paper") or k.endswith("amp_m") or
                           k.endswith("amp_rad")) else resh
            values[k][hit] = np.inf
    return SweepResult(variant, w_all, values, res1 | resh, modal, driven, float(damping_ratio),
                       tuple(by_h) if loads else ())


def casadi_sweep(pump: Pump, speeds, damping_ratio: float = 0.0) -> dict[str, np.ndarray]:
    """The :data:`NUMERIC_COLUMNS` from the CasADi response Function mapped over ``speeds``
    (the direct solve of the model; slower, used to cross-check :func:`modal_sweep`)."""
    w = np.asarray(speeds, dtype=float).ravel()
    harmonics = tuple(pump.excitation.solved_harmonics)
    C = modal_damping_matrix(modal_of(pump), damping_ratio)
    p = np.tile(parameter_vector(pump)[:, None], (1, w.size))
    p[8, :] = w
    f = (spring_damped_response_function(*model_key(pump)) if pump.excitation.loads
         else response_function(len(pump.springs), harmonics, inclined_springs(pump)))
    out = dict(zip(f.name_out(), (np.asarray(v) for v in f.map(w.size)(p, C))))
    H = len(harmonics)
    if 1 in harmonics:
        j = harmonics.index(1)
        X1 = (out["X_re"] + 1j * out["X_im"]).reshape(6, w.size, H)[:, :, j]
    else:  # first harmonic not listed: x/theta_y amplitudes from its own model
        return {**casadi_sweep(pump.with_excitation(harmonics=(1,)), w, damping_ratio),
                **{k: out[k].ravel() for k in ENERGY_OUTPUTS if not k.startswith("paper")}}
    res = {"x_amp_m": np.abs(X1[0]), "thy_amp_rad": np.abs(X1[4])}
    res.update({k: out[k].ravel() for k in ENERGY_OUTPUTS})
    return res


def max_relative_difference(a: dict, b: dict, columns=NUMERIC_COLUMNS) -> float:
    """Largest ``|a - b| / |b|`` over the finite, non-zero entries of the given columns.

    Examples
    --------
    >>> max_relative_difference({"v": np.array([1.0, 2.0])}, {"v": np.array([1.0, 2.2])}, ["v"])
    0.0909...
    """
    worst = 0.0
    for k in columns:
        x, y = np.asarray(a[k]), np.asarray(b[k])
        ok = np.isfinite(x) & np.isfinite(y) & (y != 0)
        if ok.any():
            worst = max(worst, float(np.max(np.abs(x[ok] - y[ok]) / np.abs(y[ok]))))
    return worst


def variant_pumps(study) -> list[tuple[str, Pump]]:
    """``(name, pump)`` for each of a study's ``variants`` (default: the pump as ``pump``).

    Shared by the kinds that compare variants (sweep, parametric); each variant is applied and
    checked by :func:`casadi_model.variants.apply_variant` (a bad one is a one-line error).

    Parameters
    ----------
    study : casadi_model.pump.Study
        Its ``settings["variants"]``: ``{name, target, rigidity, position}`` mappings.
    """
    from .variants import apply_variant

    variants = study.settings.get("variants", [{"name": "pump"}])
    return [(v["name"], apply_variant(study.pump, v, study.source, f"variants[{i}]"))
            for i, v in enumerate(variants)]
