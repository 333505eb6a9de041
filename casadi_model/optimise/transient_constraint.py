"""The clearance during a start and a stop as a constraint of the NLP.

The equations of motion of :mod:`casadi_model.transient` (``M x'' + C x' + K x = F_g + F_p(t)``)
are linear in the state, and the design variables (spring rigidities) enter only ``K`` (and,
with modal damping, ``C``). In deviations from the static equilibrium, ``y = [u, u'/w0]``
(``u = x - x_s``, velocities scaled by ``w0`` so the state matrix is balanced) the gravity
cancels and

``y' = A(K, C) y + b m(t)``,  ``y(0) = 0`` (at rest, static, when the motor starts),

with ``b = [0; M^-1 d / w0]``, ``d`` the piston-force direction and ``m(t)`` its magnitude
(``force: exact``: the slider-crank force of the profile, design independent). On a fixed step
``h`` the magnitude is the cubic through four Chebyshev nodes of the step (``m`` sampled at
``4 N`` times); the step is then exact: ``y_{k+1} = Phi y_k + G w_k`` with ``[Phi, G]`` the
top blocks of ``expm(h [[A, b e1^T], [0, N/h]])`` (``N`` the 4 x 4 shift: Van Loan's
augmented matrix exponential, here by scaling and squaring of a degree-12 Taylor polynomial in
CasADi SX, so it and its derivatives are exact) and ``w_k = [c0, c1, 2 c2, 6 c3]`` the
cubic's coefficients in ``tau = s / h``. One step Function ``mapaccum``-ed over the ``N``
steps gives the whole trajectory as a differentiable function of the design.

Modal damping ``C = 2 zeta M^1/2 sqrtm(M^-1/2 K M^-1/2) M^1/2`` (the same matrix as
:func:`casadi_model.response.modal_damping_matrix`, which builds it from the modes) with the
matrix square root by a fixed number of Newton-Schulz iterations (SX, differentiable; the
residual ``|X^2 - S| / |S|`` is checked after solving).

The maximum over time enters as an epigraph over output samples: at every step ``k >= 1`` and
every point, ``e(t_k) / gap <= 1`` (one-sided directions) or ``|e(t_k)|^2 / gap^2 <= 1``
(``radial_xy`` / ``radial``, squared so it is smooth). The optimum is then re-simulated with
CVODES at tight tolerances (:func:`casadi_model.transient.transient`) on a denser grid; where
the dense maximum exceeds a gap (a peak between two samples) the point's bound is tightened by
the ratio and the NLP re-solved (:data:`TIGHTEN_ROUNDS` at most).

Examples
--------
>>> tc = TransientConstraint(SpeedProfile((0.0, 0.1), (0.0, 50.0)),
...                          (ClearancePoint("top", (0.0, 0.0, 0.09), "radial_xy", 0.001),))
>>> tc.steps, tc.step_s
(200, 0.0005)
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..assembly import model_for, parameter_vector
from ..crank import shaking_force_direction
from ..errors import ModelError
from ..pump import RIGIDITY_KEYS
from ..transient import (
    ClearancePoint,
    SpeedProfile,
    clearance_function,
    piston_force_expr,
    profile_exprs,
    transient,
)
from .constraints import Block

STEP_S = 5e-4
TAYLOR_DEGREE = 12
NEWTON_SCHULZ_ITERATIONS = 60
TIGHTEN_ROUNDS = 3
BLOCK = 40
CHEBYSHEV = 0.5 - 0.5 * np.cos((2 * np.arange(4) + 1) * np.pi / 8)  # nodes in (0, 1)


@dataclass(frozen=True)
class TransientConstraint:
    """Every clearance point's excursion during ``profile`` within its gap.

    Attributes
    ----------
    profile : SpeedProfile
    points : tuple of ClearancePoint
    damping_ratio : float
        Modal damping of every mode (0: the paper's undamped model).
    samples : int
        Time samples of the discretisation, both ends included (0: a step of
        :data:`STEP_S`).
    force : str
        ``exact`` (the slider-crank force) or ``harmonics``.
    """

    profile: SpeedProfile
    points: tuple
    damping_ratio: float = 0.0
    samples: int = 0
    force: str = "exact"

    @property
    def steps(self) -> int:
        if self.samples:
            return self.samples - 1
        return max(1, round(self.profile.duration_s / STEP_S))

    @property
    def step_s(self) -> float:
        return self.profile.duration_s / self.steps

    @property
    def times_s(self) -> np.ndarray:
        """The output samples ``t_1 .. t_N`` of the constraint (``t_0``: at rest, omitted)."""
        return self.profile.t_s[0] + self.step_s * np.arange(1, self.steps + 1)

    def kinds(self) -> list[str]:
        """Names of the NLP rows, point-major: ``clearance:<name>[k]``."""
        return [f"clearance:{pt.name}[{k}]" for pt in self.points for k in range(self.steps)]


def block_size(steps: int, target: int = BLOCK) -> int:
    """The largest divisor of ``steps`` not above ``target`` (steps unrolled per call).

    >>> block_size(9200), block_size(7)
    (40, 7)

    Parameters
    ----------
    steps : int
        Steps of the discretisation.
    target : int
        Largest block.

    Returns
    -------
    int
    """
    return max(d for d in range(1, min(target, steps) + 1) if steps % d == 0)


def taylor_expm(X, degree: int = TAYLOR_DEGREE, squarings: int = 0):
    """``expm(X)`` of an SX/MX matrix by scaling and squaring a Taylor polynomial.

    Parameters
    ----------
    X : casadi.SX or casadi.MX or casadi.DM
        A square matrix.
    degree : int
        Degree of the Taylor polynomial.
    squarings : int
        Scaling by ``2^-squarings`` and as many squarings.

    Returns
    -------
    casadi.SX or casadi.MX or casadi.DM

    Examples
    --------
    >>> X = np.array([[0.0, 1.0], [-4.0, 0.0]])
    >>> E = np.asarray(ca.evalf(taylor_expm(ca.DM(X), squarings=4)))
    >>> bool(np.allclose(E, [[np.cos(2), np.sin(2) / 2], [-2 * np.sin(2), np.cos(2)]]))
    True
    """
    n = X.shape[0]
    Y = X / 2.0**squarings
    E = ca.DM.eye(n)
    for j in range(degree, 0, -1):  # Horner: I + Y/1 (I + Y/2 (I + ...))
        E = ca.DM.eye(n) + ca.mtimes(Y, E) / j
    for _ in range(squarings):
        E = ca.mtimes(E, E)
    return E


def newton_schulz_sqrtm(S, iterations: int = NEWTON_SCHULZ_ITERATIONS):
    """The square root of a symmetric positive definite matrix by Newton-Schulz iterations.

    ``S`` scaled by its trace so the iteration converges; ``iterations`` fixed (SX graph).

    Parameters
    ----------
    S : casadi.SX or casadi.MX or casadi.DM
        A symmetric positive definite matrix.
    iterations : int
        Newton-Schulz iterations.

    Returns
    -------
    casadi.SX or casadi.MX or casadi.DM

    Examples
    --------
    >>> X = np.asarray(ca.evalf(newton_schulz_sqrtm(ca.DM(np.diag([4.0, 9.0, 0.01])))))
    >>> np.diag(X).round(8).tolist()
    [2.0, 3.0, 0.1]
    """
    n = S.shape[0]
    c = ca.trace(S)
    Y, Z = S / c, ca.DM.eye(n)
    for _ in range(iterations):
        T = (3 * ca.DM.eye(n) - ca.mtimes(Z, Y)) / 2
        Y, Z = ca.mtimes(Y, T), ca.mtimes(T, Z)
    return Y * ca.sqrt(c)


def modal_damping_expr(K, M: np.ndarray, damping_ratio: float):
    """``C = 2 zeta M^1/2 sqrtm(M^-1/2 K M^-1/2) M^1/2`` (SX in ``K``, numeric ``M``).

    Parameters
    ----------
    K : casadi.SX
        Stiffness matrix (6 x 6).
    M : numpy.ndarray
        Mass matrix (6 x 6).
    damping_ratio : float
        zeta of every mode.

    Returns
    -------
    casadi.SX
        C (6 x 6).
    """
    lam, vec = np.linalg.eigh(0.5 * (M + M.T))
    half, inv_half = (vec * np.sqrt(lam)) @ vec.T, (vec / np.sqrt(lam)) @ vec.T
    S = ca.mtimes([ca.DM(inv_half), K, ca.DM(inv_half)])
    S = 0.5 * (S + S.T)
    return 2 * damping_ratio * ca.mtimes([ca.DM(half), newton_schulz_sqrtm(S), ca.DM(half)])


def force_coefficients(model, p0: np.ndarray, offset: float, tc: TransientConstraint):
    """``(d, W)``: the force direction ``d`` (6) and ``W`` (4 x N) the cubic of ``m(t)`` on
    every step as ``[c0, c1, 2 c2, 6 c3]`` in ``tau = s / h``; the force is checked to be
    along ``d``.

    Parameters
    ----------
    model : PumpModel
        The symbolic model.
    p0 : numpy.ndarray
        The pump's parameter vector.
    offset : float
        The start of the constraint's time grid (s).
    tc : TransientConstraint
        The constraint.

    Returns
    -------
    d : numpy.ndarray
        The force direction (6).
    W : numpy.ndarray
        (4, N) cubic coefficients per step.
    """
    t = ca.SX.sym("t")
    t_k, w_k = ca.DM(tc.profile.t_s), ca.DM(tc.profile.speed_rad_s)
    theta, omega, alpha = profile_exprs(t, t_k, w_k)
    f = ca.substitute(piston_force_expr(model, theta, omega, alpha, tc.force), model.p, ca.DM(p0))
    direction = np.asarray(ca.evalf(shaking_force_direction(offset))).ravel()
    h, n = tc.step_s, tc.steps
    nodes = (tc.profile.t_s[0] + h * (np.arange(n)[:, None] + CHEBYSHEV[None, :])).ravel()
    F = np.asarray(ca.Function("f", [t], [f]).map(nodes.size)(nodes[None, :]))
    m = direction @ F / (direction @ direction)
    off = np.abs(F - np.outer(direction, m)).max()
    if off > 1e-9 * max(np.abs(F).max(), 1e-300):
        raise ValueError("the transient constraint needs a force along the piston direction")
    V = np.vander(CHEBYSHEV, 4, increasing=True)
    c = np.linalg.solve(V, m.reshape(n, 4).T)  # (4, N): c0..c3 per step
    return direction, c * np.array([1.0, 1.0, 2.0, 6.0])[:, None]


class DiscreteTransient:
    """The exact discretisation of the transient of one pump and constraint (see module)."""

    def __init__(self, pump, tc: TransientConstraint):
        self.pump, self.tc = pump, tc
        model = model_for(pump)
        if model.damped or model.load_harmonics:
            raise ModelError(
                f"{pump.source}: the transient constraint discretises the piston force with "
                "modal damping only; this pump's spring dampers or extra loads would be "
                "dropped: check the clearance with kind transient instead"
            )
        self.model = model
        p0 = parameter_vector(pump)
        self.M = model.evaluate("mass_matrix", p0)
        d, self.W = force_coefficients(model, p0, pump.excitation.cylinder_offset, tc)
        K0 = model.evaluate("stiffness_matrix", p0)
        self.w0 = float(np.sqrt(np.max(np.linalg.eigvals(np.linalg.solve(self.M, K0)).real)))
        self.b = np.concatenate([np.zeros(6), np.linalg.solve(self.M, d) / self.w0])
        self.step_matrices = self._step_matrices(model)
        self.trajectory = self._trajectory()

    def _squarings(self, X) -> int:
        return max(0, int(np.ceil(np.log2(max(np.abs(X).sum(axis=0).max(), 1e-300) / 0.25))) + 2)

    def _step_matrices(self, model) -> ca.Function:
        """``p -> (Phi 12x12, G 12x4)`` in SX."""
        p = model.p
        K = model.functions["stiffness_matrix"](p)
        h, w0, n = self.tc.step_s, self.w0, 16
        Minv = ca.DM(np.linalg.inv(self.M))
        C = (
            modal_damping_expr(K, self.M, self.tc.damping_ratio)
            if self.tc.damping_ratio
            else ca.DM.zeros(6, 6)
        )
        A = ca.vertcat(
            ca.horzcat(ca.DM.zeros(6, 6), w0 * ca.DM.eye(6)),
            ca.horzcat(-ca.mtimes(Minv, K) / w0, -ca.mtimes(Minv, C)),
        )
        aug = ca.SX.zeros(n, n)
        aug[:12, :12] = A * h
        aug[:12, 12] = ca.DM(self.b) * h
        for j in range(3):
            aug[12 + j, 13 + j] = 1.0
        num = ca.Function("aug", [p], [aug])(parameter_vector(self.pump))
        E = taylor_expm(aug, squarings=self._squarings(np.asarray(num) * 4))
        return ca.Function("step_matrices", [p], [E[:12, :12], E[:12, 12:]], ["p"], ["Phi", "G"])

    def _trajectory(self) -> ca.Function:
        """``p -> (Y 12 x N, G rows)``: the scaled state after each step and the constraint
        rows (point-major); :data:`BLOCK` steps unrolled per call of the mapped Function."""
        n, r = self.tc.steps, block_size(self.tc.steps)
        y0, W = ca.SX.sym("y0", 12), ca.SX.sym("w", 4, r)
        Phi, G = ca.SX.sym("Phi", 12, 12), ca.SX.sym("G", 12, 4)
        GW = ca.mtimes(G, W)
        states, y = [], y0
        for j in range(r):
            y = ca.mtimes(Phi, y) + GW[:, j]
            states.append(y)
        Yb = ca.horzcat(*states)
        Eb = measure_function(self.tc.points).map(r)(Yb[:6, :])
        block = ca.Function("steps", [y0, W, Phi, G], [y, Yb, Eb])
        run = block.mapaccum("transient_steps", n // r)
        p = ca.MX.sym("p", self.model.p.numel())
        Phi_p, G_p = self.step_matrices(p)
        _, Y, E = run(ca.DM.zeros(12), ca.DM(self.W), Phi_p, G_p)
        return ca.Function("trajectory", [p], [Y, ca.vec(E.T)], ["p"], ["Y", "rows"])

    def rows(self, p_full):
        """The constraint rows at ``p_full`` (MX), point-major."""
        return self.trajectory(p_full)[1]

    def excursions(self, p) -> np.ndarray:
        """``(N, n_points)`` excursions (m) after each step at the numeric ``p``."""
        Y = np.asarray(self.trajectory(np.asarray(p, float))[0])
        return np.asarray(clearance_function(self.tc.points).map(self.tc.steps)(Y[:6])).T


@functools.lru_cache(maxsize=16)
def _measure_function(points: tuple) -> ca.Function:
    u = ca.SX.sym("u", 6)
    out = []
    for pt in points:
        d = u[0:3] + ca.cross(u[3:6], ca.DM(pt.point_m))
        if pt.direction in ("radial_xy", "radial"):
            sq = ca.sumsqr(d[0:2]) if pt.direction == "radial_xy" else ca.sumsqr(d)
            out.append(sq / pt.gap_m**2)
        else:
            n = np.asarray(pt.direction, dtype=float)
            out.append(ca.dot(d, ca.DM(n / np.linalg.norm(n))) / pt.gap_m)
    return ca.Function("clearance_measure", [u], [ca.vertcat(*out)])


def measure_function(points) -> ca.Function:
    """``u -> [e / gap | |e|^2 / gap^2]`` per point (smooth; <= 1 means within the gap).

    Parameters
    ----------
    points : sequence of ClearancePoint
        The clearance points.

    Returns
    -------
    casadi.Function
    """
    return _measure_function(tuple(points))


def transient_block(disc: DiscreteTransient, p_full) -> tuple[Block, ca.MX]:
    """The NLP rows of the constraint at the design's ``p_full`` and the rows themselves.

    Parameters
    ----------
    disc : DiscreteTransient
        The exact discretisation.
    p_full : casadi.MX
        The design's parameter vector.

    Returns
    -------
    block : Block
        The NLP rows with their bounds.
    g : casadi.MX
        The rows themselves.
    """
    g = disc.rows(p_full)
    n = g.numel()
    return Block(g=[g], lbg=[-np.inf] * n, ubg=[1.0] * n, kinds=disc.tc.kinds()), g


def pump_at(pump, variables, values):
    """The pump with every variable (and its ties) set to ``values``.

    Parameters
    ----------
    pump : Pump
        The pump.
    variables : sequence of Variable
        The design variables.
    values : sequence of float
        Their values (SI).

    Returns
    -------
    Pump
    """
    for v, x in zip(variables, values):
        for i in pump.select(v.target):
            name = pump.springs[i].name
            if v.parameter in RIGIDITY_KEYS:
                change = {v.parameter: float(x), **{par: float(f * x) for par, f in v.tie}}
                pump = pump.with_changes(name, change)
            else:
                pos = list(pump.springs[i].position)
                pos["xyz".index(v.parameter[-1])] = float(x)
                pump = pump.with_changes(name, position=pos)
    return pump


DENSE_FACTOR = 4
ACTIVE_ROW_TOL = 1e-6


def dense_transient(pump, variables, values, tc: TransientConstraint, label=None):
    """Re-simulate a design through ``tc.profile`` with CVODES at tight tolerances
    (:func:`casadi_model.transient.transient` at its default
    :data:`~casadi_model.transient.TOLERANCES`) on a grid
    :data:`DENSE_FACTOR` times finer than the constraint's.

    Parameters
    ----------
    pump : Pump
        The pump.
    variables : sequence of Variable
        The design variables.
    values : sequence of float
        Their values (SI).
    tc : TransientConstraint
        The constraint.
    label : str, optional
        Progress label.

    Returns
    -------
    Transient
    """
    return transient(
        pump_at(pump, variables, values),
        tc.profile,
        DENSE_FACTOR * tc.steps + 1,
        damping_ratio=tc.damping_ratio,
        force=tc.force,
        clearance=tc.points,
        label=label,
    )


def row_scale(pt: ClearancePoint) -> int:
    """Power of the excursion in a point's row: 2 for ``radial`` (squared), 1 for a direction.

    Parameters
    ----------
    pt : ClearancePoint
        The point.

    Returns
    -------
    int
    """
    return 2 if isinstance(pt.direction, str) else 1


def tightened_bounds(tc: TransientConstraint, ubg_rows: np.ndarray, dense_max) -> tuple:
    """``(new row bounds, changed)``: each point whose dense maximum exceeds its gap gets its
    rows' bound scaled by ``(gap / dense max)^power`` (a peak between two samples).

    Parameters
    ----------
    tc : TransientConstraint
        The constraint.
    ubg_rows : numpy.ndarray
        The rows' upper bounds.
    dense_max : sequence of float
        Each point's dense maximum excursion (m).

    Returns
    -------
    tuple
        ``(numpy.ndarray, bool)``.
    """
    ub = np.asarray(ubg_rows, float).reshape(len(tc.points), tc.steps).copy()
    changed = False
    for i, pt in enumerate(tc.points):
        if dense_max[i] > pt.gap_m:
            ub[i] *= (pt.gap_m / dense_max[i]) ** row_scale(pt) * (1 - 1e-9)
            changed = True
    return ub.ravel(), changed


def point_report(
    tc: TransientConstraint, tr, rows, ubg_rows, lam_rows, f_scale: float, unit: str
) -> dict:
    """Per point: the NLP's sampled and the dense re-simulated maximum, margin, knocks, and the
    active samples (rows within :data:`ACTIVE_ROW_TOL` of their bound) with multipliers and
    ``dF*/d gap`` (envelope: ``-sum lam f_scale power / gap``).

    Parameters
    ----------
    tc : TransientConstraint
        The constraint.
    tr : Transient
        The dense re-simulation.
    rows : numpy.ndarray
        The rows' values at the optimum.
    ubg_rows : numpy.ndarray
        Their upper bounds.
    lam_rows : numpy.ndarray
        Their multipliers.
    f_scale : float
        The objective's scale.
    unit : str
        The objective's unit.

    Returns
    -------
    dict
        Point name -> its report.
    """
    n = tc.steps
    rows, ubg_rows, lam_rows = (
        np.asarray(a, float).reshape(len(tc.points), n) for a in (rows, ubg_rows, lam_rows)
    )
    summary, times = tr.clearance_summary(), tc.times_s
    out = {}
    for i, pt in enumerate(tc.points):
        c = row_scale(pt)
        nlp = np.maximum(rows[i], 0.0) ** (1 / c) * pt.gap_m if c == 2 else rows[i] * pt.gap_m
        active = np.flatnonzero(ubg_rows[i] - rows[i] <= ACTIVE_ROW_TOL)
        lam = lam_rows[i, active] * f_scale
        out[pt.name] = {
            **summary[pt.name],
            "nlp_max_excursion_m": float(nlp.max()),
            "nlp_time_of_max_s": float(times[int(np.argmax(nlp))]),
            "nlp_bound_m": float(pt.gap_m * ubg_rows[i].min() ** (1 / c)),
            "active": bool(active.size),
            "active_samples": [
                {
                    "t_s": float(times[k]),
                    "excursion_m": float(nlp[k]),
                    f"multiplier_{unit}": float(m),
                }
                for k, m in zip(active, lam)
            ],
            f"gap_derivative_{unit}_per_m": float(-lam.sum() * c / pt.gap_m),
        }
    return out


__all__ = [
    "ClearancePoint",
    "DiscreteTransient",
    "SpeedProfile",
    "TransientConstraint",
    "dense_transient",
    "measure_function",
    "modal_damping_expr",
    "newton_schulz_sqrtm",
    "point_report",
    "pump_at",
    "taylor_expm",
    "tightened_bounds",
    "transient_block",
]
