"""Design optimisation of the pump with IPOPT on the symbolic model, and the proof of each optimum.

Rooms:

* :mod:`.design` -- :class:`Variable` and the design map ``z -> p``;
* :mod:`.objectives` -- :class:`Objective`, the quantity Functions and the band measures;
* :mod:`.constraints` -- the resonance (LDL^T with slack) and sag constraints;
* :mod:`.options` -- the solver options as a pure function;
* :mod:`.problem` -- the NLP builder (:func:`build_problem`, :class:`Problem`);
* :mod:`.feasibility` -- each constraint's best case over the box, before solving;
* :mod:`.verify` -- grid, multistart, KKT residual, scipy cross-check; :mod:`.grid_plan` --
  the points they evaluate (Sobol, Halton, the budgeted grid);
* :mod:`.robust` -- the sample-average problem over production scatter; :mod:`.robust_check`
  -- its independent Monte Carlo check;
* :mod:`.sensitivity` -- the envelope-theorem derivatives of the optimum;
* :mod:`.result` -- :func:`optimise` and :class:`OptimisationResult`.

Examples
--------
>>> from pathlib import Path
>>> from casadi_model.loader import load_pump
>>> pump = load_pump(Path(__file__).parents[2] / "studies" / "pumps" / "baseline.yaml")
>>> v = Variable("suspension", "kzz", 3700.0, 18700.0)
>>> prob = build_problem(pump, [v], Objective("paper_total_J"))
>>> sol = prob.solve()
>>> sol.success, round(sol.values[0]), round(sol.objective, 4)
(True, 18700, 0.2454)
"""

from .constraints import ResonanceConstraint, SagConstraint
from .design import Variable
from .feasibility import BestCase, bound_infeasibility
from .objectives import Objective, objective_at, quantity_function
from .options import EXPAND_MAX_SPEEDS, IPOPT_OPTIONS, SQP_OPTIONS, solver_options
from .problem import Problem, Solution, build_problem
from .result import OptimisationResult, optimise
from .sensitivity import SENSITIVITY_PARAMETERS, Sensitivity, sensitivity
from .verify import (
    ACTIVE_TOL,
    GridCheck,
    ScipyCheck,
    curve,
    feasible_mask,
    grid_check,
    halton_points,
    kkt_residual,
    multistart,
    no_effect_variables,
    resonance_check,
    scipy_check,
    sobol_points,
)

__all__ = [
    "ACTIVE_TOL",
    "EXPAND_MAX_SPEEDS",
    "IPOPT_OPTIONS",
    "SENSITIVITY_PARAMETERS",
    "SQP_OPTIONS",
    "BestCase",
    "GridCheck",
    "Objective",
    "OptimisationResult",
    "Problem",
    "ResonanceConstraint",
    "SagConstraint",
    "ScipyCheck",
    "Sensitivity",
    "Solution",
    "Variable",
    "bound_infeasibility",
    "build_problem",
    "curve",
    "feasible_mask",
    "grid_check",
    "kkt_residual",
    "multistart",
    "no_effect_variables",
    "objective_at",
    "optimise",
    "quantity_function",
    "resonance_check",
    "scipy_check",
    "sensitivity",
    "halton_points",
    "sobol_points",
    "solver_options",
]
