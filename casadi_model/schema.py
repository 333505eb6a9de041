"""The JSON Schema of pump and study files: its pieces (used by every runner's settings) and
the exported documents (``casadi-model schema``).

The schema is the one files are validated against, so an editor that completes and checks
keys from it agrees with ``casadi-model check``. Each number carries ``x-expected``, the
wording of the one-line error message.

Examples
--------
>>> s = pump_file_schema()
>>> s["$schema"], s["required"][:2]
('https://json-schema.org/draft/2020-12/schema', ['mass', 'gravity'])
"""

from __future__ import annotations

import copy

from .pump import INERTIA_KEYS, RIGIDITY_KEYS

DIALECT = "https://json-schema.org/draft/2020-12/schema"


def number_schema(expected=None, **bounds):
    """JSON Schema of a number with bounds; ``expected`` is the wording of error messages."""
    s = {"type": "number", **bounds}
    if expected:
        s["x-expected"] = expected
    return s


def object_schema(properties, required=(), **extra):
    """JSON Schema of a mapping with exactly these ``properties`` (unknown keys refused)."""
    return {"type": "object", "additionalProperties": False, "properties": properties,
            "required": list(required), **extra}


FINITE = number_schema()
NONNEG = number_schema(minimum=0)
POSITIVE = number_schema(exclusiveMinimum=0)
LENGTH_M = number_schema("a length in metres with |value| < 1 (SI: metres, not mm)",
                minimum=-1, maximum=1)
STIFFNESS = number_schema("a stiffness >= 0 in N/m or N m/rad", minimum=0, maximum=1e9)
MODULUS_PA = number_schema("a modulus in Pa between 1e8 and 1e13 (SI: Pa, not N/mm^2)",
                  minimum=1e8, maximum=1e13)

RIGIDITY_SCHEMA = object_schema({k: STIFFNESS for k in RIGIDITY_KEYS}, RIGIDITY_KEYS)
HELICAL_SCHEMA = object_schema(
    {
        "wire_diameter": number_schema("a wire diameter in metres, 0 < d < 0.1", exclusiveMinimum=0,
                              maximum=0.1),
        "mean_radius": number_schema("a mean coil radius in metres, 0 < r < 0.5", exclusiveMinimum=0,
                            maximum=0.5),
        "active_coils": number_schema("a number of active coils > 0", exclusiveMinimum=0),
        "E": MODULUS_PA,
        "G": MODULUS_PA,
        "ktx": STIFFNESS,
        "kty": STIFFNESS,
        "ktz": STIFFNESS,
        # issue 11: geometry of a real coil (E, G, ktx..ktz checked by the loader)
        "free_length": number_schema("a free length in metres, 0 < L0 < 2",
                                     exclusiveMinimum=0, maximum=2),
        "installed_length": number_schema("an installed length in metres, 0 < l < 2",
                                          exclusiveMinimum=0, maximum=2),
        "total_coils": number_schema("a number of total coils > 0", exclusiveMinimum=0),
        "end": {"type": "string", "enum": ["fixed", "hinged"]},
        "model": {"type": "string", "enum": ["paper", "column"]},
        "allowable_stress": number_schema("a stress > 0 in Pa", exclusiveMinimum=0),
        "material": object_schema({
            "E": MODULUS_PA, "G": MODULUS_PA,
            "density": number_schema("a density > 0 in kg/m^3", exclusiveMinimum=0),
            "tensile_strength": number_schema("a tensile strength > 0 in Pa",
                                              exclusiveMinimum=0),
        }, ("E", "G")),
    },
    ("wire_diameter", "mean_radius", "active_coils"),
)
VECTOR3 = {"type": "array", "items": FINITE, "minItems": 3, "maxItems": 3,
           "x-expected": "a list of 3 numbers"}
MOUNT_PROPERTIES = {  # issue 11: orientation and per-spring damping of a spring
    "axis": {**VECTOR3, "x-expected": "a list of 3 numbers [ax, ay, az] (the spring's own z)"},
    "roll_rad": FINITE,
    "rotation": {"type": "array", "items": VECTOR3, "minItems": 3, "maxItems": 3,
                 "x-expected": "a 3x3 rotation (rows of 3 numbers)"},
    "damping": object_schema({
        "loss_factor": number_schema("a loss factor >= 0 and <= 2", minimum=0, maximum=2),
        "c": {"type": "array", "items": NONNEG, "minItems": 6, "maxItems": 6,
              "x-expected": "a list of 6 damping coefficients >= 0 [cxx, cyy, czz, ctx, cty, "
                            "ctz]"},
    }),
}
SPRING_SCHEMA = object_schema(
    {
        "name": {"type": "string", "minLength": 1},
        "group": {"type": "string", "minLength": 1},
        "position": {"type": "array", "items": LENGTH_M, "minItems": 3, "maxItems": 3,
                     "x-expected": "a list of 3 coordinates [x, y, z] in metres"},
        "rigidity": RIGIDITY_SCHEMA,
        "helical": HELICAL_SCHEMA,
        "note": {"type": "string"},
        **MOUNT_PROPERTIES,
    },
    ("name", "position"),
    oneOf=[{"required": ["rigidity"]}, {"required": ["helical"]}],
)
INERTIA_SCHEMA = object_schema(
    {"Ixx": POSITIVE, "Iyy": POSITIVE, "Izz": POSITIVE, "Ixy": FINITE, "Ixz": FINITE,
     "Iyz": FINITE},
    INERTIA_KEYS,
)
MASS_SCHEMA = object_schema(
    {
        "m": number_schema("a mass > 0 in kg", exclusiveMinimum=0),
        "inertia": INERTIA_SCHEMA,
        "matrix": {"type": "array", "minItems": 6, "maxItems": 6, "x-expected": "a 6x6 matrix",
                   "items": {"type": "array", "minItems": 6, "maxItems": 6, "items": FINITE,
                             "x-expected": "a row of 6 numbers"}},
    },
    oneOf=[{"required": ["m", "inertia"]}, {"required": ["matrix"]}],
)
HARMONICS_SCHEMA = {"type": "array", "items": {"type": "integer", "enum": [1, 2]},
                    "minItems": 1, "maxItems": 2, "uniqueItems": True,
                    "x-expected": "a list of harmonics drawn from [1, 2]"}
LOAD_SCHEMA = object_schema(  # issue 11: an extra harmonic load
    {
        "harmonic": {"type": "integer", "minimum": 1, "maximum": 50},
        "force_N": {**VECTOR3, "x-expected": "a list of 3 force components in N"},
        "moment_Nm": {**VECTOR3, "x-expected": "a list of 3 moment components in N m"},
        "point_m": {"type": "array", "items": LENGTH_M, "minItems": 3, "maxItems": 3,
                    "x-expected": "a list of 3 coordinates [x, y, z] in metres"},
        "phase_rad": FINITE,
        "note": {"type": "string"},
    },
    ("harmonic",),
)
LOAD_PROPERTIES = {
    "loads": {"type": "array", "items": LOAD_SCHEMA, "x-expected": "a list of loads"},
    "slider_crank": {"type": "boolean"},
}
EXCITATION_SCHEMA = object_schema(
    {
        "speed": number_schema("a crank speed in rad/s, 0 <= speed <= 1e5", minimum=0, maximum=1e5),
        "reciprocating_mass": number_schema("a mass >= 0 in kg", minimum=0),
        "crank_radius": number_schema("a crank radius in metres, 0 < R < 1", exclusiveMinimum=0,
                             exclusiveMaximum=1),
        "rod_length": number_schema("a rod length in metres, 0 < L < 10", exclusiveMinimum=0,
                           exclusiveMaximum=10),
        "cylinder_offset": LENGTH_M,
        "harmonics": HARMONICS_SCHEMA,
        **LOAD_PROPERTIES,
    },
    ("speed", "reciprocating_mass", "crank_radius", "rod_length", "cylinder_offset", "harmonics"),
)
PUMP_SCHEMA = object_schema(
    {
        "mass": MASS_SCHEMA,
        "gravity": number_schema("a gravitational acceleration >= 0 in m/s^2", minimum=0, maximum=1e3),
        "springs": {"type": "array", "items": SPRING_SCHEMA, "minItems": 1,
                    "x-expected": "a list of springs"},
        "excitation": EXCITATION_SCHEMA,
        "provenance": {"type": "object", "additionalProperties": {"type": "string"},
                       "x-expected": "a mapping of key to text"},
    },
    ("mass", "gravity", "springs", "excitation"),
)
VARIANT_SCHEMA = object_schema(
    {
        "name": {"type": "string", "minLength": 1},
        "target": {"type": "string", "minLength": 1},
        "rigidity": object_schema({k: STIFFNESS for k in RIGIDITY_KEYS}),
        "position": {"type": "array", "items": LENGTH_M, "minItems": 3, "maxItems": 3},
    },
    ("name",),
)
VARIANTS_SCHEMA = {"type": "array", "items": VARIANT_SCHEMA, "minItems": 1,
                   "x-expected": "a list of variants {name, target, rigidity}"}
SPEEDS_SCHEMA = object_schema(
    {"start_rad_s": NONNEG, "stop_rad_s": POSITIVE,
     "count": {"type": "integer", "minimum": 1, "maximum": 10_000_000}},
    ("start_rad_s", "stop_rad_s", "count"),
)
COMMON_STUDY_PROPERTIES = {
    "kind": {"type": "string"},
    "title": {"type": "string", "minLength": 1},
    "reproduces": {"type": "string"},
    "description": {"type": "string"},
    "pump": {"type": ["string", "object"], "x-expected": "a pump file path or a pump mapping"},
}




def pump_file_schema() -> dict:
    """JSON Schema of a pump file."""
    return {"$schema": DIALECT, "title": "casadi-model pump file", **copy.deepcopy(PUMP_SCHEMA)}
