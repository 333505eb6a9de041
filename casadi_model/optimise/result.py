"""A full run: solve, then prove (:func:`optimise`), and the result with its proof."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .problem import Problem, Solution
from .verify import (
    ACTIVE_TOL,
    GridCheck,
    ScipyCheck,
    grid_check,
    kkt_residual,
    multistart,
    no_effect_variables,
    scipy_check,
)


def _named(variables, values) -> dict:
    return {v.name: float(x) for v, x in zip(variables, values)}


def kkt_block(kkt: dict) -> dict:
    """The ``verification.kkt`` block.

    Parameters
    ----------
    kkt : dict
        :func:`~casadi_model.optimise.verify.kkt_residual`'s result.

    Returns
    -------
    dict
    """
    return {
        "stationarity_inf": kkt["stationarity"],
        "primal_infeasibility": kkt["primal_infeasibility"],
        "active_set": [f"{k}:{i}" for k, i in kkt["active"]],
    }


def grid_block(grid: GridCheck, variables, objective: float) -> dict:
    """The ``verification.grid`` block: the grid's best against IPOPT's ``objective``.

    Parameters
    ----------
    grid : GridCheck
        The grid's result.
    variables : sequence of Variable
        The design variables.
    objective : float
        IPOPT's optimum.

    Returns
    -------
    dict
    """
    plan = grid.plan
    covered = (
        {}
        if plan is None
        else {
            "kind": plan.kind,
            "dimensions": plan.dim,
            "requested_per_axis": plan.requested_per_axis,
            "speeds": plan.speeds,
            "evaluations": plan.evaluations,
            "budget": plan.budget,
            "covered": plan.describe(),
        }
    )
    return {
        "points": grid.points,
        "per_axis": grid.per_axis,
        **covered,
        "feasible": grid.feasible,
        "best_objective": grid.best_objective,
        "best_variables": _named(variables, grid.best_values),
        "ipopt_minus_grid": grid.gap(objective),
        "ipopt_not_worse": bool(grid.gap(objective) <= 1e-9 * abs(objective)),
    }


def multistart_block(starts: list, sol: Solution, constrained: bool) -> dict:
    """The ``verification.multistart`` block.

    Parameters
    ----------
    starts : list
        The multistart solutions.
    sol : Solution
        IPOPT's solution.
    constrained : bool
        Whether the problem has constraints beyond the bounds.

    Returns
    -------
    dict
    """
    objs = np.array([s.objective for s in starts if s.success])
    found = objs.size > 0
    return {
        "starts": len(starts),
        "converged": len(objs),
        "feasible_starts_only": constrained,
        "best_objective": float(objs.min()) if found else None,
        "worst_objective": float(objs.max()) if found else None,
        "ipopt_minus_best": float(sol.objective - objs.min()) if found else None,
        "max_variable_spread_scaled": float(
            np.max(np.ptp(np.array([s.z for s in starts if s.success]), axis=0))
        )
        if found
        else None,
        "mean_iterations": float(np.mean([s.iterations for s in starts])),
    }


def scipy_block(sc: ScipyCheck, variables, sol: Solution) -> dict:
    """The ``verification.scipy`` block: SLSQP against IPOPT.

    Parameters
    ----------
    sc : ScipyCheck
        SLSQP's result.
    variables : sequence of Variable
        The design variables.
    sol : Solution
        IPOPT's solution.

    Returns
    -------
    dict
    """
    rel = abs(sc.objective - sol.objective) / max(abs(sol.objective), 1e-300)
    return {
        "method": "SLSQP (CasADi objective and exact gradient; resonance by eigvalsh)",
        "success": sc.success,
        "message": sc.message,
        "iterations": sc.iterations,
        "solve_time_s": sc.time_s,
        "objective": sc.objective,
        "variables": _named(variables, sc.values),
        "objective_rel_diff": rel,
        "max_variable_diff_scaled": float(
            np.max(
                np.abs(
                    [v.scaled(a) - v.scaled(b) for v, a, b in zip(variables, sc.values, sol.values)]
                )
            )
        ),
        "agree": bool(rel <= 1e-6),
    }


@dataclass
class OptimisationResult:
    """An optimum with its proof (grid, multistart, KKT, scipy), or a failed solve."""

    problem: Problem
    solution: Solution
    fixed: dict
    no_effect: list
    kkt: dict | None = None
    grid: GridCheck | None = None
    starts: list = field(default_factory=list)
    scipy: ScipyCheck | None = None

    @property
    def success(self) -> bool:
        return self.solution.success

    def active_bounds(self) -> list[dict]:
        """``{variable, bound, multiplier}`` for design variables within 1e-6 of a bound.

        ``multiplier``: IPOPT's bound multiplier converted to objective units per variable
        unit; CasADi's sign convention (negative at a lower bound, positive at an upper one),
        its magnitude is how much the optimum would fall per unit the bound is relaxed.
        """
        out = []
        prob, sol = self.problem, self.solution
        for j, v in enumerate(prob.variables):
            if j in self.fixed:
                continue
            for bound, dist in (("lower", sol.z[j]), ("upper", 1.0 - sol.z[j])):
                if dist <= ACTIVE_TOL:
                    out.append(
                        {
                            "variable": v.name,
                            "bound": bound,
                            "multiplier": float(sol.lam_w[j]) * prob.f_scale / (v.upper - v.lower),
                        }
                    )
        return out

    def optimum(self, build_time_s: float) -> dict:
        """The ``optimum`` block of ``summary.json`` (no values when the solve failed)."""
        sol = self.solution
        base = {
            "status": sol.status,
            "success": sol.success,
            "iterations": sol.iterations,
            "solve_time_s": sol.solve_time_s,
            "build_time_s": build_time_s,
        }
        if not sol.success:
            return base
        return {
            "variables": _named(self.problem.variables, sol.values),
            "objective": sol.objective,
            **base,
            "active_bounds": self.active_bounds(),
            "no_effect": [self.problem.variables[j].name for j in self.no_effect],
            "kkt_residual": self.kkt["stationarity"],
        }

    def verification(self) -> dict:
        """The ``verification`` block of ``summary.json``."""
        sol, variables = self.solution, self.problem.variables
        out = {}
        if self.kkt is not None:
            out["kkt"] = kkt_block(self.kkt)
        if self.grid is not None:
            out["grid"] = grid_block(self.grid, variables, sol.objective)
        if self.starts:
            constrained = self.problem.resonance is not None or self.problem.sag is not None
            out["multistart"] = multistart_block(self.starts, sol, constrained)
        if self.scipy is not None:
            out["scipy"] = scipy_block(self.scipy, variables, sol)
        return out


def optimise(
    prob: Problem,
    grid_per_axis: int = 0,
    starts: int = 0,
    with_scipy: bool = True,
    budget: int | None = None,
) -> OptimisationResult:
    """Find ``no_effect`` variables (fixed at the pump's value), solve, and verify.

    Parameters
    ----------
    prob : Problem
    grid_per_axis : int
        Points per axis of the verification grid over the variables with an effect (0: none).
    starts : int
        Multistart solves (0: none).
    with_scipy : bool
        Run the SLSQP cross-check.
    budget : int, optional
        Evaluations (points x speeds) the grid may use (default
        :data:`~casadi_model.optimise.verify.DEFAULT_BUDGET`; :func:`~.verify.grid_plan`).

    Returns
    -------
    OptimisationResult
    """

    def grid(p, active, z, per_axis):
        return grid_check(p, active, z, per_axis, budget)

    out = solve_and_prove(prob, grid_per_axis, starts, grid)
    if out.solution.success and with_scipy:
        out.scipy = scipy_check(prob, out.fixed)
    return out


def solve_and_prove(prob: Problem, grid_per_axis: int, starts: int, grid) -> OptimisationResult:
    """The solve and the proofs every optimum gets: ``no_effect`` variables fixed at the
    pump's value, the solve, the KKT residual, a grid over the variables with an effect
    (``grid(prob, active, z, grid_per_axis)``: the nominal or the robust one) and a multistart.

    Parameters
    ----------
    prob : Problem
    grid_per_axis : int
        Points per axis of the grid (0: none).
    starts : int
        Multistart solves (0: none).
    grid : callable
        The grid check to run.

    Returns
    -------
    OptimisationResult
    """
    none = no_effect_variables(prob)
    fixed = {j: float(np.clip(prob.z0[j], 0.0, 1.0)) for j in none}
    sol = prob.solve(fixed=fixed)
    out = OptimisationResult(problem=prob, solution=sol, fixed=fixed, no_effect=none)
    if not sol.success:
        return out
    out.kkt = kkt_residual(prob, sol.w, fixed=list(fixed))
    active = [j for j in range(prob.n) if j not in fixed]
    if grid_per_axis and active:
        out.grid = grid(prob, active, sol.z, grid_per_axis)
    if starts:
        out.starts = multistart(prob, starts, fixed)
    return out
