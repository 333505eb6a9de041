"""The keys of ``kind: springs`` (JSON Schema of its settings; run by :mod:`casadi_model.studies.springs`)."""

from __future__ import annotations

from ..schema import HELICAL_SCHEMA, number_schema

SETTINGS = {
    "helical": HELICAL_SCHEMA,
    "reciprocating_parts": {
        "type": "object",
        "x-expected": "a mapping of part name to mass (kg)",
        "additionalProperties": number_schema("a mass >= 0 in kg", "kg", minimum=0),
    },
}
REQUIRED = ["helical"]
