"""Batched modal analysis of a stack of scattered pumps (numpy post-processing).

* generalised eigen-analysis ``K phi = omega^2 M phi`` through the Cholesky factor of M and
  ``numpy.linalg.eigh`` over the (n, 6, 6) stack; mass-normalised shapes ``phi = L^-T y``;
* modes tracked to the nominal pump's (ascending) modes by the mass-weighted MAC: the best
  assignment, exact (the row maxima when they form a permutation, else every permutation);
* the undamped force transmitted to the housing by modal superposition over a band;
* the physical checks of a sample (mass, triangle inequality, K positive definite) and the
  driven and resonance-risk masks. Used by :mod:`casadi_model.tolerance`.
"""

from __future__ import annotations

import itertools

import numpy as np

from .sweeps.forces import DRIVEN_REL

PERMUTATIONS = np.array(list(itertools.permutations(range(6))))


def mass_physical(M: np.ndarray) -> np.ndarray:
    """Bool (n,): mass > 0, inertia tensor positive definite, principal moments a triangle.

    >>> M = np.eye(6)[None].repeat(2, axis=0)
    >>> M[1, 3, 3] = 3.0  # Ixx > Iyy + Izz
    >>> mass_physical(M).tolist()
    [True, False]

    Parameters
    ----------
    M : numpy.ndarray
        Mass matrices (n, 6, 6).

    Returns
    -------
    numpy.ndarray of bool
    """
    lam_i = np.linalg.eigvalsh(M[:, 3:, 3:])
    triangle = lam_i[:, 2] <= (lam_i[:, 0] + lam_i[:, 1]) * (1 + 1e-12)
    return (M[:, 0, 0] > 0) & (lam_i[:, 0] > 0) & triangle


def stiffness_held(lam: np.ndarray) -> np.ndarray:
    """Bool (n,): every generalised eigenvalue ``omega^2`` of (K, M) positive and finite (K
    positive definite, given M positive definite).

    Parameters
    ----------
    lam : numpy.ndarray
        Generalised eigenvalues omega^2 (n, 6).

    Returns
    -------
    numpy.ndarray of bool
    """
    finite = np.isfinite(lam).all(axis=1)
    return finite & (lam[:, 0] > 1e-12 * np.abs(lam).max(axis=1))


def batched_modes(M: np.ndarray, K: np.ndarray):
    """``(omega^2 (n, 6) ascending, phi (n, 6, 6) mass-normalised columns)`` of each pair.

    Parameters
    ----------
    M, K : numpy.ndarray
        Mass and stiffness matrices (n, 6, 6).

    Returns
    -------
    lam : numpy.ndarray
        omega^2 (n, 6), ascending.
    phi : numpy.ndarray
        Mass-normalised shapes (n, 6, 6), columns the modes.

    Examples
    --------
    >>> lam, phi = batched_modes(np.eye(6)[None], np.diag([1.0, 4, 9, 16, 25, 36])[None])
    >>> np.sqrt(lam).round(12).tolist()
    [[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]]
    """
    L = np.linalg.cholesky(M)
    Linv = np.linalg.inv(L)
    A = Linv @ K @ np.swapaxes(Linv, 1, 2)
    lam, Y = np.linalg.eigh(0.5 * (A + np.swapaxes(A, 1, 2)))
    return lam, np.swapaxes(Linv, 1, 2) @ Y


def track_to_reference(
    phi: np.ndarray, reference_shapes: np.ndarray, reference_mass: np.ndarray
) -> np.ndarray:
    """``order`` (n, 6): ``order[s, k]`` is sample s's mode matching reference mode k.

    The assignment maximising the summed mass-weighted MAC (weighted with ``reference_mass``).

    Parameters
    ----------
    phi : numpy.ndarray
        The samples' shapes (n, 6, 6).
    reference_shapes : numpy.ndarray
        The nominal shapes (6, 6).
    reference_mass : numpy.ndarray
        The nominal mass matrix (6, 6).

    Returns
    -------
    numpy.ndarray
        ``order`` (n, 6) of int.
    """
    wa = reference_shapes.T @ reference_mass  # (6, 6)
    num = (wa[None] @ phi) ** 2
    den = (
        np.einsum("ij,ij->j", reference_shapes, reference_mass @ reference_shapes)[None, :, None]
        * np.einsum("nij,nij->nj", phi, reference_mass[None] @ phi)[:, None, :]
    )
    score = num / den
    order = score.argmax(axis=2)
    clash = ~(np.sort(order, axis=1) == np.arange(6)).all(axis=1)
    if clash.any():
        s = score[clash]
        totals = s[:, np.arange(6)[None, :], PERMUTATIONS].sum(axis=2)  # (k, 720)
        order[clash] = PERMUTATIONS[totals.argmax(axis=1)]
    return order


def transmitted_over_band(phi, omega, K, forces_h, speeds, harmonics) -> np.ndarray:
    """Transmitted force amplitude (n, S): ``sum_h |(K X_h)[0:3]|`` by modal superposition.

    ``forces_h`` is (m, S, 6, H) with m 1 (shared) or n.

    Parameters
    ----------
    phi : numpy.ndarray
        Shapes (n, 6, 6).
    omega : numpy.ndarray
        Natural frequencies (n, 6), rad/s.
    K : numpy.ndarray
        Stiffness matrices (n, 6, 6).
    forces_h : numpy.ndarray
        Forces (m, S, 6, H).
    speeds : numpy.ndarray
        The band's speeds (S,), rad/s.
    harmonics : sequence of int
        The harmonics h.

    Returns
    -------
    numpy.ndarray
        (n, S) transmitted force (N).
    """
    B = np.swapaxes(phi, 1, 2) @ K[:, :, 0:3]  # (n, 6, 3): phi^T K restricted to force rows
    total = np.zeros((phi.shape[0], speeds.size))
    for j, h in enumerate(harmonics):
        gamma = forces_h[:, :, :, j] @ phi  # (n, S, 6) modal forces
        with np.errstate(divide="ignore", invalid="ignore"):
            q = gamma / (omega[:, None, :] ** 2 - (h * speeds)[None, :, None] ** 2)
        total += np.linalg.norm(q @ B, axis=2)
    return total


def driven_mask(phi: np.ndarray, unit_forces: np.ndarray) -> np.ndarray:
    """Bool (n, 6): modes with participation above DRIVEN_REL of the largest (per sample).

    Parameters
    ----------
    phi : numpy.ndarray
        Shapes (n, 6, 6).
    unit_forces : numpy.ndarray
        Force vectors as columns (6, c), or per sample (n, 6, c).

    Returns
    -------
    numpy.ndarray of bool
        (n, 6).
    """
    gamma = np.abs(np.swapaxes(phi, 1, 2) @ unit_forces)  # (n, 6, c)
    return (gamma > DRIVEN_REL * gamma.max(axis=(1, 2), keepdims=True)).any(axis=2)


def risk_mask(omega, driven, band, harmonics, margin) -> np.ndarray:
    """Bool (n,): a driven mode within ``margin`` of ``h Omega`` for Omega in [lo, hi].

    Parameters
    ----------
    omega : numpy.ndarray
        Natural frequencies (n, 6), rad/s.
    driven : numpy.ndarray of bool
        Driven modes (n, 6).
    band : tuple of float
        ``(lo, hi)`` of the band (rad/s).
    harmonics : sequence of int
        The harmonics h.
    margin : float
        Relative margin.

    Returns
    -------
    numpy.ndarray of bool
        (n,).
    """
    lo, hi = band
    hit = np.zeros(omega.shape, dtype=bool)
    for h in harmonics:
        hit |= (omega >= h * lo * (1 - margin)) & (omega <= h * hi * (1 + margin))
    return (hit & driven).any(axis=1)
