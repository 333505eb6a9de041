"""``kind: optimise`` -- IPOPT design optimisation of spring rigidities and positions, proven.

Study keys
----------
``objective``
    An output of the energy Function: ``paper_total_J`` (the paper's convention),
    ``cycle_mean_total_J``, ``transmitted_force_N``, ... (:data:`casadi_model.energy.ENERGY_OUTPUTS`).
    The mapping form ``{quantity, robust: {scatter, samples, seed, measure, k | q, check}}``
    is robust design: a sample-average approximation over manufacturing scatter
    (:mod:`casadi_model.optimise.robust`), checked by an independent Monte Carlo
    (``robust_check`` in ``summary.json``).
``speed`` / ``speeds`` + ``measure``
    One speed (rad/s; default the pump's ``excitation.speed``) or a band
    ``{start_rad_s, stop_rad_s, count}`` with ``measure: worst | mean``.
``variables``
    ``[{target, parameter, lower, upper, tie}]``: ``parameter`` (``kxx .. rz``) of every spring
    of ``target`` (a spring name or group). Optional ``tie: {key: factor}`` on a rigidity
    variable sets the rigidity ``key`` of the same springs to ``factor x value`` (a helical
    spring: ``{kxx: E/G, kyy: E/G}`` on ``kzz``); a tied key must be another rigidity, not
    also a free variable of those springs, with a factor > 0.
``constraints``
    ``resonance: {band_rad_s: [lo, hi], margin, side: below | above}`` (every natural frequency
    below ``lo / (1 + margin)`` or above ``hi (1 + margin)``), ``max_sag_m`` and
    ``transient: {profile, clearance, damping_ratio, samples, force}``: the clearance during a
    start and stop (keys as in ``kind: transient``; ``samples`` of the exact discretisation,
    default a 0.5 ms step), every output sample of every point's excursion within its gap
    inside the NLP (:mod:`casadi_model.optimise.transient_constraint`), the optimum
    re-simulated with CVODES (``summary.json`` ``transient``); needs ``verification`` off
    (grid 0, multistart 0, scipy false: those checks do not know the clearance).
``verification``
    ``{grid_per_axis, multistart, scipy, budget}`` (defaults 21, 8, true, 50000): the grid
    runs within ``budget`` evaluations (points x speeds), coarser up to 3 variables, a Halton
    sample above (:func:`casadi_model.optimise.verify.grid_plan`).
``curves``
    ``[{variable: "<target>.<parameter>", points}]``: objective against one variable, the others
    at the optimum (Figs. 13-14).
``compare``
    Alternative objectives ``[{name, objective, speed | speeds, measure}]``, each optimised over
    the same variables and tabulated against the paper's design (beyond the paper).
``paper_design``
    ``[{variable, value}]``: the design the paper recommends (other variables at the pump's
    values), judged under every ``compare`` objective (default: the IPOPT optimum of
    ``objective``).
``levers``
    ``[{target, parameter, value}]``: one-at-a-time changes of the pump (nothing re-optimised,
    no ties applied), each judged under the study's objective and every ``compare`` objective
    (``levers.csv``): which rigidity actually moves the objective.
``sensitivity``
    true: derivatives of the optimal objective with respect to the mass, inertia and excitation data.
``paper``
    ``opt1`` or ``opt2``: which published optimisation ``paper_comparison.csv`` compares with.
``solver``
    ``{method, max_iter, tol}``: ``method`` ``ipopt`` (default) or ``sqpmethod`` (CasADi SQP
    with the qrqp QP solver: faster on tiny problems, see ``benchmarks/bench_optimise.py``);
    ``max_iter`` and ``tol`` override the solver's options; ``formulation`` ``lifted`` (the
    amplitudes as NLP variables, the equations of motion as equality constraints, one block
    per speed) or ``condensed`` (the objective through the symbolic solve); default lifted up
    to 64 speeds, condensed above (the faster one,
    :func:`casadi_model.optimise.options.default_formulation`). Both give the same optimum.

Outputs: ``summary.json`` (``optimum``, ``verification``, and per feature blocks),
``variables.csv``, ``curve_*.csv`` with ``curve_*.png``, ``alternatives.csv`` / ``.png``,
``sensitivity.csv`` / ``.png``, ``frequencies.csv``, ``paper_comparison.csv``, ``ipopt.log``
and ``notes.md``. A failed solve gives ``exit_status`` 3, ``success: false``, the status and
the log, and no optimum. A constraint that no design within the variable bounds can meet (its
best case over the box, evaluated before solving) is a one-line ``StudyError`` naming the
constraint, its best value and the limit (exit 2; ``casadi-model check`` reports it too).

Layout: this module holds the schema and the runner; the settings are read by
:mod:`casadi_model.optimise.settings`, the numbers computed by
:mod:`casadi_model.optimise.computation`, the figures drawn by
:mod:`casadi_model.optimise.figures` and the notes written by :mod:`casadi_model.notes.optimise`.
"""

from __future__ import annotations

from ..energy import ENERGY_OUTPUTS
from ..errors import StudyError
from ..notes import optimise as notes
from ..optimise.computation import OptimiseRun, compute, summary_of, tables_of
from ..optimise.figures import figures_of
from ..optimise.robust import build_for
from ..optimise.settings import settings_from
from ..pump import SPRING_PARAMETERS, Study
from ..results import StudyResult
from ..schema import (
    CLEARANCE_SCHEMA,
    DAMPING_SCHEMA,
    GEOMETRY_VARIABLES,
    PROFILE_SCHEMA,
    SCATTER_SCHEMA,
    SPEEDS_SCHEMA,
    SPRING_LIMITS_SCHEMA,
    number_schema,
    object_schema,
    unit_from_schema,
)

OBJECTIVE_SCHEMA = {
    "type": "string",
    "enum": list(ENERGY_OUTPUTS),
    "x-expected": "one of " + ", ".join(ENERGY_OUTPUTS),
}
ROBUST_SCHEMA = object_schema(
    {  # objective: {quantity, robust}: casadi_model.optimise.robust
        "scatter": SCATTER_SCHEMA,
        "samples": {
            "type": "integer",
            "minimum": 2,
            "maximum": 4096,
            "x-expected": "a number of SAA samples >= 2",
        },
        "seed": {"type": "integer", "minimum": 0},
        "measure": {"type": "string", "enum": ["mean_plus_k_sd", "quantile", "worst"]},
        "k": number_schema("k >= 0", "1", minimum=0, maximum=100),
        "q": number_schema("a probability in (0, 1)", "1", exclusiveMinimum=0, exclusiveMaximum=1),
        "check": object_schema(
            {
                "samples": {
                    "type": "integer",
                    "minimum": 100000,
                    "maximum": 100_000_000,
                    "x-expected": "a Monte Carlo of >= 100000 samples",
                },
                "seed": {"type": "integer", "minimum": 0},
            }
        ),
    },
    ("scatter", "samples"),
)
OBJECTIVE_MAPPING_SCHEMA = object_schema(
    {"quantity": OBJECTIVE_SCHEMA, "robust": ROBUST_SCHEMA}, ("quantity",)
)
MEASURE_SCHEMA = {"type": "string", "enum": ["worst", "mean"]}
SPEED_SCHEMA = number_schema("a speed in rad/s > 0", "rad/s", exclusiveMinimum=0, maximum=1e5)
VARIABLE_SCHEMA = object_schema(
    {
        "target": {"type": "string", "minLength": 1},
        "parameter": {"type": "string", "enum": list(SPRING_PARAMETERS + GEOMETRY_VARIABLES)},
        "lower": unit_from_schema("parameter"),
        "upper": unit_from_schema("parameter"),
        "tie": {
            "type": "object",
            "minProperties": 1,
            "additionalProperties": number_schema("a factor > 0", "1"),
            "x-expected": "{rigidity key: factor > 0}, e.g. {kxx: 2.6087, kyy: 2.6087}",
        },
    },
    ("target", "parameter", "lower", "upper"),
)
SETTINGS = {
    "objective": {
        "if": {"type": "string"},
        "then": OBJECTIVE_SCHEMA,
        "else": OBJECTIVE_MAPPING_SCHEMA,
    },
    "speed": SPEED_SCHEMA,
    "speeds": SPEEDS_SCHEMA,
    "measure": MEASURE_SCHEMA,
    "variables": {
        "type": "array",
        "items": VARIABLE_SCHEMA,
        "minItems": 1,
        "maxItems": 20,
        "x-expected": "a list of {target, parameter, lower, upper}",
    },
    "constraints": object_schema(
        {
            "resonance": object_schema(
                {
                    "band_rad_s": {
                        "type": "array",
                        "items": number_schema(unit="rad/s", minimum=0),
                        "minItems": 2,
                        "maxItems": 2,
                        "x-expected": "[lower, upper] in rad/s",
                    },
                    "margin": number_schema("a relative margin >= 0", "1", minimum=0, maximum=10),
                    "side": {"type": "string", "enum": ["below", "above"]},
                },
                ("band_rad_s", "side"),
            ),
            "max_sag_m": number_schema(
                "a sag limit in metres > 0", "m", exclusiveMinimum=0, maximum=1
            ),
            "spring_design": SPRING_LIMITS_SCHEMA,  # geometry variables only (kind spring_design)
            "transient": object_schema(
                {  # the clearance during a start and stop
                    "profile": PROFILE_SCHEMA,
                    "damping_ratio": DAMPING_SCHEMA,
                    "force": {"type": "string", "enum": ["exact", "harmonics"]},
                    "clearance": {**CLEARANCE_SCHEMA, "minItems": 1},
                    "samples": {"type": "integer", "minimum": 3, "maximum": 200_001},
                },
                ("profile", "clearance"),
            ),
        }
    ),
    "verification": object_schema(
        {
            "grid_per_axis": {"type": "integer", "minimum": 0, "maximum": 2001},
            "multistart": {"type": "integer", "minimum": 0, "maximum": 256},
            "scipy": {"type": "boolean"},
            "budget": {
                "type": "integer",
                "minimum": 1,
                "maximum": 10**10,
                "x-expected": "evaluations (grid points x speeds) the proof may use",
            },
        }
    ),
    "curves": {
        "type": "array",
        "minItems": 1,
        "items": object_schema(
            {
                "variable": {"type": "string", "minLength": 1},
                "points": {"type": "integer", "minimum": 3, "maximum": 100000},
            },
            ("variable",),
        ),
    },
    "compare": {
        "type": "array",
        "minItems": 1,
        "items": object_schema(
            {
                "name": {"type": "string", "minLength": 1},
                "objective": OBJECTIVE_SCHEMA,
                "speed": SPEED_SCHEMA,
                "speeds": SPEEDS_SCHEMA,
                "measure": MEASURE_SCHEMA,
            },
            ("name", "objective"),
        ),
    },
    "paper_design": {
        "type": "array",
        "minItems": 1,
        "items": object_schema(
            {"variable": {"type": "string", "minLength": 1}, "value": unit_from_schema("variable")},
            ("variable", "value"),
        ),
        "x-expected": "a list of {variable, value}: the paper's recommended design",
    },
    "levers": {
        "type": "array",
        "minItems": 1,
        "items": object_schema(
            {
                "target": {"type": "string", "minLength": 1},
                "parameter": {"type": "string", "enum": list(SPRING_PARAMETERS)},
                "value": unit_from_schema("parameter"),
            },
            ("target", "parameter", "value"),
        ),
        "x-expected": "a list of {target, parameter, value}: one-at-a-time pump changes",
    },
    "sensitivity": {"type": "boolean"},
    "paper": {"type": "string", "enum": ["opt1", "opt2"]},
    "solver": object_schema(
        {
            "method": {"type": "string", "enum": ["ipopt", "sqpmethod"]},
            "formulation": {"type": "string", "enum": ["lifted", "condensed"]},
            "max_iter": {"type": "integer", "minimum": 0, "maximum": 100000},
            "tol": number_schema(unit="1", exclusiveMinimum=0, maximum=1),
        }
    ),
}
REQUIRED = ["objective", "variables"]


#: What kind spring_design understands of an optimise study on geometry variables.
GEOMETRY_STUDY_KEYS = {"objective", "speeds", "measure", "variables", "constraints"}


def delegate(study: Study) -> Study | None:
    """An optimise study whose variables are helical geometry or mount angles
    (``wire_diameter``, ``mean_radius``, ``active_coils``, ``tilt_rad``, ...) is run by kind
    ``spring_design`` (the rigidities follow the geometry there, under the spring maker's
    limits); None for every other study. Keys that kind does not take are refused.

    Parameters
    ----------
    study : Study
        A validated optimise study.

    Raises
    ------
    StudyError
        Geometry and rigidity/position variables mixed, or a key spring_design cannot honour.
    """
    variables = study.settings["variables"]
    geometry = [v["parameter"] in GEOMETRY_VARIABLES for v in variables]
    if not any(geometry):
        return None
    if not all(geometry):
        k = geometry.index(False)
        raise StudyError(
            study.source,
            f"variables[{k}].parameter",
            "",
            variables[k]["parameter"],
            message="expected geometry variables only (wire_diameter, mean_radius, "
            "active_coils, tilt_rad, azimuth_rad, roll_rad) once one is given: "
            f"got {variables[k]['parameter']!r} beside them",
        )
    settings = dict(study.settings)
    for key in sorted(settings):
        if key not in GEOMETRY_STUDY_KEYS:
            raise StudyError(
                study.source,
                key,
                "",
                None,
                message="not available with geometry "
                "variables (they are solved as kind spring_design, which takes "
                "objective, speeds, measure: worst, variables, constraints)",
            )
    for k, v in enumerate(variables):
        if "tie" in v:
            raise StudyError(
                study.source,
                f"variables[{k}].tie",
                "",
                None,
                message="no tie on a geometry variable: the rigidities follow the geometry",
            )
    for key in settings.get("constraints", {}):
        if key not in ("max_sag_m", "spring_design"):
            raise StudyError(
                study.source,
                f"constraints.{key}",
                "",
                None,
                message="not available with geometry variables (max_sag_m, spring_design are)",
            )
    if settings.pop("measure", "worst") != "worst":
        raise StudyError(
            study.source,
            "measure",
            "worst (the band-worst objective of geometry variables)",
            study.settings["measure"],
        )
    if "speeds" not in settings:
        raise StudyError(
            study.source,
            "speeds",
            "this key",
            None,
            message="missing key; geometry variables are designed over a band of speeds",
        )
    from dataclasses import replace

    return replace(study, kind="spring_design", settings=settings)


def check(study: Study) -> None:
    """Run-time checks without solving: variables (targets, bounds, ties), objective,
    constraints (and whether the bounds let each be met), levers, curves, the reference design.

    Returns the verification the study asks for (``grid: ... (budget N)``), which
    ``casadi-model check`` prints."""
    from ..optimise.verify import grid_plan

    st = settings_from(study)
    ver = st.verification
    speeds = len(st.objective.speeds) or 1
    plan = grid_plan(len(st.variables), ver["grid_per_axis"], speeds, ver["budget"])
    if not ver["grid_per_axis"]:
        return f"verification without grid (budget {ver['budget']} evaluations)"
    return (
        f"verification budget {ver['budget']} evaluations, grid {ver['grid_per_axis']} per "
        f"axis x {speeds} speed(s) over the variables with an effect; with all "
        f"{len(st.variables)}: {plan.describe().split(' (budget')[0]}"
    )


def run(study: Study) -> StudyResult:
    """Optimise, verify and tabulate one ``optimise`` study."""
    st = settings_from(study)
    prob = build_for(
        study.pump,
        st.variables,
        st.objective,
        st.resonance,
        st.sag,
        st.solver,
        st.method,
        st.transient,
    )
    try:
        return result_of(compute(study, st, prob))
    finally:
        prob.close()


def result_of(run: OptimiseRun) -> StudyResult:
    """The ``StudyResult`` of a computed run: summary, tables, figures, notes and the log."""
    prob, sol = run.problem, run.result.solution
    log_name = "ipopt.log" if prob.method == "ipopt" else f"{prob.method}.log"
    texts = {log_name: sol.log}
    summary = summary_of(run)
    if not run.result.success:
        texts["notes.md"] = notes.failure_text(
            run.study.title, prob.method, sol.status, sol.iterations, log_name
        )
        return StudyResult(summary=summary, texts=texts, exit_status=3)
    texts["notes.md"] = notes.render(run)
    return StudyResult(summary=summary, tables=tables_of(run), figures=figures_of(run), texts=texts)
