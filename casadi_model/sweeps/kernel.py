"""The sweep kernel: modal superposition over speeds on constants computed once per pump.

The modal forces ``phi_j^T F_h(Omega) = a_j + Omega^2 b_j`` (the crank force scales with
``Omega^2``; the form is checked against the CasADi Function at spread speeds, and the forces
are mapped through it at every speed when it does not hold), the rows ``x``, ``theta_y`` of
``Phi`` and ``K Phi``, ``C Phi`` for the transmitted force and moment, and the static
displacement in modal coordinates ``s = Phi^T M x_s`` are computed once
(:func:`modal_constants`). Per speed only the driven modal coordinates ``q_j`` are formed; with
``Phi^T M Phi = I`` and ``Phi^T K Phi = diag(omega_j^2)`` the energies are diagonal quadratic
forms (``x^T M x = sum (s_j + Re q_j)^2``, ``X^H K X = sum omega_j^2 |q_j|^2``). Speeds go
through in cache-sized blocks (:data:`~casadi_model.sweeps.forces.CHUNK`). A pump with extra
harmonic loads takes :func:`casadi_model.sweeps.loaded.loaded_modal_sweep`.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..assembly import has_spring_damping, model_for, parameter_vector
from ..modal import ModalResult
from ..progress import progress
from ..pump import Pump
from ..response import modal_damping_matrix, modal_of
from .damped import spring_damped_sweep
from .forces import CHUNK, driven_modes, force_of_speed, mapped_forces, resonant_mask
from .loaded import loaded_modal_sweep
from .result import NUMERIC_COLUMNS, SweepResult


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

    Parameters
    ----------
    pump : Pump
        The pump (no extra loads: :mod:`casadi_model.sweeps.loaded` takes those).
    damping_ratio : float
        Modal damping ratio of every mode.

    Returns
    -------
    ModalConstants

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
    forces = ca.Function("forces_of_speed", [w_sym], force_of_speed(model.key)(ca.DM(p), w_sym))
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
    F1, Fh = mapped_forces(c.forces, w, len(c.harmonics))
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


def _chunk_values(c: ModalConstants, w: np.ndarray, out: dict | None = None):
    """``(values, resonance)`` of one chunk of speeds, ``inf`` at undamped resonances
    (``values`` written into ``out`` if given)."""
    with np.errstate(divide="ignore", invalid="ignore"):  # 0/0, inf*0 at resonances: set below
        values = _modal_chunk(c, w, out)
    res1 = resonant_mask(w, c.omega, c.driven, (1,))
    resh = res1 if c.harmonics == (1,) else resonant_mask(w, c.omega, c.driven, c.harmonics)
    if c.zeta == 0.0 and resh.any():
        for k in NUMERIC_COLUMNS:
            hit = res1 if (k.startswith("paper") or k.endswith(("amp_m", "amp_rad"))) else resh
            values[k][hit] = np.inf
    return values, res1 | resh


def blocked_values(
    c: ModalConstants, w: np.ndarray, block: int = CHUNK, values=None, resonance=None
):
    """:func:`_chunk_values` over ``w`` in cache-sized blocks (into ``values``, a dict of
    arrays like ``w``, and ``resonance`` when given).

    Parameters
    ----------
    c : ModalConstants
        The pump's constants.
    w : numpy.ndarray
        Speeds (rad/s).
    block : int
        Speeds per block.
    values : dict, optional
        Column -> array like ``w`` to write into.
    resonance : numpy.ndarray, optional
        Bool array like ``w`` to write into.

    Returns
    -------
    values : dict
        Column -> array of every :data:`~casadi_model.sweeps.result.NUMERIC_COLUMNS`.
    resonance : numpy.ndarray of bool
        True at resonant speeds.
    """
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
    if pump.excitation.load_harmonics or has_spring_damping(pump):  # no modal constants
        for w in speed_chunks:
            yield modal_sweep(pump, w, damping_ratio, variant)
        return
    c = modal_constants(pump, damping_ratio)
    modal = c.modal
    for w in speed_chunks:
        w = np.asarray(w, dtype=float).ravel()
        values, resonance = blocked_values(c, w)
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
        return spring_damped_sweep(pump, w_all, damping_ratio, variant, chunk)
    if pump.excitation.load_harmonics:
        return loaded_modal_sweep(pump, w_all, damping_ratio, variant, chunk)
    c = modal_constants(pump, damping_ratio)
    values = {k: np.empty_like(w_all) for k in NUMERIC_COLUMNS}
    resonance = np.empty(w_all.shape, dtype=bool)
    step = max(chunk, 32 * CHUNK)
    starts = range(0, w_all.size, step)
    for s in progress(starts, f"sweep {variant}", total=len(starts)):
        e = s + step
        blocked_values(c, w_all[s:e], chunk, {k: v[s:e] for k, v in values.items()}, resonance[s:e])
    return SweepResult(variant, w_all, values, resonance, c.modal, c.driven, float(damping_ratio))
