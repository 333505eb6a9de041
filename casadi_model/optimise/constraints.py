"""The constraints of the NLP, one function per constraint, each returning a :class:`Block`.

* **Resonance avoidance** (:class:`ResonanceConstraint`): every natural frequency below
  ``omega_c`` (``side: below``) or above it (``side: above``) is ``c M - K`` (or ``K - c M``)
  positive definite with ``c = omega_c^2``. No eigenvalue enters the NLP: with
  ``W = diag(1 / sqrt(c M_ii))`` the dimensionless matrix ``A = W (c M - K) W`` is required to
  satisfy ``A - eps I = L diag(D) L^T`` with ``L`` unit lower-triangular (15 free variables)
  and pivots ``D >= 0`` (6 bounded variables), i.e. ``lambda_min(A) >= eps``: 21 polynomial
  equalities, a Cholesky (LDL^T) factor with slack. Unlike ``A = L L^T + eps I``, whose
  Jacobian loses rank when a pivot reaches zero, this form keeps full rank on the boundary (an
  active pivot is a simple bound). The result is checked afterwards by a full eigen-analysis.
* **Static sag limit** (:class:`SagConstraint`): ``-z_static / sag_max <= 1``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np


@dataclass(frozen=True)
class ResonanceConstraint:
    """All natural frequencies below (``side="below"``) or above ``omega_rad_s``.

    ``eps`` is the required smallest eigenvalue of the dimensionless matrix
    ``W (c M - K) W`` (about ``1 - omega_j^2 / omega_c^2`` for a decoupled mode).

    Examples
    --------
    >>> ResonanceConstraint(140.0).side
    'below'
    """

    omega_rad_s: float
    side: str = "below"
    eps: float = 1e-4


@dataclass(frozen=True)
class SagConstraint:
    """Static z sag under gravity at most ``max_sag_m`` (m).

    Examples
    --------
    >>> SagConstraint(5e-4).max_sag_m
    0.0005
    """

    max_sag_m: float


@dataclass
class Block:
    """A part of the NLP: extra variables ``w`` with bounds, constraints ``g`` with bounds."""

    w: list = field(default_factory=list)
    lbw: list = field(default_factory=list)
    ubw: list = field(default_factory=list)
    g: list = field(default_factory=list)
    lbg: list = field(default_factory=list)
    ubg: list = field(default_factory=list)
    kinds: list = field(default_factory=list)


def resonance_matrix(K, M, resonance: ResonanceConstraint):
    """``A = W (c M - K) W`` (``side="below"``; ``K - c M`` above), ``W = diag(1/sqrt(c M_ii))``.

    Parameters
    ----------
    K, M : casadi.MX or casadi.SX
        Stiffness and mass matrices (6 x 6).
    resonance : ResonanceConstraint
        Band, margin and side.

    Returns
    -------
    casadi.MX or casadi.SX
        A (6 x 6): positive definite exactly when every natural frequency is on the chosen side
        of the band with its margin.
    """
    c = float(resonance.omega_rad_s) ** 2
    Wd = 1.0 / ca.sqrt(c * ca.diag(M))
    A = c * M - K if resonance.side == "below" else K - c * M
    return (Wd @ Wd.T) * A


def resonance_block(A, resonance: ResonanceConstraint) -> Block:
    """``A - eps I = L diag(D) L^T``: 15 entries of ``L``, 6 pivots ``D >= 0``, 21 equalities.

    Parameters
    ----------
    A : casadi.MX
        :func:`resonance_matrix` of the design.
    resonance : ResonanceConstraint
        Its ``eps`` is the margin of positive definiteness.

    Returns
    -------
    Block
        The NLP variables ``L``, ``D`` with their bounds and the 21 equalities.
    """
    Lv = ca.MX.sym("L", 15)  # strictly lower part of a unit lower-triangular L
    Dv = ca.MX.sym("D", 6)  # pivots, bounded below by 0: A - eps I = L diag(D) L^T
    Lm = ca.MX.eye(6) + ca.MX(strict_lower(6), Lv)
    R = A - resonance.eps * ca.MX.eye(6) - ca.mtimes([Lm, ca.diag(Dv), Lm.T])
    return Block(
        w=[Lv, Dv],
        lbw=[-np.inf] * 15 + [0.0] * 6,
        ubw=[np.inf] * 21,
        g=[ca.vertcat(*[R[i, j] for j in range(6) for i in range(j, 6)])],
        lbg=[0.0] * 21,
        ubg=[0.0] * 21,
        kinds=[f"ldl[{k}]" for k in range(21)],
    )


def resonance_start(A: np.ndarray, eps: float) -> list:
    """A starting ``[L entries, D]`` for :func:`resonance_block` at the numeric ``A``.

    ``A - eps I`` made positive definite (eigenvalues clipped at 1e-3), then factored.

    Parameters
    ----------
    A : numpy.ndarray
        :func:`resonance_matrix` at the start (6 x 6).
    eps : float
        The margin of positive definiteness.

    Returns
    -------
    list of numpy.ndarray
        ``[L entries (15), D (6)]``.

    Examples
    --------
    >>> L, D = resonance_start(np.diag([2.0, 3.0, 1.0, 1.0, 1.0, 1.0]), 0.0)
    >>> L.tolist() == [0.0] * 15, D.round(6).tolist()[:2]
    (True, [2.0, 3.0])
    """
    A = np.asarray(A) - eps * np.eye(6)
    lam, vec = np.linalg.eigh(0.5 * (A + A.T))
    C = np.linalg.cholesky((vec * np.maximum(lam, 1e-3)) @ vec.T)
    d = np.diag(C)
    return [strict_lower_entries(C / d), d**2]


def sag_block(sag_m, sag: SagConstraint) -> Block:
    """``sag / sag_max <= 1``: one inequality, no extra variables.

    Parameters
    ----------
    sag_m : casadi.MX
        The design's static z sag (m).
    sag : SagConstraint
        The limit.

    Returns
    -------
    Block
    """
    return Block(g=[sag_m / sag.max_sag_m], lbg=[-np.inf], ubg=[1.0], kinds=["sag"])


def strict_lower(n: int) -> ca.Sparsity:
    """Sparsity of the strictly lower triangle of an n x n matrix.

    Parameters
    ----------
    n : int
        Size of the matrix.

    Returns
    -------
    casadi.Sparsity

    Examples
    --------
    >>> strict_lower(3).nnz()
    3
    """
    rows = [i for j in range(n) for i in range(j + 1, n)]
    cols = [j for j in range(n) for i in range(j + 1, n)]
    return ca.Sparsity.triplet(n, n, rows, cols)


def strict_lower_entries(L: np.ndarray) -> np.ndarray:
    """Strictly-lower entries in CasADi's column-major nonzero order (as :func:`strict_lower`).

    Parameters
    ----------
    L : numpy.ndarray
        A square matrix.

    Returns
    -------
    numpy.ndarray

    Examples
    --------
    >>> strict_lower_entries(np.arange(9.0).reshape(3, 3)).tolist()
    [3.0, 6.0, 7.0]
    """
    return np.concatenate([L[j + 1 :, j] for j in range(L.shape[0])])
