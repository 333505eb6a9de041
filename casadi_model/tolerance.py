"""Evaluation of a chunk of scattered pumps: batched modal analysis and responses.

The physics comes from the model's CasADi Functions, mapped over the chunk's parameter
columns: M(p), K(p), the static sag ``K^-1 F_g`` and the two energies at the pump's speed
(:func:`point_function`, built from :mod:`casadi_model.assembly` and
:func:`casadi_model.energy.energy_function`), and the force vectors at the band's speeds
(:func:`casadi_model.sweeps.force_of_speed`). numpy post-processes the batch:

* generalised eigen-analysis ``K phi = omega^2 M phi`` through the Cholesky factor of M and
  ``numpy.linalg.eigh`` over the (n, 6, 6) stack; mass-normalised shapes ``phi = L^-T y``;
* modes tracked to the nominal pump's (ascending) modes by the mass-weighted MAC (weighted with
  the nominal M, as :func:`casadi_model.modal.track_modes`): the best assignment, exact (the row
  maxima when they form a permutation, else every permutation);
* the undamped force transmitted to the housing, ``|K X_h|`` of its force part summed over
  harmonics (as ``transmitted_force_N`` of :mod:`casadi_model.energy`), by modal superposition
  ``X_h = phi (omega^2 - (h Omega)^2)^-1 phi^T F_h`` at each speed of the band;
* resonance risk: a driven mode (modal participation of the unit-speed forces above
  :data:`casadi_model.sweeps.DRIVEN_REL` of the largest, as :func:`casadi_model.sweeps.driven_modes`)
  with ``|omega_j - h Omega| <= margin h Omega`` for some Omega in the band and harmonic h.

A sample with a mass matrix that is not positive definite, principal moments that break the
triangle inequality, or a stiffness matrix that is not positive definite is unphysical: its
outputs are NaN and ``physical`` is false; it is kept and counted.

:func:`evaluate_parameters` is the reusable core (a robust objective can call it on its own
sample set); :func:`evaluate_chunk` adds the chunk's sampling (:class:`TolerancePlan`).
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .assembly import N_TAIL, ModelKey, model_for, tail_start
from .energy import ENERGY_OUTPUTS, energy_function
from .lazy import lazy_module
from .sampling import ScatterSpec, saltelli_rows, unit_samples
from .sweeps.forces import DRIVEN_REL, force_of_speed

pd = lazy_module("pandas")

OMEGA_COLUMNS = tuple(f"omega{k}_rad_s" for k in range(1, 7))
OUTPUT_COLUMNS = OMEGA_COLUMNS + (
    "sag_m",
    "transmitted_force_worst_N",
    "transmitted_force_mean_N",
    "paper_total_J",
    "cycle_mean_total_J",
)
FLAG_COLUMNS = ("resonance_risk", "physical")
#: entries of p that change the force vectors at a given speed (m_r, R, L, b)
EXCITATION_SLICE = slice(9, 13)
PERMUTATIONS = np.array(list(itertools.permutations(range(6))))


@functools.lru_cache(maxsize=16)
def point_function(key: ModelKey) -> ca.Function:
    """``p -> (M, K, x_static, paper_total_J, cycle_mean_total_J)`` composed of the Functions of
    the model of ``key`` (:func:`~casadi_model.assembly.model_key`; no new physics: a
    composition of ``mass_matrix``, ``stiffness_matrix``, ``static_displacement`` and
    ``energies``).

    Parameters
    ----------
    key : ModelKey
        The model's key.

    Returns
    -------
    casadi.Function
        Cached per key.
    """
    model = model_for(key)
    p = model.p
    energies = dict(zip(ENERGY_OUTPUTS, energy_function(key)(p)))
    outs = [
        model.function("mass_matrix")(p),
        model.function("stiffness_matrix")(p),
        model.function("static_displacement")(p),
        energies["paper_total_J"],
        energies["cycle_mean_total_J"],
    ]
    outs = [ca.densify(o) for o in outs]  # dense, so the zero-copy buffers are plain arrays
    return ca.Function(
        "tolerance_point",
        [p],
        outs,
        ["p"],
        ["M", "K", "x_static", "paper_total_J", "cycle_mean_total_J"],
    )


@functools.lru_cache(maxsize=16)
def band_force_function(key: ModelKey) -> ca.Function:
    """``(p, Omega) -> transmitted_force_N`` of a complex model (phased loads, spring damping):
    the model's ``energies`` Function with the speed entry replaced.

    Parameters
    ----------
    key : ModelKey
        The model's key.

    Returns
    -------
    casadi.Function
        Cached per key.
    """
    model = model_for(key)
    w = ca.SX.sym("Omega")
    p_w = ca.vertcat(model.p[:8], w, model.p[9:])
    force = energy_function(key)(p_w)[ENERGY_OUTPUTS.index("transmitted_force_N")]
    return ca.Function("band_force", [model.p, w], [force], ["p", "Omega"], ["force_N"])


@functools.lru_cache(maxsize=32)
def _mapped(kind: str, key: ModelKey, n: int) -> ca.Function:
    """The ``point`` (:func:`point_function`), ``forces`` (real parts), ``forces_im``
    (imaginary parts) or ``band`` (:func:`band_force_function`) Function mapped over ``n``."""
    if kind == "point":
        return point_function(key).map(n)
    if kind == "band":
        return band_force_function(key).map(n)
    return force_of_speed(key, kind == "forces_im").map(n)


def point_values(key: ModelKey, P: np.ndarray) -> dict[str, np.ndarray]:
    """:func:`point_function` mapped over the rows of ``P`` (n, len(p)).

    Evaluated through CasADi's zero-copy buffer interface: a C-order (n, k) array is CasADi's
    column-major k x n, so arguments and results need no conversion.

    Parameters
    ----------
    key : ModelKey
        The model's key.
    P : numpy.ndarray
        Parameter vectors as rows (n, len(p)).

    Returns
    -------
    dict of str to numpy.ndarray
        ``M`` (n, 6, 6), ``K`` (n, 6, 6), ``x_static`` (n, 6) and the two energies (n,).
    """
    n = P.shape[0]
    buf, evaluate = _mapped("point", key, n).buffer()
    arg = np.ascontiguousarray(P, dtype=float)
    out = {
        "M": np.empty((n, 6, 6)),
        "K": np.empty((n, 6, 6)),
        "x_static": np.empty((n, 6)),
        "paper_total_J": np.empty(n),
        "cycle_mean_total_J": np.empty(n),
    }
    buf.set_arg(0, memoryview(arg))
    for i, value in enumerate(out.values()):
        buf.set_res(i, memoryview(value))
    evaluate()
    # column-major 6 x 6n: sample k's column j is row j of out[k]; M and K are symmetric anyway
    out["M"] = np.swapaxes(out["M"], 1, 2)
    out["K"] = np.swapaxes(out["K"], 1, 2)
    return out


def band_forces(key: ModelKey, P: np.ndarray, speeds: np.ndarray, imaginary: bool = False):
    """Force vectors at each speed: ``(F_1, F_h)`` of shapes (m, S, 6) and (m, S, 6, H) (their
    imaginary parts, the loads' phases, with ``imaginary``).

    ``m`` is 1 when no row of ``P`` changes the excitation (m_r, R, L, b and the loads) from
    the first row (the forces at a speed are then the same for every row), else ``n``.

    Parameters
    ----------
    key : ModelKey
        The model's key.
    P : numpy.ndarray
        Parameter vectors as rows.
    speeds : numpy.ndarray
        The band's speeds (rad/s).
    imaginary : bool
        The imaginary parts (phased loads) instead of the real ones.

    Returns
    -------
    F_1, F_h : numpy.ndarray
        Shapes (m, S, 6) and (m, S, 6, H) (N, N m).
    """
    speeds = np.asarray(speeds, dtype=float)
    crank_flag = tail_start(key.n_springs) + N_TAIL * key.n_springs
    excitation = np.r_[EXCITATION_SLICE, crank_flag : P.shape[1]]  # and the loads after it
    shared = bool((P[:, excitation] == P[:1, excitation]).all())
    rows = P[:1] if shared else P
    m, s, h = rows.shape[0], speeds.size, len(key.harmonics)
    f = _mapped("forces_im" if imaginary else "forces", key, m * s)
    f1, fh = f(np.repeat(rows, s, axis=0).T, np.tile(speeds, m)[None, :])
    f1 = np.asarray(f1).T.reshape(m, s, 6)
    fh = np.asarray(fh).reshape(6, m * s, h).transpose(1, 0, 2).reshape(m, s, 6, h)
    return f1, fh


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


@dataclass(frozen=True)
class Reference:
    """What the batch needs of the nominal pump: layout, harmonics, modes and band."""

    key: ModelKey
    nominal_p: np.ndarray
    shapes: np.ndarray
    mass_matrix: np.ndarray
    speeds: np.ndarray
    margin: float

    @property
    def harmonics(self) -> tuple[int, ...]:
        """The harmonics solved (the pump's, then its loads' others)."""
        return self.key.harmonics


def _band_force(ref: Reference, P, phi, omega, K) -> np.ndarray:
    """Transmitted force (n, S) over the band: by modal superposition for an undamped pump
    without phased loads, else by the complex model's own solve at each speed."""
    if not model_for(ref.key).is_complex:
        _, fh = band_forces(ref.key, P, ref.speeds)
        return transmitted_over_band(phi, omega, K, fh, ref.speeds, ref.harmonics)
    n, s = P.shape[0], ref.speeds.size
    f = _mapped("band", ref.key, n * s)
    out = f(np.repeat(P, s, axis=0).T, np.tile(ref.speeds, n)[None, :])
    return np.asarray(out).reshape(n, s)


def evaluate_parameters(ref: Reference, P: np.ndarray) -> dict[str, np.ndarray]:
    """Every output column (:data:`OUTPUT_COLUMNS`, :data:`FLAG_COLUMNS`) for rows of ``P``.

    Parameters
    ----------
    ref : Reference
        The nominal pump's layout, modes and band.
    P : numpy.ndarray
        Parameter vectors as rows (n, len(p)).

    Returns
    -------
    dict of str to numpy.ndarray
        Column -> (n,) values; NaN outputs for an unphysical row.
    """
    pv = point_values(ref.key, P)
    M, K = pv["M"], pv["K"]
    ok = mass_physical(M)
    M = np.where(ok[:, None, None], M, np.eye(6))  # NaN outputs below; keeps Cholesky defined
    lam, phi = batched_modes(M, K)
    ok &= stiffness_held(lam)
    omega = np.sqrt(np.clip(lam, 0.0, None))
    order = track_to_reference(phi, ref.shapes, ref.mass_matrix)
    omega = np.take_along_axis(omega, order, axis=1)
    phi = np.take_along_axis(phi, order[:, None, :], axis=2)
    with np.errstate(all="ignore"):  # unphysical rows may overflow; they are NaN below
        force = _band_force(ref, P, phi, omega, K)
    f1u, fhu = band_forces(ref.key, P, np.ones(1))
    unit = np.concatenate([f1u[:, 0, :, None], fhu[:, 0]], axis=2)
    if ref.key.load_harmonics:  # a load may drive a mode through its phase alone
        f1i, fhi = band_forces(ref.key, P, np.ones(1), imaginary=True)
        unit = np.concatenate([unit, f1i[:, 0, :, None], fhi[:, 0]], axis=2)
    driven = driven_mask(phi, unit)
    out = {c: omega[:, k] for k, c in enumerate(OMEGA_COLUMNS)}
    out["sag_m"] = -pv["x_static"][:, 2]
    out["transmitted_force_worst_N"] = force.max(axis=1)
    out["transmitted_force_mean_N"] = force.mean(axis=1)
    out["paper_total_J"] = pv["paper_total_J"]
    out["cycle_mean_total_J"] = pv["cycle_mean_total_J"]
    for c in OUTPUT_COLUMNS:
        out[c] = np.where(ok, out[c], np.nan)
    band = (float(ref.speeds.min()), float(ref.speeds.max()))
    out["resonance_risk"] = risk_mask(omega, driven, band, ref.harmonics, ref.margin) & ok
    out["physical"] = ok
    return out


@dataclass(frozen=True)
class TolerancePlan:
    """A tolerance study cut into chunks: everything a worker needs to evaluate chunk ``i``.

    Attributes
    ----------
    reference : Reference
    spec : ScatterSpec
    sampler : str
    seed : int
    evaluations : int
        Rows in total (``samples``, or ``samples (2 D + 2)`` with Saltelli's design).
    chunk_rows : int
        Rows per chunk (the last may be shorter); with Saltelli's design a multiple of 2 D + 2.
    saltelli : bool
    """

    reference: Reference
    spec: ScatterSpec
    sampler: str
    seed: int
    evaluations: int
    chunk_rows: int
    saltelli: bool = False

    @property
    def chunks(self) -> int:
        return -(-self.evaluations // self.chunk_rows)

    def rows(self, chunk: int) -> tuple[int, int]:
        """``(start, stop)`` of chunk ``chunk``."""
        start = chunk * self.chunk_rows
        return start, min(start + self.chunk_rows, self.evaluations)

    def unit(self, chunk: int) -> np.ndarray:
        """The chunk's unit-cube samples (rows, D)."""
        start, stop = self.rows(chunk)
        d = self.spec.dimension
        if self.saltelli:
            per = 2 * d + 2
            return saltelli_rows(d, self.seed, start // per, (stop - start) // per)
        return unit_samples(self.sampler, d, self.seed, chunk, start, stop - start)


def chunk_frame(plan: TolerancePlan, chunk: int, P: np.ndarray, inputs: np.ndarray):
    """The ``samples`` table rows of a chunk from its parameter rows and scattered inputs.

    Parameters
    ----------
    plan : TolerancePlan
        The study's plan.
    chunk : int
        The chunk's index.
    P : numpy.ndarray
        Its parameter rows.
    inputs : numpy.ndarray
        Its scattered inputs (rows, one column per scattered entry).

    Returns
    -------
    pandas.DataFrame
    """
    start, stop = plan.rows(chunk)
    data = {"sample": np.arange(start, stop, dtype=np.int64)}
    data.update({c: inputs[:, k] for k, c in enumerate(plan.spec.columns)})
    data.update(evaluate_parameters(plan.reference, P))
    return pd.DataFrame(data)


def evaluate_chunk(plan: TolerancePlan, chunk: int) -> pd.DataFrame:
    """Sample and evaluate chunk ``chunk`` of ``plan`` (a pure function of its arguments).

    Parameters
    ----------
    plan : TolerancePlan
        The study's plan.
    chunk : int
        The chunk's index.

    Returns
    -------
    pandas.DataFrame
        The chunk's rows of the ``samples`` table.
    """
    u = plan.unit(chunk)
    inputs = plan.spec.values(u)
    P = np.repeat(plan.reference.nominal_p[None, :], u.shape[0], axis=0)
    P[:, list(plan.spec.indices)] = inputs
    return chunk_frame(plan, chunk, P, inputs)


#: the normal quantile of a two-sided 95 % interval
Z95 = 1.959963984540054
PERCENTILES = (1, 5, 50, 95, 99)


def column_statistics(values: np.ndarray) -> dict | None:
    """``{mean, sd, p01, p05, p50, p95, p99, min, max}`` over the non-NaN values (None if none).

    Percentiles are numpy's default (linear); ``sd`` is the sample standard deviation.

    >>> column_statistics(np.array([1.0, 2.0, 3.0, np.nan]))["p50"]
    2.0

    Parameters
    ----------
    values : numpy.ndarray
        One output column.

    Returns
    -------
    dict or None
    """
    v = np.asarray(values, dtype=float)
    v = v[~np.isnan(v)]
    if v.size == 0:
        return None
    q = np.percentile(v, PERCENTILES)
    out = {"mean": float(v.mean()), "sd": float(v.std(ddof=1)) if v.size > 1 else 0.0}
    out.update({f"p{p:02d}": float(x) for p, x in zip(PERCENTILES, q)})
    out.update({"min": float(v.min()), "max": float(v.max())})
    return out


def wilson_interval(successes: int, trials: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion.

    >>> [round(x, 4) for x in wilson_interval(5, 100)]
    [0.0215, 0.1118]

    Parameters
    ----------
    successes, trials : int
        Counts of the binomial proportion.
    z : float
        The normal quantile (1.96: 95 %).

    Returns
    -------
    tuple of float
        ``(lower, upper)``.
    """
    if trials == 0:
        return (float("nan"), float("nan"))
    p = successes / trials
    denom = 1 + z**2 / trials
    centre = (p + z**2 / (2 * trials)) / denom
    half = z * np.sqrt(p * (1 - p) / trials + z**2 / (4 * trials**2)) / denom
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == trials else min(1.0, centre + half)
    return (float(low), float(high))


def sobol_of(problem: dict, Y: np.ndarray, seed: int) -> dict | None:
    """First-order and total Sobol indices (95 % CI) of one output, per factor (SALib).

    ``Y`` holds the outputs of the second-order Saltelli design (``2 D + 2`` rows per base
    point: A, AB_1..D, BA_1..D, B). First-order and total indices use A, AB and B only, so the
    BA rows are dropped and SALib analyses the ``D + 2`` layout (second-order indices, the
    costly part of SALib's bootstrap, are not reported). None when an evaluation is NaN (an
    unphysical sample) or the output does not vary.

    Parameters
    ----------
    problem : dict
        SALib's problem (``num_vars``, ``names``, ``bounds``).
    Y : numpy.ndarray
        The output at every row of the design.
    seed : int
        Seed of SALib's bootstrap.

    Returns
    -------
    dict or None
        ``factor -> {S1, S1_conf, ST, ST_conf}``; None when the output is not finite
        everywhere or has no variance.
    """
    from SALib.analyze import sobol as salib_sobol

    Y = np.asarray(Y, dtype=float)
    if not np.isfinite(Y).all() or np.ptp(Y) == 0.0:
        return None
    d = problem["num_vars"]
    rows = Y.reshape(-1, 2 * d + 2)
    first_layout = np.concatenate([rows[:, : d + 1], rows[:, -1:]], axis=1).ravel()
    r = salib_sobol.analyze(
        problem,
        first_layout,
        calc_second_order=False,
        conf_level=0.95,
        num_resamples=100,
        seed=seed,
    )
    return {
        name: {
            "S1": float(r["S1"][k]),
            "S1_conf": float(r["S1_conf"][k]),
            "ST": float(r["ST"][k]),
            "ST_conf": float(r["ST_conf"][k]),
        }
        for k, name in enumerate(problem["names"])
    }


def summarise(read_column: Callable[[str], np.ndarray], plan: TolerancePlan) -> dict:
    """``unphysical``, ``statistics``, ``resonance_risk`` (and ``sobol``) of a samples table.

    ``read_column(name)`` returns one column of the table (all rows, sample order).

    Parameters
    ----------
    read_column : callable
        ``name -> numpy column``.
    plan : TolerancePlan
        The study's plan.

    Returns
    -------
    dict
    """
    physical = read_column("physical").astype(bool)
    risk = read_column("resonance_risk").astype(bool)
    n_ok = int(physical.sum())
    k = int((risk & physical).sum())
    out = {
        "unphysical": int(physical.size - n_ok),
        "statistics": {c: column_statistics(read_column(c)) for c in OUTPUT_COLUMNS},
        "resonance_risk": {
            "count": k,
            "fraction": k / n_ok if n_ok else float("nan"),
            "ci95": list(wilson_interval(k, n_ok)),
        },
    }
    if plan.saltelli:
        problem = plan.spec.problem()
        out["sobol"] = {c: sobol_of(problem, read_column(c), plan.seed) for c in OUTPUT_COLUMNS}
        out["sobol_by_entry"] = {
            c: indices_by_entry(v, plan.spec) for c, v in out["sobol"].items() if v is not None
        }
    return out


def indices_by_entry(indices: dict, spec) -> dict:
    """Sobol indices of one output summed over the factors of each scatter entry (the four
    springs of ``suspension.kxx`` scattered independently, say): ``entry -> {S1, ST}``, largest
    ST first. For independent factors the summed S1 is a lower bound of the entry's own
    first-order index and the summed ST an upper bound of its total index.

    Parameters
    ----------
    indices : dict
        :func:`sobol_of` of one output.
    spec : ScatterSpec
        The scatter (its entries and their factors).

    Returns
    -------
    dict

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> spec = SimpleNamespace(factors=("a1", "a2", "b"), entries=("a", "a", "b"))
    >>> indices_by_entry({"a1": {"S1": 0.2, "ST": 0.3}, "a2": {"S1": 0.1, "ST": 0.2},
    ...                   "b": {"S1": 0.4, "ST": 0.45}}, spec)["a"]
    {'S1': 0.30000000000000004, 'ST': 0.5}
    """
    entries = spec.entries or spec.factors
    out: dict = {}
    for factor, entry in zip(spec.factors, entries):
        if factor in indices:
            acc = out.setdefault(entry, {"S1": 0.0, "ST": 0.0})
            acc["S1"] += float(indices[factor]["S1"])
            acc["ST"] += float(indices[factor]["ST"])
    return dict(sorted(out.items(), key=lambda kv: -kv[1]["ST"]))
