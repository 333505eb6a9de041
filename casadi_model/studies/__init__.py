"""Study runners: one module per study ``kind``; this module is their registry.

Each runner module defines

* ``SETTINGS``: the JSON-Schema ``properties`` of the keys its study files may set (beyond
  ``kind``, ``title``, ``reproduces``, ``description``, ``pump``);
* ``REQUIRED``: which of them are required;
* ``run(study) -> StudyResult``: pure (no file I/O);
* optionally ``check(study)``: the run-time checks of ``run`` (targets, bounds, resonance)
  without running, used by ``casadi-model check``.

Runner modules are imported on first use, so a command imports only the kinds it runs.

Examples
--------
>>> known_kinds()[:2]
['calibrate', 'modal']
>>> s = study_file_schema()
>>> s["$schema"], sorted(s["properties"]["kind"]["enum"])[:2]
('https://json-schema.org/draft/2020-12/schema', ['calibrate', 'modal'])
"""

from __future__ import annotations

import copy
import importlib

from ..schema import COMMON_STUDY_PROPERTIES, DIALECT, PUMP_SCHEMA

KINDS = {
    "calibrate": "casadi_model.studies.calibrate",
    "modal": "casadi_model.studies.modal",
    "response": "casadi_model.studies.response",
    "time_history": "casadi_model.studies.time_history",
    "transient": "casadi_model.studies.transient",
    "sweep": "casadi_model.studies.sweep",
    "parametric": "casadi_model.studies.parametric",
    "optimise": "casadi_model.studies.optimise",
    "springs": "casadi_model.studies.springs",
    "tolerance": "casadi_model.studies.tolerance",
    "spring_design": "casadi_model.studies.spring_design",
}


def known_kinds() -> list[str]:
    """Names of the study kinds, sorted."""
    return sorted(KINDS)


def runner(kind: str):
    """The runner module of a kind (imported on first use)."""
    return importlib.import_module(KINDS[kind])


def kind_schema(kind: str) -> tuple[dict, list]:
    """``(properties, required)`` of a kind's own study keys."""
    module = runner(kind)
    return dict(module.SETTINGS), list(module.REQUIRED)


def delegated(study):
    """The study as the kind that runs it: a runner may define ``delegate(study)`` returning
    the same study under another kind (``optimise`` on helical geometry variables is run by
    ``spring_design``), or None to run it itself.

    Parameters
    ----------
    study : casadi_model.pump.Study
        A validated study.
    """
    delegate = getattr(runner(study.kind), "delegate", None)
    other = delegate(study) if delegate is not None else None
    return study if other is None else other


def check_study(study) -> str | None:
    """The run-time checks of a study's kind (targets, bounds, resonance, ...) without running.

    Each runner may define ``check(study)``, raising the same errors ``run`` would; what it
    returns (a short detail, e.g. the verification budget) is returned.
    """
    study = delegated(study)
    check = getattr(runner(study.kind), "check", None)
    if check is not None:
        return check(study)
    return None


def run_study(study):
    """Run a validated :class:`~casadi_model.pump.Study` and return its StudyResult."""
    study = delegated(study)
    return runner(study.kind).run(study)


def study_file_schema() -> dict:
    """JSON Schema of a study file: common keys plus, per ``kind``, that kind's keys."""
    common = copy.deepcopy(COMMON_STUDY_PROPERTIES)
    common["pump"] = {
        "oneOf": [{"type": "string"}, copy.deepcopy(PUMP_SCHEMA)],
        "description": "pump file path (relative to the study) or inline pump",
    }
    kinds = known_kinds()
    branches = []
    for kind in kinds:
        props, required = kind_schema(kind)
        branches.append(
            {
                "if": {"properties": {"kind": {"const": kind}}},
                "then": {
                    "properties": {**{k: {} for k in common}, **copy.deepcopy(props)},
                    "required": ["kind", "title", "pump", *required],
                    "additionalProperties": False,
                },
            }
        )
    return {
        "$schema": DIALECT,
        "title": "casadi-model study file",
        "type": "object",
        "properties": {**common, "kind": {"type": "string", "enum": kinds}},
        "required": ["kind", "title", "pump"],
        "allOf": branches,
    }
