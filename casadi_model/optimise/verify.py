"""Proof, not trust: the checks of an optimum, apart from the NLP builder.

* a dense grid over the box (variables with an effect only) -> best grid value against IPOPT
  (:func:`grid_check`), within an evaluation budget (:func:`grid_plan`: coarser up to three
  variables, a Halton sample above), evaluated chunk by chunk (bounded memory);
* a multistart from Halton points of the box (:func:`multistart`);
* the KKT conditions checked *without* IPOPT's multipliers (:func:`kkt_residual`: bounded
  least squares for the multipliers of the active set, residual in scaled variables);
* an independent ``scipy.optimize`` SLSQP solve of the same objective (:func:`scipy_check`: the
  CasADi Function and its exact gradient; resonance through ``numpy.linalg.eigvalsh`` instead
  of the Cholesky form);
* the constraints at a point checked physically (:func:`feasible_mask`, :func:`resonance_check`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..progress import progress
from .problem import EVAL_CHUNK, Problem, Solution

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

ACTIVE_TOL = 1e-6


def _bound_columns(w, lbw, ubw, tol):
    """``(columns, lower bounds of their multipliers, active set)`` of the variable bounds.

    A fixed variable (``lbw == ubw``) takes a free multiplier; an active bound a
    non-negative one.
    """
    cols, lb, active = [], [], []
    eye = np.eye(w.size)
    for i in range(w.size):
        if lbw[i] == ubw[i]:
            cols.append(eye[i])
            lb.append(-np.inf)
        elif w[i] - lbw[i] <= tol:
            cols.append(-eye[i])
            lb.append(0.0)
            active.append(("lower", i))
        elif ubw[i] - w[i] <= tol:
            cols.append(eye[i])
            lb.append(0.0)
            active.append(("upper", i))
    return cols, lb, active


def _constraint_columns(prob, g, J, tol):
    """The same for the constraints ``g``: equalities free, active inequalities >= 0; and the
    largest violation."""
    cols, lb, active, viol = [], [], [], 0.0
    for k in range(g.size):
        lo, hi = prob.lbg[k], prob.ubg[k]
        viol = max(viol, lo - g[k], g[k] - hi, 0.0)
        if lo == hi:
            cols.append(J[k])
            lb.append(-np.inf)
        elif np.isfinite(hi) and hi - g[k] <= tol * max(1.0, abs(hi)):
            cols.append(J[k])
            lb.append(0.0)
            active.append(("g_upper", k))
        elif np.isfinite(lo) and g[k] - lo <= tol * max(1.0, abs(lo)):  # -inf: never active
            cols.append(-J[k])
            lb.append(0.0)
            active.append(("g_lower", k))
    return cols, lb, active, viol


def kkt_residual(prob: Problem, w, p=None, fixed=(), tol=ACTIVE_TOL) -> dict:
    """KKT check without IPOPT's multipliers.

    Checked on the condensed NLP (``prob.kkt_functions``: for a lifted problem, its leading
    entries of ``w``, without the amplitudes and their equations).
    Active set: bounds within ``tol`` (scaled), inequality constraints within ``tol`` of a bound,
    all equalities. Multipliers come from a bounded least-squares fit of
    ``grad f + A mu = 0`` (``mu >= 0`` for inequalities); the residual is the infinity norm of
    what is left, in scaled variables and the scaled objective. With bounds only, this is the
    infinity norm of the projected gradient.

    Parameters
    ----------
    prob : Problem
        The NLP.
    w : array_like
        The NLP variables at the point checked.
    p : array_like, optional
        The NLP parameters (default the problem's).
    fixed : iterable of int
        Variables held fixed (their stationarity is not required).
    tol : float
        Distance to a bound or limit counted as active (scaled).

    Returns
    -------
    dict with ``stationarity`` (the residual), ``primal_infeasibility`` and ``active``.
    """
    q = prob.q(p=p)
    w = np.asarray(w, dtype=float)[: prob.kkt_n_w]  # the condensed part of a lifted w
    fns = prob.kkt_functions
    gf = np.asarray(fns["grad_f"](w, q)).ravel()
    g = np.asarray(fns["g"](w, q)).ravel()
    J = np.asarray(fns["jac_g"](w, q)) if g.size else np.zeros((0, w.size))
    lbw, ubw = prob.lbw[: prob.kkt_n_w].copy(), prob.ubw[: prob.kkt_n_w].copy()
    for j in fixed:
        lbw[j] = ubw[j] = w[j]
    cols, lb, active = _bound_columns(w, lbw, ubw, tol)
    g_cols, g_lb, g_active, viol = _constraint_columns(prob, g, J, tol)
    cols, lb, active = cols + g_cols, lb + g_lb, active + g_active
    if cols:
        A = np.array(cols).T
        import scipy.optimize  # lazy: only a proof needs it

        fit = scipy.optimize.lsq_linear(
            A, -gf, bounds=(lb, [np.inf] * len(lb)), method="bvls", tol=1e-14
        )
        r = gf + A @ fit.x
    else:
        r = gf
    return {
        "stationarity": float(np.max(np.abs(r))) if r.size else 0.0,
        "primal_infeasibility": float(viol),
        "active": active,
    }


def sobol_points(dim: int, count: int, seed: int) -> np.ndarray:
    """``count`` scrambled Sobol points in [0, 1]^dim (deterministic for a seed).

    >>> sobol_points(2, 3, seed=0).shape
    (3, 2)

    Parameters
    ----------
    dim : int
        Dimension.
    count : int
        Number of points.
    seed : int
        Scrambling seed.

    Returns
    -------
    numpy.ndarray
        (count, dim).
    """
    from scipy.stats import qmc  # lazy: scipy.stats costs 0.5 s at import

    m = max(0, math.ceil(math.log2(max(count, 1))))
    return qmc.Sobol(dim, scramble=True, seed=seed).random_base2(m)[:count]


PRIMES = (
    2,
    3,
    5,
    7,
    11,
    13,
    17,
    19,
    23,
    29,
    31,
    37,
    41,
    43,
    47,
    53,
    59,
    61,
    67,
    71,
    73,
    79,
    83,
    89,
    97,
    101,
    103,
    107,
    109,
    113,
)


def halton_points(dim: int, count: int, skip: int = 1) -> np.ndarray:
    """``count`` Halton points in (0, 1)^dim: radical inverses of ``skip, skip + 1, ...`` in
    the first ``dim`` primes (numpy only, deterministic; the sample of the multistart and of
    the no-effect test, which need no scipy.stats import).

    >>> halton_points(2, 3).tolist()
    [[0.5, 0.3333333333333333], [0.25, 0.6666666666666666], [0.75, 0.1111111111111111]]

    Parameters
    ----------
    dim : int
        Dimension (at most the number of primes tabulated).
    count : int
        Number of points.
    skip : int
        Index of the first point.

    Returns
    -------
    numpy.ndarray
        (count, dim).
    """
    if dim > len(PRIMES):
        raise ValueError(f"Halton points in {dim} > {len(PRIMES)} dimensions")
    idx = np.arange(skip, skip + count)
    out = np.zeros((count, dim))
    for d, base in enumerate(PRIMES[:dim]):
        i, f = idx.copy(), np.ones(count)
        while np.any(i > 0):
            f /= base
            out[:, d] += f * (i % base)
            i //= base
    return out


def no_effect_variables(prob: Problem, samples: int = 33, rtol: float = 1e-12) -> list[int]:
    """Indices of variables whose gradient vanishes at every sample point of the box.

    Samples: the box centre, the pump's point and a Halton set (:func:`halton_points`). A gradient
    counts as zero below ``rtol`` times the objective scale.

    >>> from pathlib import Path
    >>> from casadi_model.loader import load_pump
    >>> from casadi_model.optimise import Objective, Variable, build_problem
    >>> pump = load_pump(Path(__file__).parents[2] / "studies" / "pumps" / "baseline.yaml")
    >>> vs = [Variable("suspension", k, 0.5, 5.0) for k in ("ktx", "kty")]
    >>> no_effect_variables(build_problem(pump, vs, Objective("paper_total_J")))
    [0]

    Parameters
    ----------
    prob : Problem
        The NLP.
    samples : int
        Halton points besides the centre and the pump's point.
    rtol : float
        A gradient below ``rtol`` times the objective scale counts as zero.

    Returns
    -------
    list of int
    """
    pts = halton_points(prob.n, samples, skip=2)
    Z = np.vstack([np.full(prob.n, 0.5), prob.z0, pts]).T
    G = np.asarray(prob.grad_z_function.map(Z.shape[1])(Z, prob.q()))
    return [j for j in range(prob.n) if np.max(np.abs(G[j])) <= rtol * prob.f_scale]


DEFAULT_BUDGET = 50_000  # evaluations (points x speeds) of the proof grid: about 0.5 s
SAMPLE_ABOVE = 3  # above this many variables a grid over budget becomes a Halton sample


@dataclass(frozen=True)
class GridPlan:
    """What the verification grid covers: a full grid, or a Halton (space-filling) sample.

    Attributes
    ----------
    kind : ``"grid"`` (``per_axis`` points per axis) or ``"halton"`` (the first ``points``
        Halton points of the box, :func:`halton_points`)
    dim : variables the grid spans
    points : points of the box evaluated
    per_axis : points per axis (``grid``; ``None`` for ``halton``)
    requested_per_axis : what the study asked for
    speeds : speeds of the objective's band (evaluations per point)
    budget : the evaluation budget (points x speeds)
    """

    kind: str
    dim: int
    points: int
    per_axis: int | None
    requested_per_axis: int
    speeds: int
    budget: int

    @property
    def evaluations(self) -> int:
        return self.points * self.speeds

    def describe(self) -> str:
        """One line: what the grid covers.

        >>> grid_plan(2, 201, 1, 50_000).describe()
        'grid 201^2 = 40401 points x 1 speed(s) = 40401 evaluations (budget 50000)'
        >>> grid_plan(5, 21, 101, 50_000).describe().split(" (")[0]
        'Halton sample of 495 points in 5 dimensions x 101 speed(s) = 49995 evaluations'
        """
        what = (
            f"grid {self.per_axis}^{self.dim} = {self.points} points"
            if self.kind == "grid"
            else f"Halton sample of {self.points} points in {self.dim} dimensions"
        )
        return (
            f"{what} x {self.speeds} speed(s) = {self.evaluations} evaluations "
            f"(budget {self.budget})"
        )


def grid_plan(dim: int, per_axis: int, speeds: int, budget: int | None = None) -> GridPlan:
    """The grid a proof runs within ``budget`` evaluations (points x speeds).

    The requested ``per_axis ** dim`` grid when it fits; else, up to :data:`SAMPLE_ABOVE`
    variables, the finest grid that fits (at least 2 per axis), and above, a Halton sample of
    ``budget // speeds`` points.

    >>> p = grid_plan(3, 21, 1, 1000)
    >>> p.kind, p.per_axis, p.points
    ('grid', 10, 1000)
    >>> grid_plan(4, 21, 101, 50_000).kind
    'halton'

    Parameters
    ----------
    dim : int
        Number of variables.
    per_axis : int
        Requested points per axis.
    speeds : int
        Speeds per evaluation.
    budget : int, optional
        Evaluations allowed (default :data:`DEFAULT_BUDGET`).

    Returns
    -------
    GridPlan
    """
    budget = DEFAULT_BUDGET if budget is None else int(budget)
    if budget < 1:
        raise ValueError(f"budget {budget} is not a positive number of evaluations")
    max_points = max(1, budget // max(speeds, 1))
    if per_axis**dim <= max_points:
        return GridPlan("grid", dim, per_axis**dim, per_axis, per_axis, speeds, budget)
    if dim <= SAMPLE_ABOVE:
        n = max(2, math.floor(max_points ** (1.0 / dim) + 1e-9))
        return GridPlan("grid", dim, n**dim, n, per_axis, speeds, budget)
    return GridPlan("halton", dim, max_points, None, per_axis, speeds, budget)


def plan_chunks(plan: GridPlan, chunk: int = EVAL_CHUNK):
    """Yield the points of ``plan`` as ``dim x m`` arrays of at most ``chunk`` columns.

    Grid points come from flat indices (``numpy.unravel_index``, row-major like
    ``meshgrid(indexing="ij")``), Halton points from their indices (:func:`halton_points`):
    memory is bounded by the chunk, not by the grid.

    Parameters
    ----------
    plan : GridPlan
        The plan.
    chunk : int
        Columns per array.

    Yields
    ------
    numpy.ndarray
        Scaled points as columns (dim, m <= chunk).
    """
    if plan.kind == "halton":
        for a in range(0, plan.points, chunk):
            yield halton_points(plan.dim, min(chunk, plan.points - a), skip=a + 1).T
        return
    shape = (plan.per_axis,) * plan.dim
    step = 1.0 / (plan.per_axis - 1) if plan.per_axis > 1 else 0.0
    for a in range(0, plan.points, chunk):
        idx = np.unravel_index(np.arange(a, min(a + chunk, plan.points)), shape)
        yield np.vstack(idx).astype(float) * step


@dataclass
class GridCheck:
    """Best point of a dense grid (or Halton sample) over the box (feasible points only)."""

    points: int
    per_axis: int | None
    best_objective: float
    best_values: np.ndarray
    feasible: int
    plan: GridPlan | None = None

    def gap(self, objective: float) -> float:
        """IPOPT's objective minus the grid best (<= 0: IPOPT at least as good)."""
        return objective - self.best_objective


def feasible_mask(prob: Problem, Z) -> np.ndarray:
    """Which columns of ``Z`` satisfy the constraints, checked physically (eigenvalues, sag).

    Parameters
    ----------
    prob : Problem
        The NLP.
    Z : numpy.ndarray
        Scaled points as columns (n_var, m).

    Returns
    -------
    numpy.ndarray of bool
        (m,).
    """
    Z = np.atleast_2d(Z)
    ok = np.ones(Z.shape[1], dtype=bool)
    if prob.resonance is None and prob.sag is None:
        return ok
    q = prob.q()
    if prob.resonance is not None:
        A = prob.map_columns("resonance_matrix", Z, q).reshape(6, Z.shape[1], 6)
        A = np.transpose(A, (1, 0, 2))
        ok &= np.linalg.eigvalsh(0.5 * (A + np.transpose(A, (0, 2, 1))))[
            :, 0
        ] >= prob.resonance.eps * (1 - 1e-6)
    if prob.sag is not None:
        s = prob.map_columns("sag", Z, q).ravel()
        ok &= s <= prob.sag.max_sag_m * (1 + 1e-9)
    return ok


def grid_check(
    prob: Problem,
    active: list[int],
    base_z,
    per_axis: int,
    budget: int | None = None,
    chunk: int = EVAL_CHUNK,
) -> GridCheck:
    """Grid (or Halton sample, :func:`grid_plan`) over the variables ``active`` (others held at
    ``base_z``), evaluated chunk by chunk within ``budget`` evaluations, with a progress bar.

    >>> from pathlib import Path
    >>> from casadi_model.loader import load_pump
    >>> from casadi_model.optimise import Objective, Variable, build_problem
    >>> pump = load_pump(Path(__file__).parents[2] / "studies" / "pumps" / "baseline.yaml")
    >>> prob = build_problem(pump, [Variable("suspension", "kzz", 3700, 18700)],
    ...                      Objective("paper_total_J"))
    >>> g = grid_check(prob, [0], prob.z0, 11)
    >>> g.points, g.plan.kind, round(g.best_objective, 4)
    (11, 'grid', 0.2454)

    Parameters
    ----------
    prob : Problem
        The NLP.
    active : list of int
        The variables the grid spans.
    base_z : array_like
        Scaled values of the others.
    per_axis : int
        Requested points per axis.
    budget : int, optional
        Evaluations allowed.
    chunk : int
        Points per evaluation call.

    Returns
    -------
    GridCheck
    """
    plan = grid_plan(len(active), per_axis, len(prob.speeds), budget)
    base = np.asarray(base_z, float)
    best, best_z, feasible = np.inf, base.copy(), 0
    n_chunks = -(-plan.points // chunk)
    for U in progress(plan_chunks(plan, chunk), "verification grid", total=n_chunks):
        Z = np.repeat(base[:, None], U.shape[1], axis=1)
        Z[active] = U
        f = prob.evaluate(Z)
        ok = feasible_mask(prob, Z)
        feasible += int(ok.sum())
        f = np.where(ok, f, np.inf)
        b = int(np.argmin(f))
        if f[b] < best:
            best, best_z = float(f[b]), Z[:, b].copy()
    return GridCheck(
        points=plan.points,
        per_axis=plan.per_axis,
        best_objective=best,
        best_values=prob.values(best_z),
        feasible=feasible,
        plan=plan,
    )


def multistart(prob: Problem, starts: int, fixed: dict) -> list[Solution]:
    """Solves from ``starts`` Halton points (:func:`halton_points`) of the box.

    With constraints, only feasible points (:func:`feasible_mask`) are used as starts, drawn
    from up to 16 times as many Halton points. Each solve starts cold from its own point (the
    starts are there to find other basins, so a warm start from the optimum would defeat them).

    Parameters
    ----------
    prob : Problem
        The NLP.
    starts : int
        Number of starts.
    fixed : dict
        ``{variable index: scaled value}`` held.

    Returns
    -------
    list of Solution
    """
    pts = halton_points(prob.n, starts)
    if prob.resonance is not None or prob.sag is not None:
        cand = halton_points(prob.n, 16 * starts)
        for j, zj in fixed.items():
            cand[:, j] = zj
        pts = cand[feasible_mask(prob, cand.T)][:starts]
    return [prob.solve(z0=z, fixed=fixed) for z in pts]


@dataclass
class ScipyCheck:
    """An SLSQP solve of the same objective (CasADi Function values and exact gradients)."""

    values: np.ndarray
    objective: float
    success: bool
    message: str
    iterations: int
    time_s: float


def _scipy_objective(prob: Problem, full, free, base, q):
    """``(fun, jac, constraints, x0, bounds)`` of the objective (epigraph for ``worst``)."""
    nf = len(free)
    band = prob.band_function
    if not prob.objective.epigraph:

        def fun(x):
            return float(prob.objective_function(full(x), q)) / prob.f_scale

        def jac(x):
            return np.asarray(prob.grad_z_function(full(x), q)).ravel()[free] / prob.f_scale

        return fun, jac, [], base[free], [(0.0, 1.0)] * nf

    def fun(x):
        return x[-1]

    def jac(x):
        out = np.zeros_like(x)
        out[-1] = 1.0
        return out

    def c_band(x):
        return x[-1] - np.asarray(band(full(x), q)).ravel() / prob.f_scale

    def cj_band(x):
        Jz = np.asarray(prob.band_jac_function(full(x), q))[:, free] / prob.f_scale
        return np.hstack([-Jz, np.ones((Jz.shape[0], 1))])

    x0 = np.append(base[free], float(np.max(np.asarray(band(base, q)))) / prob.f_scale)
    return (
        fun,
        jac,
        [{"type": "ineq", "fun": c_band, "jac": cj_band}],
        x0,
        [(0.0, 1.0)] * nf + [(None, None)],
    )


def _scipy_constraints(prob: Problem, full, free, q) -> list:
    """Sag (exact Jacobian) and resonance (smallest eigenvalue, numpy) as SLSQP inequalities."""
    nf = len(free)
    cons = []
    if prob.sag is not None:
        cons.append(
            {
                "type": "ineq",
                "fun": lambda x: np.array(
                    [1.0 - float(prob.sag_function(full(x), q)) / prob.sag.max_sag_m]
                ),
                "jac": lambda x: np.pad(
                    -np.asarray(prob.sag_jac_function(full(x), q))[:, free] / prob.sag.max_sag_m,
                    ((0, 0), (0, len(x) - nf)),
                ),
            }
        )
    if prob.resonance is not None:

        def c_res(x):
            A = np.asarray(prob.resonance_matrix(full(x), q))
            return np.array([np.linalg.eigvalsh(0.5 * (A + A.T))[0] - prob.resonance.eps])

        cons.append({"type": "ineq", "fun": c_res})
    return cons


def scipy_check(prob: Problem, fixed: dict, z0=None) -> ScipyCheck:
    """SLSQP in the scaled box; epigraph for ``worst``; resonance via eigenvalues (numpy).

    Parameters
    ----------
    prob : Problem
        The NLP.
    fixed : dict
        ``{variable index: scaled value}`` held.
    z0 : array_like, optional
        The start (default the problem's).

    Returns
    -------
    ScipyCheck
    """
    q = prob.q()
    free = [j for j in range(prob.n) if j not in fixed]
    base = prob.z0.copy() if z0 is None else np.asarray(z0, float).copy()
    for j, v in fixed.items():
        base[j] = v

    def full(x):
        z = base.copy()
        z[free] = x[: len(free)]
        return z

    nf = len(free)
    fun, jac, cons, x0, bounds = _scipy_objective(prob, full, free, base, q)
    cons += _scipy_constraints(prob, full, free, q)
    t0 = time.perf_counter()
    import scipy.optimize  # lazy: only the scipy check needs it

    res = scipy.optimize.minimize(
        fun,
        x0,
        jac=jac,
        bounds=bounds,
        constraints=cons,
        method="SLSQP",
        options={"ftol": 1e-14, "maxiter": 500},
    )
    dt = time.perf_counter() - t0
    z = full(
        np.clip(res.x, 0, 1)
        if not prob.objective.epigraph
        else np.append(np.clip(res.x[:nf], 0, 1), res.x[-1])
    )
    return ScipyCheck(
        values=prob.values(z),
        objective=float(prob.evaluate(z[:, None])[0]),
        success=bool(res.success),
        message=str(res.message),
        iterations=int(res.nit),
        time_s=dt,
    )


def resonance_check(prob: Problem, z) -> dict:
    """Full eigen-analysis at ``z``: the natural frequencies against the constraint.

    Parameters
    ----------
    prob : Problem
        The NLP.
    z : array_like
        The scaled design.

    Returns
    -------
    dict
    """
    from ..modal import eigenmodes  # lazy: modal imports scipy.linalg and pandas

    K, M = (np.asarray(x) for x in prob.km_function(np.asarray(z, float), prob.q()))
    modal = eigenmodes(K, M)
    omega = modal.omega_rad_s
    out = {"natural_frequencies_rad_s": omega.tolist(), "dominant_dof": modal.dominant_dof}
    if prob.resonance is not None:
        wc = prob.resonance.omega_rad_s
        ok = (
            bool(np.all(omega < wc)) if prob.resonance.side == "below" else bool(np.all(omega > wc))
        )
        out.update(
            {
                "limit_rad_s": wc,
                "side": prob.resonance.side,
                "satisfied": ok,
                "closest_rad_s": float(
                    omega.max() if prob.resonance.side == "below" else omega.min()
                ),
            }
        )
    return out


def curve(prob: Problem, z_opt, j: int, points: int) -> pd.DataFrame:
    """Objective against variable ``j`` over its box, the others at ``z_opt``.

    Parameters
    ----------
    prob : Problem
        The NLP.
    z_opt : array_like
        The scaled optimum.
    j : int
        The variable varied.
    points : int
        Points over its box.

    Returns
    -------
    pandas.DataFrame
        Columns the variable and ``objective``.
    """
    import pandas as pd  # lazy: only the tables need pandas

    Z = np.repeat(np.asarray(z_opt, float)[:, None], points, axis=1)
    Z[j] = np.linspace(0.0, 1.0, points)
    v = prob.variables[j]
    frame = pd.DataFrame({v.name: v.value(Z[j]), "objective": prob.evaluate(Z)})
    frame["feasible"] = feasible_mask(prob, Z).astype(int)
    return frame
