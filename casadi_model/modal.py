"""Modal analysis: natural frequencies, mode shapes in two normalisations, kinetic-energy
distribution, MAC, and the mapping of our modes onto the paper's f1..f6 order.

* Mass-normalised shapes ``Phi`` solve ``K phi = omega^2 M phi`` with ``Phi^T M Phi = I``
  (scipy's symmetric-definite generalised eigensolver on M and K evaluated from the model).
* The paper's normalisation (Eqs. 15-16, FINDINGS.md section 4): unit 2-norm eigenvectors of
  ``inv(M) K``, i.e. each column of ``Phi`` scaled to unit Euclidean length.
* Kinetic-energy distribution of mode j over DOF i: ``phi_ij (M phi_j)_i / (phi_j^T M phi_j)``
  in %, each row summing to 100 (entries can be slightly negative where products of inertia
  couple DOF).
* MAC between shapes a and b: ``|a^T W b|^2 / ((a^T W a)(b^T W b))``. Mode tracking uses the
  mass-weighted MAC (``W = M``): the plain MAC (``W = I``) adds metres to radians and is
  dominated by the rotations (about 5 rad per m^-1 here), so it cannot tell the x-theta_y modes
  apart across Table 2's conditions; the mass-weighted one can (MAC > 0.94 for f1..f4).
* Paper order: f1..f3 are the x-z-theta_y modes, f4..f6 the y-theta_x-theta_z modes; at the
  baseline, within each block, the assignment to the printed frequencies is the one nearest in
  frequency; for another pump, modes are tracked to the baseline's by MAC.

Examples
--------
>>> import numpy as np
>>> res = eigenmodes(np.diag([4.0, 1.0]), np.eye(2))
>>> res.omega_rad_s.round(6).tolist()
[1.0, 2.0]
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from .assembly import DOF
from .lazy import lazy_module

linalg = lazy_module("scipy.linalg")
pd = lazy_module("pandas")

BLOCK_XZTHY = (0, 2, 4)
BLOCK_YTHXTHZ = (1, 3, 5)


@dataclass(frozen=True)
class ModalResult:
    """Natural frequencies and mode shapes of one pump.

    Attributes
    ----------
    omega_rad_s : (n,) ascending natural frequencies (rad/s)
    shapes : (6, n) mass-normalised mode shapes, column j for mode j (Phi^T M Phi = I)
    paper_shapes : (6, n) unit 2-norm shapes (the paper's Eqs. 15-16 normalisation)
    energy_share_pct : (n, 6) kinetic-energy share of each DOF in each mode (rows sum to 100)
    mass_matrix : (6, 6) the M the modes are normalised with (used for mass-weighted MAC)
    stiffness_matrix : (6, 6) the K the modes solve (N/m, N/rad, N m/rad as in Eq. 8)

    Examples
    --------
    >>> r = eigenmodes(np.diag([4.0, 9.0]), np.eye(2))
    >>> r.omega_rad_s.tolist(), r.shapes.shape, r.stiffness_matrix.diagonal().tolist()
    ([2.0, 3.0], (2, 2), [4.0, 9.0])
    """

    omega_rad_s: np.ndarray
    shapes: np.ndarray
    paper_shapes: np.ndarray
    energy_share_pct: np.ndarray
    mass_matrix: np.ndarray
    stiffness_matrix: np.ndarray

    @property
    def f_Hz(self) -> np.ndarray:
        return self.omega_rad_s / (2 * np.pi)

    @property
    def dominant_dof(self) -> list[str]:
        """Label of the DOF with the largest kinetic-energy share, per mode."""
        return [DOF[i] for i in np.argmax(self.energy_share_pct, axis=1)]

    def block_of(self, mode: int) -> str:
        """``"xz_thy"`` or ``"y_thx_thz"``: the decoupled block a mode lives in.

        Parameters
        ----------
        mode : int
            The mode's index (from 0).

        Returns
        -------
        str
        """
        share = self.energy_share_pct[mode]
        return "xz_thy" if share[list(BLOCK_XZTHY)].sum() >= 50.0 else "y_thx_thz"

    def to_frame(self) -> pd.DataFrame:
        """One row per mode: ``mode, omega_rad_s, f_Hz, dominant_dof``, shapes, shares.

        Returns
        -------
        pandas.DataFrame
        """
        rows = {
            "mode": np.arange(1, self.omega_rad_s.size + 1),
            "omega_rad_s": self.omega_rad_s,
            "f_Hz": self.f_Hz,
            "dominant_dof": self.dominant_dof,
        }
        for i, d in enumerate(DOF):
            rows[f"phi_{d}"] = self.shapes[i]
        for i, d in enumerate(DOF):
            rows[f"ke_share_{d}_pct"] = self.energy_share_pct[:, i]
        return pd.DataFrame(rows)


def eigenmodes(K, M) -> ModalResult:
    """Natural frequencies and modes of ``M x'' + K x = 0`` for given matrices.

    The modes of a *pump* are :func:`casadi_model.modal_analysis` (M and K from the model's
    CasADi Functions, then this solve).

    Parameters
    ----------
    K, M : (n, n) array_like
        Symmetric stiffness (positive semi-definite) and mass (positive definite) matrices.

    Returns
    -------
    ModalResult

    Examples
    --------
    >>> r = eigenmodes([[2.0, -1.0], [-1.0, 2.0]], [[1.0, 0.0], [0.0, 1.0]])
    >>> r.omega_rad_s.round(6).tolist(), r.energy_share_pct.sum(axis=1).round(9).tolist()
    ([1.0, 1.732051], [100.0, 100.0])
    """
    K = np.asarray(K, dtype=float)
    M = np.asarray(M, dtype=float)
    lam, phi = linalg.eigh(0.5 * (K + K.T), 0.5 * (M + M.T))
    lam = np.where(np.abs(lam) < 1e-12 * max(1.0, np.abs(lam).max()), 0.0, lam)
    omega = np.sqrt(np.clip(lam, 0.0, None))
    # deterministic sign: largest-magnitude entry of each shape positive
    signs = np.sign(phi[np.argmax(np.abs(phi), axis=0), np.arange(phi.shape[1])])
    phi = phi * np.where(signs == 0, 1.0, signs)
    paper = phi / np.linalg.norm(phi, axis=0)
    mphi = M @ phi
    share = (phi * mphi).T / np.einsum("ij,ij->j", phi, mphi)[:, None] * 100.0
    return ModalResult(omega, phi, paper, share, M, K)


def mac(a, b, weight=None) -> np.ndarray:
    """Modal Assurance Criterion matrix between the columns of ``a`` and of ``b``.

    Parameters
    ----------
    a, b : (n, ka), (n, kb) array_like
        Mode shapes as columns.
    weight : (n, n) array_like, optional
        Weighting matrix (the mass matrix for the mass-weighted MAC); identity if omitted.

    Returns
    -------
    numpy.ndarray
        ``(ka, kb)``: MAC of column i of ``a`` with column j of ``b``, in [0, 1].

    Examples
    --------
    >>> mac(np.eye(2), np.array([[1.0, 1.0], [0.0, 1.0]])).round(3).tolist()
    [[1.0, 0.5], [0.0, 0.5]]
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    w = np.eye(a.shape[0]) if weight is None else np.asarray(weight, dtype=float)
    num = np.abs(a.T @ w @ b) ** 2
    den = np.outer(np.einsum("ij,ij->j", a, w @ a), np.einsum("ij,ij->j", b, w @ b))
    return num / den


def _best_assignment(score: np.ndarray) -> tuple[int, ...]:
    """Permutation ``perm`` maximising ``sum score[i, perm[i]]`` (brute force, n <= 6)."""
    n = score.shape[0]
    best, best_perm = -np.inf, None
    for perm in itertools.permutations(range(score.shape[1]), n):
        total = score[np.arange(n), perm].sum()
        if total > best + 1e-12:
            best, best_perm = total, perm
    return tuple(best_perm)


def paper_order_baseline(result: ModalResult, paper_rad_s) -> list[int]:
    """Our mode index for each of the paper's f1..f6 at the baseline.

    f1..f3 are matched among our x-z-theta_y modes, f4..f6 among our y-theta_x-theta_z modes,
    each by the assignment of least total frequency distance.

    Parameters
    ----------
    result : ModalResult
    paper_rad_s : sequence of 6 floats
        The paper's f1..f6 (rad/s).

    Returns
    -------
    list of int
        ``order[n]``: our mode index (from 0) of the paper's f(n+1).
    """
    paper = np.asarray(paper_rad_s, dtype=float)
    order = [None] * 6
    for labels, block in (((0, 1, 2), "xz_thy"), ((3, 4, 5), "y_thx_thz")):
        ours = [j for j in range(result.omega_rad_s.size) if result.block_of(j) == block]
        if len(ours) != 3:
            raise ValueError(f"expected 3 modes in block {block}, found {len(ours)}")
        score = -np.abs(paper[list(labels)][:, None] - result.omega_rad_s[ours][None, :])
        perm = _best_assignment(score)
        for lab, k in zip(labels, perm):
            order[lab] = ours[k]
    return order


def track_modes(reference: ModalResult, other: ModalResult) -> tuple[list[int], np.ndarray]:
    """For each reference mode, the mode of ``other`` with the same shape (mass-weighted MAC
    assignment, weighted with the reference's mass matrix).

    Parameters
    ----------
    reference : ModalResult
        The modes to follow (e.g. the baseline pump's).
    other : ModalResult
        The modes of a changed pump.

    Returns
    -------
    order : list of int
        ``order[i]`` is the index in ``other`` of reference mode ``i``.
    mac_values : numpy.ndarray
        MAC of each matched pair.
    """
    score = mac(reference.shapes, other.shapes, reference.mass_matrix)
    perm = _best_assignment(score)
    return list(perm), score[np.arange(score.shape[0]), perm]


def paper_order(
    result: ModalResult, baseline: ModalResult, baseline_order
) -> tuple[list[int], np.ndarray]:
    """Map a (possibly modified) pump's modes onto the paper's f1..f6 via MAC to the baseline.

    Parameters
    ----------
    result : ModalResult
        Modes of the pump to label.
    baseline : ModalResult
        Modes of the baseline pump.
    baseline_order : sequence of int
        :func:`paper_order_baseline` of the baseline.

    Returns
    -------
    order : list of int
        Index in ``result`` of the paper's f1..f6.
    mac_values : numpy.ndarray
        MAC between each labelled mode and its baseline counterpart.
    """
    tracked, values = track_modes(baseline, result)
    order = [tracked[j] for j in baseline_order]
    return order, values[list(baseline_order)]


RPM_PER_RAD_S = 60.0 / (2.0 * np.pi)


def rpm_of(omega_rad_s):
    """A speed or frequency in rpm (revolutions per minute) from rad/s: ``omega * 60 / (2 pi)``.

    The one conversion the package uses (tables' ``_rpm`` columns, the rpm axes of figures).

    Parameters
    ----------
    omega_rad_s : float or array_like
        Angular speed (rad/s).

    Returns
    -------
    float or numpy.ndarray
        The same speed in rpm.

    Examples
    --------
    >>> round(float(rpm_of(148.44)), 2)
    1417.49
    """
    return np.asarray(omega_rad_s, dtype=float) * RPM_PER_RAD_S


def rad_s_of(rpm):
    """The inverse of :func:`rpm_of`: rad/s from rpm.

    Parameters
    ----------
    rpm : float or array_like
        Speed in revolutions per minute.

    Returns
    -------
    float or numpy.ndarray
        The same speed in rad/s.

    Examples
    --------
    >>> round(float(rad_s_of(rpm_of(361.0))), 9)
    361.0
    """
    return np.asarray(rpm, dtype=float) / RPM_PER_RAD_S


def mode_labels(modal: ModalResult) -> list[str]:
    """``"mode 1 (z)"``-style labels, by ascending frequency and dominant DOF.

    Parameters
    ----------
    modal : ModalResult
        The modes to label.

    Returns
    -------
    list of str
        One label per mode, in the order of ``modal.omega_rad_s``.

    Examples
    --------
    >>> mode_labels(eigenmodes(np.diag([4.0, 1.0, 9.0, 16.0, 25.0, 36.0]), np.eye(6)))[:2]
    ['mode 1 (y)', 'mode 2 (x)']
    """
    return [f"mode {j + 1} ({d})" for j, d in enumerate(modal.dominant_dof)]
