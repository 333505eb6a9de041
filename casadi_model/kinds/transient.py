"""The keys of ``kind: transient`` (JSON Schema of its settings; run by :mod:`casadi_model.studies.transient`)."""

from __future__ import annotations

from ..schema import (
    CLEARANCE_SCHEMA,
    INTEGRATOR_TOLERANCES_SCHEMA,
    PROFILE_SCHEMA,
    number_schema,
)

#: How the piston force is modelled, and where the pump starts from.
FORCE_MODELS = ("exact", "harmonics")
INITIAL_STATES = ("static", "unloaded")

SETTINGS = {
    "profile": PROFILE_SCHEMA,
    "samples": {"type": "integer", "minimum": 2, "maximum": 1_000_000},
    "damping_ratio": number_schema(
        "a modal damping ratio 0 <= zeta < 1", "1", minimum=0, exclusiveMaximum=1
    ),
    "force": {"type": "string", "enum": list(FORCE_MODELS)},
    "initial": {"type": "string", "enum": list(INITIAL_STATES)},
    "tolerances": INTEGRATOR_TOLERANCES_SCHEMA,
    "clearance": CLEARANCE_SCHEMA,
}
REQUIRED = ["profile", "samples"]
