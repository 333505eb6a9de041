"""JSON Schema export of the study and pump file formats (``casadi-model schema``).

The schema is the one :mod:`casadi_model.validation` checks files against, so an editor
that completes and checks keys from it agrees with ``casadi-model check``.

Examples
--------
>>> s = study_file_schema()
>>> s["$schema"], sorted(s["properties"]["kind"]["enum"])[:2]
('https://json-schema.org/draft/2020-12/schema', ['calibrate', 'modal'])
"""

from __future__ import annotations

import copy

from .config import COMMON_STUDY_PROPERTIES, PUMP_SCHEMA

DIALECT = "https://json-schema.org/draft/2020-12/schema"


def pump_file_schema() -> dict:
    """JSON Schema of a pump file."""
    return {"$schema": DIALECT, "title": "casadi-model pump file", **copy.deepcopy(PUMP_SCHEMA)}


def study_file_schema() -> dict:
    """JSON Schema of a study file: common keys plus, per ``kind``, that kind's keys."""
    from .studies import kind_schema, known_kinds

    common = copy.deepcopy(COMMON_STUDY_PROPERTIES)
    common["pump"] = {"oneOf": [{"type": "string"}, copy.deepcopy(PUMP_SCHEMA)],
                      "description": "pump file path (relative to the study) or inline pump"}
    kinds = known_kinds()
    branches = []
    for kind in kinds:
        props, required = kind_schema(kind)
        branches.append({
            "if": {"properties": {"kind": {"const": kind}}},
            "then": {"properties": {**{k: {} for k in common}, **copy.deepcopy(props)},
                     "required": ["kind", "title", "pump", *required],
                     "additionalProperties": False},
        })
    return {
        "$schema": DIALECT,
        "title": "casadi-model study file",
        "type": "object",
        "properties": {**common, "kind": {"type": "string", "enum": kinds}},
        "required": ["kind", "title", "pump"],
        "allOf": branches,
    }
