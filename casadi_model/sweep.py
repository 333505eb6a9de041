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
CasADi response Function mapped over the speeds; tests and the sweep study cross-check the two
(the study on a sample: spread speeds and every resonance neighbourhood).

The kernel works on constants computed once per pump (:func:`modal_constants`): the modal
forces ``phi_j^T F_h(Omega) = a_j + Omega^2 b_j`` (the crank force scales with ``Omega^2``; the
form is checked against the CasADi Function at spread speeds, and the forces are mapped through
it at every speed when it does not hold), the rows ``x``, ``theta_y`` of ``Phi`` and ``K Phi``,
``C Phi`` for the transmitted force and moment, and the static displacement in modal
coordinates ``s = Phi^T M x_s``. Per speed only the driven modal coordinates ``q_j`` are
formed; with ``Phi^T M Phi = I`` and ``Phi^T K Phi = diag(omega_j^2)`` the energies are
diagonal quadratic forms (``x^T M x = sum (s_j + Re q_j)^2``, ``X^H K X = sum omega_j^2
|q_j|^2``). Speeds go through in cache-sized blocks (:data:`CHUNK`); :func:`streamed_sweep`
streams a whole study grid (:func:`speed_grid_chunks`) in bounded memory.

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

from .assembly import inclined_springs, model_for, model_key, parameter_vector, pump_model
from .energy import ENERGY_OUTPUTS
from .errors import ModelError
from .lazy import lazy_module
from .modal import ModalResult
from .progress import progress
from .pump import Pump
from .response import (
    RESONANCE_REL,
    has_spring_damping,
    modal_damping_matrix,
    modal_of,
    response_function,
    spring_damped_response_function,
)

pd = lazy_module("pandas")

SWEEP_COLUMNS = ("variant", "omega_rad_s", "x_amp_m", "thy_amp_rad", *ENERGY_OUTPUTS, "resonance")
NUMERIC_COLUMNS = ("x_amp_m", "thy_amp_rad", *ENERGY_OUTPUTS)
DRIVEN_REL = 1e-9
CHUNK = 8192  # speeds per block: the block's arrays stay in cache (fastest here)


def speed_grid(
    start: float,
    stop: float,
    count: int,
    centres,
    points_per_side: int = 30,
    closest_rel: float = 1e-6,
    farthest_rel: float = 1e-2,
):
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
def force_of_speed(
    n_springs: int,
    harmonics: tuple[int, ...],
    load_harmonics: tuple[int, ...] = (),
    imaginary: bool = False,
) -> ca.Function:
    """``(p, Omega) -> (F_1, F_h)``: the model's force vectors with the speed replaced (their
    imaginary parts, the extra loads' phases, with ``imaginary``)."""
    model = pump_model(n_springs, harmonics, load_harmonics)
    w = ca.SX.sym("Omega")
    p_w = ca.vertcat(model.p[:8], w, model.p[9:])
    outs = [model.F_1_im, model.F_h_im] if imaginary else [model.F_1, model.F_h]
    f = ca.Function("forces", [model.p], [ca.SX(o) for o in outs])
    return ca.Function("forces_at", [model.p, w], f(p_w), ["p", "Omega"], ["F_1", "F_h"])


def driven_modes(modal: ModalResult, forces: np.ndarray, rel: float = DRIVEN_REL) -> np.ndarray:
    """Bool per mode: does any column of ``forces`` (n x k, real or complex: a phased load's
    imaginary part drives as much as its real part) drive it (modal participation)?

    Examples
    --------
    >>> from casadi_model.modal import modal_analysis
    >>> driven_modes(modal_analysis(np.diag([1.0, 4.0]), np.eye(2)), np.array([[1.0], [0.0]]))
    array([ True, False])
    >>> driven_modes(modal_analysis(np.diag([1.0, 4.0]), np.eye(2)), np.array([[1.0], [1j]]))
    array([ True,  True])
    """
    forces = np.asarray(forces)
    forces = forces.astype(complex if np.iscomplexobj(forces) else float)
    gamma = np.abs(modal.shapes.T @ forces.reshape(forces.shape[0], -1))
    return (gamma > rel * gamma.max()).any(axis=1)


def resonance_speeds(modal: ModalResult, driven, harmonics) -> list[tuple[float, int, int]]:
    """``(speed, mode, h)`` with ``h speed = omega_mode`` for each driven mode and harmonic."""
    return sorted(
        (float(modal.omega_rad_s[j] / h), j, h) for h in harmonics for j in np.flatnonzero(driven)
    )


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
        return sorted(
            (float(self.modal.omega_rad_s[j] / h), j, h)
            for h, on in zip(harmonics, self.driven_by_harmonic)
            for j in np.flatnonzero(on)
        )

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


@dataclass(frozen=True)
class ModalConstants:
    """The speed-independent constants of one pump's modal sweep (see :func:`modal_constants`).

    Attributes
    ----------
    harmonics : tuple of int
    zeta : float
        Modal damping ratio.
    omega : (6,) natural frequencies (rad/s)
    modes : tuple of (k,) int arrays, per harmonic (first entry: the first harmonic ``F_1``,
        then one per entry of ``harmonics``): the driven modes with a non-zero modal force
    force_0, force_2 : tuple of (k,) arrays, per harmonic: modal forces
        ``phi_j^T F = force_0 + Omega^2 force_2`` (``None`` when the force is not of that
        form: then it is evaluated by the mapped CasADi Function, :attr:`forces`)
    shapes_dofs : (2, 6) rows x and theta_y of ``Phi``
    k_shapes, c_shapes : (6, 6) ``K Phi`` and ``C Phi`` (transmitted force and moment)
    static : (6,) modal coordinates of the static displacement, ``Phi^T M x_s``
    forces : casadi.Function ``Omega -> (F_1, F_h)`` of this pump
    phi : (6, 6) mass-normalised shapes
    driven : (6,) bool
    modal : ModalResult
    """

    harmonics: tuple
    zeta: float
    omega: np.ndarray
    modes: tuple
    force_0: tuple
    force_2: tuple
    shapes_dofs: np.ndarray
    k_shapes: np.ndarray
    c_shapes: np.ndarray
    static: np.ndarray
    forces: ca.Function
    phi: np.ndarray
    driven: np.ndarray
    modal: ModalResult


def _quadratic_in_speed(forces: ca.Function, n_harmonics: int):
    """``(F_0, F_2)`` with ``F(Omega) = F_0 + Omega^2 F_2`` for every force vector (6, 1 + H),
    checked against the Function at spread speeds (1e-12 of the largest entry); ``None`` when
    the model's force is not of that form."""

    def both(w):
        f1, fh = forces(w)
        return np.hstack([np.asarray(f1), np.asarray(fh).reshape(6, n_harmonics)])

    f0 = both(0.0)
    f2 = both(1.0) - f0
    for w in (0.37, 7.3, 148.4, 471.24, 2.0e3):
        f = both(w)
        scale = max(float(np.abs(f).max()), 1e-300)
        if np.abs(f0 + w**2 * f2 - f).max() > 1e-12 * scale:
            return None
    return f0, f2


def modal_constants(pump: Pump, damping_ratio: float = 0.0) -> ModalConstants:
    """M, K, x_s, the forces (CasADi Functions) and the modes, reduced to what a sweep needs.

    Examples
    --------
    >>> from casadi_model.loader import load_pump
    >>> c = modal_constants(load_pump("studies/pumps/baseline.yaml"))
    >>> [m.tolist() for m in c.modes], c.force_2 is not None
    ([[0, 2, 4], [0, 2, 4]], True)
    """
    harmonics = tuple(pump.excitation.harmonics)
    model = model_for(pump)
    p = parameter_vector(pump)
    M = model.evaluate("mass_matrix", p)
    K = model.evaluate("stiffness_matrix", p)
    x_s = model.evaluate("static_displacement", p).ravel()
    modal = modal_of(pump)
    phi = modal.shapes
    C = modal_damping_matrix(modal, damping_ratio)
    # the model's forces with this pump's numbers folded in: a Function of Omega alone
    w_sym = ca.SX.sym("Omega")
    forces = ca.Function(
        "forces_of_speed", [w_sym], force_of_speed(len(pump.springs), harmonics)(ca.DM(p), w_sym)
    )
    f1_unit, fh_unit = (np.asarray(v) for v in forces(1.0))
    driven = driven_modes(modal, np.hstack([f1_unit, fh_unit]))
    basis = _quadratic_in_speed(forces, len(harmonics))
    columns = 1 + len(harmonics)
    if basis is not None:
        g0, g2 = phi.T @ basis[0], phi.T @ basis[1]
        modes = tuple(
            np.flatnonzero(driven & ((g0[:, k] != 0) | (g2[:, k] != 0))) for k in range(columns)
        )
        force_0 = tuple(g0[m, k] for k, m in enumerate(modes))
        force_2 = tuple(g2[m, k] for k, m in enumerate(modes))
    else:
        modes = tuple(np.flatnonzero(driven) for _ in range(columns))
        force_0 = force_2 = None
    return ModalConstants(
        harmonics,
        float(damping_ratio),
        modal.omega_rad_s,
        modes,
        force_0,
        force_2,
        phi[[0, 4], :],
        K @ phi,
        C @ phi,
        phi.T @ M @ x_s,
        forces,
        phi,
        driven,
        modal,
    )


def _modal_forces(c: ModalConstants, w: np.ndarray, w2: np.ndarray) -> list:
    """Modal forces ``(k, n)`` per harmonic column at speeds ``w``."""
    if c.force_2 is not None:
        return [
            b[:, None] * w2[None, :] if not a.any() else a[:, None] + b[:, None] * w2[None, :]
            for a, b in zip(c.force_0, c.force_2)
        ]
    F1, Fh = _mapped_forces(c.forces, w, len(c.harmonics))
    g = [c.phi.T @ F1] + [c.phi.T @ Fh[:, j, :] for j in range(len(c.harmonics))]
    return [gk[m] for gk, m in zip(g, c.modes)]


def _modal_response(c: ModalConstants, g, modes, w, w2, h):
    """Modal coordinates ``q = g / (omega^2 - (h w)^2 + 2 i zeta omega h w)``, (k, n)."""
    om = c.omega[modes]
    den = (om**2)[:, None] - (h * h) * w2[None, :]
    if c.zeta:
        den = den + (2j * c.zeta * h) * om[:, None] * w[None, :]
    return g / den


def _norm3(rows: np.ndarray) -> np.ndarray:
    """``sqrt(sum |rows|^2)`` over the first axis (3, n)."""
    if np.iscomplexobj(rows):
        rows = rows.real**2 + rows.imag**2
    else:
        rows = rows * rows
    return np.sqrt(rows[0] + rows[1] + rows[2])


def _abs2(q: np.ndarray) -> np.ndarray:
    return q.real**2 + q.imag**2 if np.iscomplexobj(q) else q * q


def _modal_chunk(c: ModalConstants, w: np.ndarray, out: dict | None = None) -> dict:
    """All :data:`NUMERIC_COLUMNS` at speeds ``w`` (n,) from the modal constants: amplitudes
    and transmitted force as small outer products of the modal coordinates, energies as
    diagonal quadratic forms in modal coordinates (``Phi^T M Phi = I``,
    ``Phi^T K Phi = diag(omega^2)``). Written into ``out`` (column -> (n,) array) if given."""
    if out is None:
        out = {k: np.empty_like(w) for k in NUMERIC_COLUMNS}
    w2 = w * w
    g = _modal_forces(c, w, w2)
    om2 = c.omega**2
    m1 = c.modes[0]
    q1 = _modal_response(c, g[0], m1, w, w2, 1)
    X = c.shapes_dofs[:, m1] @ q1
    np.abs(X[0], out=out["x_amp_m"])
    np.abs(X[1], out=out["thy_amp_rad"])
    # x_s + Re X_1 in modal coordinates: the static part of the undriven modes is a constant
    rest = np.ones(c.omega.size, dtype=bool)
    rest[m1] = False
    u = q1.real + c.static[m1][:, None]
    u *= u
    kin, pot = out["paper_kinetic_J"], out["paper_potential_J"]
    np.add(u.sum(axis=0), c.static[rest] @ c.static[rest], out=kin)
    kin *= 0.5 * w2
    np.add(om2[m1] @ u, om2[rest] @ c.static[rest] ** 2, out=pot)
    pot *= 0.5
    np.add(kin, pot, out=out["paper_total_J"])
    ck, cp = out["cycle_mean_kinetic_J"], out["cycle_mean_potential_J"]
    force, moment = out["transmitted_force_N"], out["transmitted_moment_Nm"]
    for a in (ck, cp, force, moment):
        a.fill(0.0)
    for j, h in enumerate(c.harmonics):
        modes = m1 if h == 1 else c.modes[j + 1]
        q = q1 if h == 1 else _modal_response(c, g[j + 1], modes, w, w2, h)
        qq = _abs2(q)
        ck += (0.25 * h * h) * w2 * qq.sum(axis=0)
        cp += 0.25 * (om2[modes] @ qq)
        T = c.k_shapes[:, modes] @ q
        if c.zeta:
            T = T + (1j * h) * w[None, :] * (c.c_shapes[:, modes] @ q)
        force += _norm3(T[0:3])
        moment += _norm3(T[3:6])
    np.add(ck, cp, out=out["cycle_mean_total_J"])
    return out


def _mapped_forces(forces: ca.Function, w: np.ndarray, n_harmonics: int, block: int = 8192):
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
            arg = np.ascontiguousarray(w[s : s + m], dtype=float)
            o1, oh = f1[s : s + m], fh[s * n_harmonics : (s + m) * n_harmonics]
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
            fh[s * n_harmonics :] = oh[: m * n_harmonics]
    return f1.T, fh.reshape(n, n_harmonics, 6).transpose(2, 1, 0)


def _resonant(w, omega, driven, harmonics):
    """Bool (n,): ``h w`` within :data:`RESONANCE_REL` of a driven frequency, any ``h``
    (tested only for the resonances within the block's range of speeds)."""
    hit = np.zeros(w.shape, dtype=bool)
    if not w.size:
        return hit
    lo, hi = float(w.min()), float(w.max())
    for h in harmonics:
        for wn in omega[driven]:
            if (wn - RESONANCE_REL * wn) / h <= hi * (1 + 1e-12) and (
                wn + RESONANCE_REL * wn
            ) / h >= lo * (1 - 1e-12):
                hit |= np.abs(h * w - wn) <= RESONANCE_REL * wn
    return hit


def _chunk_values(c: ModalConstants, w: np.ndarray, out: dict | None = None):
    """``(values, resonance)`` of one chunk of speeds, ``inf`` at undamped resonances
    (``values`` written into ``out`` if given)."""
    with np.errstate(divide="ignore", invalid="ignore"):  # 0/0, inf*0 at resonances: set below
        values = _modal_chunk(c, w, out)
    res1 = _resonant(w, c.omega, c.driven, (1,))
    resh = res1 if c.harmonics == (1,) else _resonant(w, c.omega, c.driven, c.harmonics)
    if c.zeta == 0.0 and resh.any():
        for k in NUMERIC_COLUMNS:
            hit = res1 if (k.startswith("paper") or k.endswith(("amp_m", "amp_rad"))) else resh
            values[k][hit] = np.inf
    return values, res1 | resh


def _blocked_values(
    c: ModalConstants, w: np.ndarray, block: int = CHUNK, values=None, resonance=None
):
    """:func:`_chunk_values` over ``w`` in cache-sized blocks (into ``values``, a dict of
    arrays like ``w``, and ``resonance`` when given)."""
    if w.size <= block and values is None:
        return _chunk_values(c, w)
    if values is None:
        values = {k: np.empty_like(w) for k in NUMERIC_COLUMNS}
        resonance = np.empty(w.shape, dtype=bool)
    for s in range(0, w.size, block):
        _, resonance[s : s + block] = _chunk_values(
            c, w[s : s + block], {k: v[s : s + block] for k, v in values.items()}
        )
    return values, resonance


def sweep_chunks(pump: Pump, speed_chunks, damping_ratio: float = 0.0, variant: str = "pump"):
    """Stream a sweep: one :class:`SweepResult` per chunk of speeds (memory bounded by a chunk).

    Parameters
    ----------
    pump : Pump
    speed_chunks : iterable of array_like
        Chunks of crank speeds (rad/s), e.g. from :func:`speed_grid_chunks`.
    damping_ratio : float
    variant : str

    Yields
    ------
    SweepResult
        The rows of one chunk.

    Examples
    --------
    >>> from casadi_model.loader import load_pump
    >>> pump = load_pump("studies/pumps/baseline.yaml")
    >>> [s.omega_rad_s.size for s in sweep_chunks(pump, [[1.0, 2.0], [3.0]])]
    [2, 1]
    """
    c = modal_constants(pump, damping_ratio)
    modal = c.modal
    for w in speed_chunks:
        w = np.asarray(w, dtype=float).ravel()
        values, resonance = _blocked_values(c, w)
        yield SweepResult(variant, w, values, resonance, modal, c.driven, float(damping_ratio))


def modal_sweep(
    pump: Pump, speeds, damping_ratio: float = 0.0, variant: str = "pump", chunk: int = CHUNK
) -> SweepResult:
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
        Speeds evaluated per vectorised block (cache sized; memory bound).

    Returns
    -------
    SweepResult
    """
    w_all = np.asarray(speeds, dtype=float).ravel()
    if has_spring_damping(pump):
        raise ModelError(
            f"{pump.source}: a sweep solves modal damping only; per-spring "
            "damping (loss_factor, c) needs kind response at each speed"
        )
    if pump.excitation.load_harmonics:
        return loaded_modal_sweep(pump, w_all, damping_ratio, variant, chunk)
    c = modal_constants(pump, damping_ratio)
    values = {k: np.empty_like(w_all) for k in NUMERIC_COLUMNS}
    resonance = np.empty(w_all.shape, dtype=bool)
    step = max(chunk, 32 * CHUNK)
    starts = range(0, w_all.size, step)
    for s in progress(starts, f"sweep {variant}", total=len(starts)):
        e = s + step
        _blocked_values(
            c, w_all[s:e], chunk, {k: v[s:e] for k, v in values.items()}, resonance[s:e]
        )
    return SweepResult(variant, w_all, values, resonance, c.modal, c.driven, float(damping_ratio))


def loaded_modal_sweep(
    pump: Pump, speeds, damping_ratio: float = 0.0, variant: str = "pump", chunk: int = CHUNK
) -> SweepResult:
    """:func:`modal_sweep` of a pump with extra harmonic loads (``excitation.loads``): their
    phases make the forces complex and each harmonic drives its own modes, so the speed-
    independent modal constants of the fast path do not apply; the forces are mapped through
    the model's CasADi Function at every speed (slower; the same modal superposition).

    Parameters
    ----------
    pump : Pump
        With ``excitation.loads``.
    speeds : array_like
        Crank speeds (rad/s).
    damping_ratio : float
        Modal damping ratio of every mode.
    variant : str
        Label of the rows.
    chunk : int
        Speeds per vectorised block.

    Returns
    -------
    SweepResult
        With ``driven_by_harmonic`` (the modes each harmonic drives).
    """
    w_all = np.asarray(speeds, dtype=float).ravel()
    harmonics = tuple(pump.excitation.solved_harmonics)
    loads = pump.excitation.load_harmonics
    model = model_for(pump)
    p = parameter_vector(pump)
    M = model.evaluate("mass_matrix", p)
    K = model.evaluate("stiffness_matrix", p)
    x_s = model.evaluate("static_displacement", p).ravel()
    modal = modal_of(pump)
    C = modal_damping_matrix(modal, damping_ratio)
    forces, forces_im, driven, by_h, first = _loaded_forces(pump, p, harmonics, loads, modal)
    keep = driven.astype(float)
    values = {k: np.empty_like(w_all) for k in NUMERIC_COLUMNS}
    starts = range(0, w_all.size, chunk)
    for s in progress(starts, f"sweep {variant}", total=len(starts)):
        w = w_all[s : s + chunk]
        F1, Fh = _mapped_forces(forces, w, len(harmonics))
        F1i, Fhi = _mapped_forces(forces_im, w, len(harmonics))  # the loads' phases
        with np.errstate(invalid="ignore"):  # inf * 0 at undamped resonances: set below
            out = _loaded_modal_chunk(
                w,
                F1 + 1j * F1i,
                Fh + 1j * Fhi,
                harmonics,
                modal.shapes,
                modal.omega_rad_s,
                keep,
                damping_ratio,
                M,
                K,
                C,
                x_s,
            )
        for k in NUMERIC_COLUMNS:
            values[k][s : s + chunk] = out[k]
    res1 = _resonant(w_all, modal.omega_rad_s, first, (1,))
    resh = np.zeros(w_all.shape, dtype=bool)
    for h, on in zip(harmonics, by_h):
        resh |= _resonant(w_all, modal.omega_rad_s, on, (h,))
    if damping_ratio == 0.0:
        for k in NUMERIC_COLUMNS:
            first_harmonic = k.startswith("paper") or k.endswith(("amp_m", "amp_rad"))
            values[k][res1 if first_harmonic else resh] = np.inf
    return SweepResult(
        variant, w_all, values, res1 | resh, modal, driven, float(damping_ratio), tuple(by_h)
    )


def _loaded_forces(pump: Pump, p, harmonics, loads, modal: ModalResult):
    """The forces of a loaded pump as Functions of Omega alone (real and imaginary parts:
    the loads' phases), the modes they drive, per harmonic, and by the first harmonic."""
    w_sym = ca.SX.sym("Omega")
    n = len(pump.springs)
    forces = ca.Function(
        "forces_of_speed", [w_sym], force_of_speed(n, harmonics, loads)(ca.DM(p), w_sym)
    )
    forces_im = ca.Function(
        "forces_im_of_speed", [w_sym], force_of_speed(n, harmonics, loads, True)(ca.DM(p), w_sym)
    )
    units = [np.asarray(v) for v in (*forces(1.0), *forces_im(1.0))]
    driven = driven_modes(modal, np.hstack(units))
    # with extra loads the harmonics drive different modes: resonances per harmonic
    by_h = [
        driven_modes(modal, np.hstack([u[:, j : j + 1] for u in units[1::2]]))
        for j in range(len(harmonics))
    ]
    first = driven_modes(modal, np.hstack(units[0::2]))
    return forces, forces_im, driven, by_h, first


def _quadratic(A: np.ndarray, X: np.ndarray) -> np.ndarray:
    """``Re(X^H A X)`` column by column, for real symmetric A (6, 6) and X (6, n)."""
    if np.iscomplexobj(X):
        return np.real(np.sum(X.conj() * (A @ X), axis=0))
    return np.sum(X * (A @ X), axis=0)


def _loaded_modal_chunk(w, F1, Fh, harmonics, phi, omega, keep, zeta, M, K, C, x_s):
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
    out.update(
        {
            "cycle_mean_kinetic_J": ck,
            "cycle_mean_potential_J": cp,
            "cycle_mean_total_J": ck + cp,
            "transmitted_force_N": force,
            "transmitted_moment_Nm": moment,
        }
    )
    return out


def casadi_sweep(pump: Pump, speeds, damping_ratio: float = 0.0) -> dict[str, np.ndarray]:
    """The :data:`NUMERIC_COLUMNS` from the CasADi response Function mapped over ``speeds``
    (the direct solve of the model; slower, used to cross-check :func:`modal_sweep`)."""
    w = np.asarray(speeds, dtype=float).ravel()
    harmonics = tuple(pump.excitation.solved_harmonics)
    C = modal_damping_matrix(modal_of(pump), damping_ratio)
    p = np.tile(parameter_vector(pump)[:, None], (1, w.size))
    p[8, :] = w
    f = (
        spring_damped_response_function(*model_key(pump))
        if pump.excitation.loads
        else response_function(len(pump.springs), harmonics, inclined_springs(pump))
    )
    out = dict(zip(f.name_out(), (np.asarray(v) for v in f.map(w.size)(p, C))))
    H = len(harmonics)
    if 1 in harmonics:
        j = harmonics.index(1)
        X1 = (out["X_re"] + 1j * out["X_im"]).reshape(6, w.size, H)[:, :, j]
    else:  # first harmonic not listed: x/theta_y amplitudes from its own model
        return {
            **casadi_sweep(pump.with_excitation(harmonics=(1,)), w, damping_ratio),
            **{k: out[k].ravel() for k in ENERGY_OUTPUTS if not k.startswith("paper")},
        }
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
    return [
        (v["name"], apply_variant(study.pump, v, study.source, f"variants[{i}]"))
        for i, v in enumerate(variants)
    ]


def _uniform(start: float, stop: float, count: int, i0: int, i1: int) -> np.ndarray:
    """Entries ``i0:i1`` of ``numpy.linspace(start, stop, count)``, bit for bit."""
    if count == 1:
        return np.full(i1 - i0, float(start))
    step = (stop - start) / (count - 1)
    y = np.arange(i0, i1, dtype=float)
    y = y * step if step != 0 else y / (count - 1) * (stop - start)
    y += start
    if i1 == count and i1 > i0:
        y[-1] = stop
    return y


def refinement_points(
    start, stop, centres, points_per_side=30, closest_rel=1e-6, farthest_rel=1e-2
) -> np.ndarray:
    """The refinement speeds of :func:`speed_grid` (centres included), sorted, in range."""
    centres = np.asarray([c for c in centres if start <= c <= stop], dtype=float)
    parts = [centres]
    if points_per_side > 0 and centres.size:
        d = np.geomspace(farthest_rel, closest_rel, points_per_side)
        parts += [np.outer(centres, 1 - d).ravel(), np.outer(centres, 1 + d).ravel()]
    r = np.concatenate(parts)
    return np.unique(r[(r >= start) & (r <= stop)])


def speed_grid_chunks(
    start: float,
    stop: float,
    count: int,
    centres,
    points_per_side=30,
    closest_rel=1e-6,
    farthest_rel=1e-2,
    chunk: int = 65_536,
):
    """:func:`speed_grid` in chunks of about ``chunk`` uniform speeds, in bounded memory.

    Yields
    ------
    speeds, is_centre, is_uniform : numpy.ndarray
        Consecutive pieces of ``speed_grid(...)``'s speeds and centre flags, and whether each
        speed is a point of the uniform grid.

    Examples
    --------
    >>> parts = list(speed_grid_chunks(0.0, 10.0, 11, [5.0], points_per_side=2, chunk=4))
    >>> whole, centre = speed_grid(0.0, 10.0, 11, [5.0], points_per_side=2)
    >>> bool(np.array_equal(np.concatenate([p[0] for p in parts]), whole))
    True
    """
    centres_in = np.asarray([c for c in centres if start <= c <= stop], dtype=float)
    extra = refinement_points(start, stop, centres, points_per_side, closest_rel, farthest_rel)
    for i0 in range(0, count, chunk):
        i1 = min(count, i0 + chunk)
        u = _uniform(start, stop, count, i0, i1)
        lo = -np.inf if i0 == 0 else u[0]
        hi = np.inf if i1 == count else _uniform(start, stop, count, i1, i1 + 1)[0]
        r = extra[(extra >= lo) & (extra < hi)]
        w = np.unique(np.concatenate([u, r]))
        w = w[(w >= start) & (w <= stop)]
        yield w, np.isin(w, centres_in), np.isin(w, u)


@dataclass(frozen=True)
class StreamedSweep:
    """One variant's sweep computed chunk by chunk: totals, and the rows to draw.

    Attributes
    ----------
    decimated : SweepResult
        The rows :mod:`casadi_model.decimate` keeps (every row up to its ``LIMIT``): every
        bin's min and max of every column, the global peaks exactly.
    rows, resonance_rows : int
        Of the whole sweep.
    max_on_uniform_grid : dict
        Column -> largest finite value on the uniform grid points.
    frames : callable
        ``frames() -> iterator of DataFrame``: the sweep table again, chunk by chunk.
    """

    decimated: SweepResult
    rows: int
    resonance_rows: int
    max_on_uniform_grid: dict
    frames: object


def streamed_sweep(
    pump: Pump,
    start: float,
    stop: float,
    count: int,
    refinement: dict,
    damping_ratio: float = 0.0,
    variant: str = "pump",
    chunk: int = 65_536,
) -> StreamedSweep:
    """Sweep the uniform grid plus refinement around every driven resonance
    (:func:`speed_grid_chunks`), chunk by chunk: memory is bounded by a chunk and the
    decimated rows, whatever ``count``.

    Examples
    --------
    >>> from casadi_model.loader import load_pump
    >>> s = streamed_sweep(load_pump("studies/pumps/baseline.yaml"), 0.0, 471.24, 2001, {})
    >>> s.rows, s.resonance_rows, s.decimated.omega_rad_s.size
    (2184, 3, 2184)
    """
    from .decimate import Decimator

    loaded = bool(pump.excitation.load_harmonics)
    if loaded:  # extra loads: each harmonic its own driven modes (loaded_modal_sweep)
        probe = loaded_modal_sweep(pump, [float(start)], damping_ratio, variant)
        modal, driven, by_h = probe.modal, probe.driven, probe.driven_by_harmonic
        centres = [s for s, _, _ in probe.resonances(pump.excitation.solved_harmonics)]
    else:
        if has_spring_damping(pump):
            modal_sweep(pump, [], damping_ratio)  # raises the one-line refusal
        c = modal_constants(pump, damping_ratio)
        modal, driven, by_h = c.modal, c.driven, ()
        centres = [s for s, _, _ in resonance_speeds(modal, driven, pump.excitation.harmonics)]
    ref = (
        refinement.get("points_per_side", 30),
        refinement.get("closest_rel", 1e-6),
        refinement.get("farthest_rel", 1e-2),
    )

    def pieces():
        for w, _, uniform in speed_grid_chunks(start, stop, count, centres, *ref, chunk=chunk):
            if loaded:
                yield loaded_modal_sweep(pump, w, damping_ratio, variant), uniform
                continue
            values, resonance = _blocked_values(c, w)
            yield (
                SweepResult(variant, w, values, resonance, modal, driven, float(damping_ratio)),
                uniform,
            )

    decimator = Decimator(start, stop, NUMERIC_COLUMNS)
    rows = resonance_rows = 0
    top = dict.fromkeys(NUMERIC_COLUMNS, -np.inf)
    for part, uniform in pieces():
        rows += part.omega_rad_s.size
        resonance_rows += int(part.resonance.sum())
        for k in NUMERIC_COLUMNS:
            v = part.values[k][uniform]
            v = v[np.isfinite(v)]
            if v.size:
                top[k] = max(top[k], float(v.max()))
        decimator.add(part.omega_rad_s, {**part.values, "resonance": part.resonance})
    x, cols = decimator.result()
    resonance = cols.pop("resonance").astype(bool)
    decimated = SweepResult(variant, x, cols, resonance, modal, driven, float(damping_ratio), by_h)
    return StreamedSweep(
        decimated, rows, resonance_rows, top, lambda: (part.to_frame() for part, _ in pieces())
    )


def crosscheck_sample(
    start: float, stop: float, count: int, centres, refinement: dict, spread: int = 2001
) -> tuple[np.ndarray, np.ndarray]:
    """Speeds that prove the modal path: ``(spread speeds, resonance neighbourhoods)``.

    The spread speeds are ``spread`` points of the uniform grid, evenly spaced in index (the
    whole uniform grid when it has at most ``spread`` points); the neighbourhoods are every
    refinement speed around every resonance (the resonance itself excluded: ``inf`` there).

    Examples
    --------
    >>> a, b = crosscheck_sample(0.0, 10.0, 1_000_001, [5.0], {"points_per_side": 3})
    >>> a.size, b.size, bool(5.0 in b)
    (2001, 6, False)
    """
    idx = np.unique(np.linspace(0, count - 1, min(count, spread)).round().astype(np.int64))
    uniform = _uniform_at(start, stop, count, idx)
    near = refinement_points(
        start,
        stop,
        centres,
        refinement.get("points_per_side", 30),
        refinement.get("closest_rel", 1e-6),
        refinement.get("farthest_rel", 1e-2),
    )
    near = near[~np.isin(near, centres)]
    return uniform, near


def _uniform_at(start, stop, count, idx) -> np.ndarray:
    """``numpy.linspace(start, stop, count)[idx]`` without the whole grid."""
    if count == 1:
        return np.full(idx.size, float(start))
    step = (stop - start) / (count - 1)
    y = idx.astype(float)
    y = y * step if step != 0 else y / (count - 1) * (stop - start)
    y = y + start
    y[idx == count - 1] = stop
    return y


def worst_relative_difference(a: dict, b: dict, speeds, columns=NUMERIC_COLUMNS):
    """``(max |a - b| / |b|, speed, column)`` over finite non-zero entries (``(0, nan, "")``
    when none)."""
    worst, where, column = 0.0, float("nan"), ""
    for k in columns:
        x, y = np.asarray(a[k]), np.asarray(b[k])
        ok = np.flatnonzero(np.isfinite(x) & np.isfinite(y) & (y != 0))
        if ok.size:
            r = np.abs(x[ok] - y[ok]) / np.abs(y[ok])
            i = int(np.argmax(r))
            if r[i] > worst:
                worst, where, column = float(r[i]), float(np.asarray(speeds)[ok[i]]), k
    return worst, where, column
