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

import time
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..progress import progress
from .grid_plan import (  # noqa: F401  (the proof's points; re-exported for callers)
    DEFAULT_BUDGET,
    SAMPLE_ABOVE,
    GridPlan,
    grid_plan,
    halton_points,
    plan_chunks,
    sobol_points,
)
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
