"""The study kinds and the keys each takes: the registry the loader validates study files with.

One module per ``kind`` holds the JSON-Schema ``properties`` of the keys its study files may
set (``SETTINGS``, beyond ``kind``, ``title``, ``reproduces``, ``description``, ``pump``) and
which of them are required (``REQUIRED``). These modules hold schema only: the loader reads them
without importing any runner, so loading a study never reaches the code that runs it (the
runners, :mod:`casadi_model.studies`, import the loader). A kind's runner is
``casadi_model.studies.<kind>``.

Examples
--------
>>> known_kinds()[:3]
['calibrate', 'frf', 'modal']
>>> props, required = kind_schema("sweep")
>>> sorted(props)[:3], required
(['damping_ratio', 'output', 'paper_figures'], ['speeds'])
>>> s = study_file_schema()
>>> s["$schema"], sorted(s["properties"]["kind"]["enum"])[:2]
('https://json-schema.org/draft/2020-12/schema', ['calibrate', 'frf'])
"""

from __future__ import annotations

import copy
import importlib

from ..schema import COMMON_STUDY_PROPERTIES, DIALECT, PUMP_SCHEMA

#: kind -> the module of its keys (imported on first use; strings, resolved by the import test)
SCHEMAS = {
    "calibrate": "casadi_model.kinds.calibrate",
    "modal": "casadi_model.kinds.modal",
    "response": "casadi_model.kinds.response",
    "time_history": "casadi_model.kinds.time_history",
    "transient": "casadi_model.kinds.transient",
    "sweep": "casadi_model.kinds.sweep",
    "parametric": "casadi_model.kinds.parametric",
    "optimise": "casadi_model.kinds.optimise",
    "springs": "casadi_model.kinds.springs",
    "tolerance": "casadi_model.kinds.tolerance",
    "spring_design": "casadi_model.kinds.spring_design",
    "pareto": "casadi_model.kinds.pareto",
    "frf": "casadi_model.kinds.frf",
    "solution_space": "casadi_model.kinds.solution_space",
    "update": "casadi_model.kinds.update",
}


def known_kinds() -> list[str]:
    """Names of the study kinds, sorted.

    Returns
    -------
    list of str
    """
    return sorted(SCHEMAS)


def kind_schema(kind: str) -> tuple[dict, list]:
    """A kind's own study keys.

    Parameters
    ----------
    kind : str
        One of :func:`known_kinds`.

    Returns
    -------
    properties : dict
        JSON-Schema ``properties`` of the kind's keys.
    required : list of str
        The keys a study of the kind must give.
    """
    module = importlib.import_module(SCHEMAS[kind])
    return dict(module.SETTINGS), list(module.REQUIRED)


def study_file_schema() -> dict:
    """JSON Schema of a study file: common keys plus, per ``kind``, that kind's keys.

    Returns
    -------
    dict
        A JSON Schema (draft 2020-12) document, as ``casadi-model schema`` prints it.
    """
    common = copy.deepcopy(COMMON_STUDY_PROPERTIES)
    common["execution"] = {"type": "object"}  # its keys per kind, below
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
                    "properties": {
                        **{k: {} for k in common},
                        "execution": copy.deepcopy(COMMON_STUDY_PROPERTIES["execution"]),
                        **copy.deepcopy(props),  # a batch kind's own execution keys
                    },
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
