"""The keys of ``kind: spring_design`` (JSON Schema of its settings; run by :mod:`casadi_model.studies.spring_design`)."""

from __future__ import annotations

from ..energy import ENERGY_OUTPUTS
from ..schema import (
    GEOMETRY_VARIABLES,
    SPEEDS_SCHEMA,
    SPRING_LIMITS_SCHEMA,
    VARIANT_SCHEMA,
    number_schema,
    object_schema,
)

SETTINGS = {
    "variables": {
        "type": "array",
        "minItems": 1,
        "x-expected": "a list of geometry variables",
        "items": object_schema(
            {
                "target": {"type": "string", "minLength": 1},
                "parameter": {
                    "type": "string",
                    "enum": list(GEOMETRY_VARIABLES),
                },
                "lower": number_schema("a bound (m, a coil count or rad)", "SI"),
                "upper": number_schema("a bound (m, a coil count or rad)", "SI"),
            },
            ("target", "parameter", "lower", "upper"),
        ),
    },
    "objective": {"type": "string", "enum": list(ENERGY_OUTPUTS)},
    "speeds": SPEEDS_SCHEMA,
    "constraints": object_schema(
        {
            "max_sag_m": number_schema("a sag > 0 in metres", "m", exclusiveMinimum=0),
            "spring_design": SPRING_LIMITS_SCHEMA,
        }
    ),
    "reference": VARIANT_SCHEMA,
}
REQUIRED = ["variables", "speeds"]
