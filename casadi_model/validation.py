"""Validation of parsed study files against a JSON-Schema subset, with one-line messages.

The schema is plain JSON Schema (draft 2020-12) so that ``casadi-model schema`` can export it
for editors; this walker implements the subset the study format uses and reports the
*first* problem as ``FILE: a.b[i].c: expected X, got Y``. Unknown keys are reported
before missing ones, so a misspelt key is named as such rather than as a missing one.

Supported keywords: ``type`` (one or a list), ``properties``, ``required``,
``additionalProperties: false``, ``items``, ``minItems``, ``maxItems``, ``uniqueItems``,
``minimum``, ``exclusiveMinimum``, ``maximum``, ``exclusiveMaximum``, ``enum``,
``oneOf`` of ``required``-only alternatives, ``minLength``, and the annotation
``x-expected`` (the wording used in messages).

Examples
--------
>>> schema = {"type": "object", "additionalProperties": False, "required": ["m"],
...           "properties": {"m": {"type": "number", "exclusiveMinimum": 0}}}
>>> validate({"m": -1}, schema, "pump.yaml")
Traceback (most recent call last):
...
casadi_model.errors.StudyError: pump.yaml: m: expected a number > 0, got -1
"""

from __future__ import annotations

import math

from .errors import StudyError

_TYPE_WORDS = {
    "object": "a mapping",
    "array": "a list",
    "number": "a number",
    "integer": "an integer",
    "string": "a string",
    "boolean": "true or false",
    "null": "nothing",
}


def _is_type(value, name: str) -> bool:
    if name == "object":
        return isinstance(value, dict)
    if name == "array":
        return isinstance(value, list)
    if name == "number":
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if name == "integer":
        return isinstance(value, int) and not isinstance(value, bool)
    if name == "string":
        return isinstance(value, str)
    if name == "boolean":
        return isinstance(value, bool)
    if name == "null":
        return value is None
    raise ValueError(f"unsupported schema type {name!r}")


def _join(path: str, key) -> str:
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{key}" if path else str(key)


def _number_words(schema: dict) -> str:
    words = "an integer" if schema.get("type") == "integer" else "a number"
    parts = []
    if "exclusiveMinimum" in schema:
        parts.append(f"> {schema['exclusiveMinimum']:g}")
    if "minimum" in schema:
        parts.append(f">= {schema['minimum']:g}")
    if "exclusiveMaximum" in schema:
        parts.append(f"< {schema['exclusiveMaximum']:g}")
    if "maximum" in schema:
        parts.append(f"<= {schema['maximum']:g}")
    return words + (" " + " and ".join(parts) if parts else "")


def expected_words(schema: dict) -> str:
    """The human wording of what ``schema`` accepts (used in error messages)."""
    if "x-expected" in schema:
        return schema["x-expected"]
    if "enum" in schema:
        return "one of " + ", ".join(repr(v) for v in schema["enum"])
    types = schema.get("type")
    if isinstance(types, list):
        return " or ".join(_TYPE_WORDS[t] for t in types)
    if types in ("number", "integer"):
        return _number_words(schema)
    if types == "array" and "minItems" in schema and schema.get("minItems") == schema.get("maxItems"):
        return f"a list of {schema['minItems']}"
    return _TYPE_WORDS.get(types, "a valid value")


def validate(value, schema: dict, file, path: str = "") -> None:
    """Check ``value`` against ``schema``; raise :class:`StudyError` at the first problem.

    Parameters
    ----------
    value : object
        Parsed YAML.
    schema : dict
        JSON-Schema subset (see module docstring).
    file : str or path-like
        File named in the message.
    path : str
        Dotted key path of ``value`` inside the file ("" for the document).
    """
    where = path or "(document)"
    types = schema.get("type")
    if types is not None:
        names = types if isinstance(types, list) else [types]
        if not any(_is_type(value, t) for t in names):
            raise StudyError(file, where, expected_words(schema), value)
    if "enum" in schema and value not in schema["enum"]:
        raise StudyError(file, where, expected_words(schema), value)
    if _is_type(value, "number"):
        _check_number(value, schema, file, where)
    elif isinstance(value, str):
        if len(value) < schema.get("minLength", 0):
            raise StudyError(file, where, "a non-empty string", value)
    elif isinstance(value, list):
        _check_array(value, schema, file, path)
    elif isinstance(value, dict):
        _check_object(value, schema, file, path)


def _check_number(value, schema, file, where):
    if isinstance(value, float) and not math.isfinite(value):
        raise StudyError(file, where, "a finite " + expected_words(schema).removeprefix("a "), value)
    bad = (
        ("exclusiveMinimum" in schema and not value > schema["exclusiveMinimum"])
        or ("minimum" in schema and not value >= schema["minimum"])
        or ("exclusiveMaximum" in schema and not value < schema["exclusiveMaximum"])
        or ("maximum" in schema and not value <= schema["maximum"])
    )
    if bad:
        raise StudyError(file, where, expected_words(schema), value)


def _check_array(value, schema, file, path):
    where = path or "(document)"
    n_min, n_max = schema.get("minItems"), schema.get("maxItems")
    if (n_min is not None and len(value) < n_min) or (n_max is not None and len(value) > n_max):
        if n_min == n_max:
            need = f"a list of {n_min}"
        elif n_max is None:
            need = f"a list of at least {n_min}"
        else:
            need = f"a list of {n_min} to {n_max}"
        raise StudyError(file, where, need, value)
    if schema.get("uniqueItems") and len({repr(v) for v in value}) != len(value):
        raise StudyError(file, where, "a list without repeated entries", value)
    if "items" in schema:
        for i, item in enumerate(value):
            validate(item, schema["items"], file, _join(path, i))


def _check_object(value, schema, file, path):
    props = schema.get("properties", {})
    if schema.get("additionalProperties") is False:
        for key in value:
            if key not in props:
                allowed = ", ".join(sorted(props)) or "no keys"
                raise StudyError(file, _join(path, key), f"a known key ({allowed})", key,
                                 message=f"unknown key; expected one of: {allowed}")
    for key in schema.get("required", []):
        if key not in value:
            raise StudyError(file, _join(path, key), "this key", None,
                             message=f"missing key; expected {expected_words(props.get(key, {}))}")
    if "oneOf" in schema:
        alternatives = [alt.get("required", []) for alt in schema["oneOf"]]
        matches = [alt for alt in alternatives if all(k in value for k in alt)]
        if len(matches) != 1:
            words = " or ".join("{" + ", ".join(alt) + "}" for alt in alternatives)
            present = sorted(k for alt in alternatives for k in alt if k in value)
            raise StudyError(file, path or "(document)", f"exactly one of {words}",
                             None, message=f"expected exactly one of {words}, got "
                             + (", ".join(present) if present else "none of them"))
    for key, item in value.items():
        if key in props:
            validate(item, props[key], file, _join(path, key))
