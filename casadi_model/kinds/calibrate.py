"""The keys of ``kind: calibrate`` (JSON Schema of its settings; run by :mod:`casadi_model.studies.calibrate`)."""

from __future__ import annotations

from ..schema import number_schema

SETTINGS = {
    "corners": {"type": "string", "minLength": 1},
    "centre": {"type": "string", "minLength": 1},
    "ixx_starts": {
        "type": "array",
        "minItems": 1,
        "maxItems": 6,
        "items": number_schema(
            "an inertia > 0 in kg m^2", "kg*m^2", exclusiveMinimum=0, maximum=10
        ),
    },
}
REQUIRED: list = []
