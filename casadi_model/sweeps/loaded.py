"""The sweep of a pump with extra harmonic loads (``excitation.loads``): their phases make the
forces complex and each harmonic drives its own modes, so the forces are mapped through the
model's CasADi Function at every speed (the same modal superposition as the kernel, slower).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from ..assembly import model_for, model_key, parameter_vector
from ..modal import ModalResult
from ..progress import progress
from ..pump import Pump
from ..response import modal_damping_matrix, modal_of
from .forces import CHUNK, driven_modes, force_of_speed, mapped_forces, resonant_mask
from .result import NUMERIC_COLUMNS, SweepResult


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
    model = model_for(pump)
    p = parameter_vector(pump)
    M = model.evaluate("mass_matrix", p)
    K = model.evaluate("stiffness_matrix", p)
    x_s = model.evaluate("static_displacement", p).ravel()
    modal = modal_of(pump)
    C = modal_damping_matrix(modal, damping_ratio)
    forces, forces_im, driven, by_h, first = loaded_forces(pump, p, harmonics, modal)
    keep = driven.astype(float)
    values = {k: np.empty_like(w_all) for k in NUMERIC_COLUMNS}
    starts = range(0, w_all.size, chunk)
    for s in progress(starts, f"sweep {variant}", total=len(starts)):
        w = w_all[s : s + chunk]
        F1, Fh = mapped_forces(forces, w, len(harmonics))
        F1i, Fhi = mapped_forces(forces_im, w, len(harmonics))  # the loads' phases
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
    res1 = resonant_mask(w_all, modal.omega_rad_s, first, (1,))
    resh = np.zeros(w_all.shape, dtype=bool)
    for h, on in zip(harmonics, by_h):
        resh |= resonant_mask(w_all, modal.omega_rad_s, on, (h,))
    if damping_ratio == 0.0:
        for k in NUMERIC_COLUMNS:
            first_harmonic = k.startswith("paper") or k.endswith(("amp_m", "amp_rad"))
            values[k][res1 if first_harmonic else resh] = np.inf
    return SweepResult(
        variant, w_all, values, res1 | resh, modal, driven, float(damping_ratio), tuple(by_h)
    )


def loaded_forces(pump: Pump, p, harmonics, modal: ModalResult):
    """The forces of a loaded pump as Functions of Omega alone (real and imaginary parts:
    the loads' phases), the modes they drive, per harmonic, and by the first harmonic.

    Parameters
    ----------
    pump : Pump
        A pump with extra loads.
    p : numpy.ndarray
        Its parameter vector.
    harmonics : sequence of int
        The solved harmonics.
    modal : ModalResult
        Its modes.

    Returns
    -------
    tuple
        ``(forces, forces_im, driven, by_harmonic, by_first)``: the two Functions of Omega,
        the modes any force drives, those each harmonic drives, and those the first drives.
    """
    w_sym = ca.SX.sym("Omega")
    key = model_key(pump)
    forces = ca.Function("forces_of_speed", [w_sym], force_of_speed(key)(ca.DM(p), w_sym))
    forces_im = ca.Function(
        "forces_im_of_speed", [w_sym], force_of_speed(key, True)(ca.DM(p), w_sym)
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
