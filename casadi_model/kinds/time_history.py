"""The keys of ``kind: time_history`` (JSON Schema of its settings; run by :mod:`casadi_model.studies.time_history`)."""

from __future__ import annotations

from ..schema import INTEGRATOR_TOLERANCES_SCHEMA, number_schema, object_schema

SETTINGS = {
    "window": object_schema(
        {
            "t_end_s": number_schema(
                "a window length in s, 0 < t_end <= 100", "s", exclusiveMinimum=0, maximum=100
            ),
            "samples": {"type": "integer", "minimum": 2, "maximum": 1_000_000},
        },
        ("t_end_s", "samples"),
    ),
    "tolerances": INTEGRATOR_TOLERANCES_SCHEMA,
}
REQUIRED = ["window"]
