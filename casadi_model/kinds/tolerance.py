"""The keys of ``kind: tolerance`` (JSON Schema of its settings; run by :mod:`casadi_model.studies.tolerance`)."""

from __future__ import annotations

from ..schema import (
    BUDGET_PROPERTIES,
    SAMPLERS,
    SCATTER_SCHEMA,
    SPEEDS_SCHEMA,
    number_schema,
    object_schema,
)

SETTINGS: dict = {
    "scatter": SCATTER_SCHEMA,
    "samples": {
        "type": "integer",
        "minimum": 1,
        "maximum": 1_000_000_000,
        "x-expected": "a number of samples >= 1",
    },
    "sampler": {"type": "string", "enum": list(SAMPLERS)},
    "seed": {"type": "integer", "minimum": 0},
    "speeds": SPEEDS_SCHEMA,
    "speed": number_schema("a speed in rad/s > 0", "rad/s", exclusiveMinimum=0),
    "margin": number_schema(
        "a relative margin 0 <= margin < 1", "1", minimum=0, exclusiveMaximum=1
    ),
    "sobol_indices": {"type": "boolean"},
    "execution": object_schema(
        {
            "scheduler": {"type": "string", "minLength": 1},
            "workers": {"type": "integer", "minimum": 1, "maximum": 1024},
            "chunk_size": {"type": "integer", "minimum": 1, "maximum": 10_000_000},
            **BUDGET_PROPERTIES,
        }
    ),
}
REQUIRED = ["scatter", "samples", "seed"]
