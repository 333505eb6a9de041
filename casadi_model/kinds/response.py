"""The keys of ``kind: response`` (JSON Schema of its settings; run by :mod:`casadi_model.studies.response`)."""

from __future__ import annotations

from ..schema import DAMPING_SCHEMA, SPEED_RAD_S

SETTINGS = {
    "speed": SPEED_RAD_S,
    "damping_ratio": DAMPING_SCHEMA,
}
REQUIRED: list = []
