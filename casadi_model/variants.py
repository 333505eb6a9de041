"""A study's ``variants``: changes of rigidity, position, helical geometry and mount orientation.

:func:`apply_variant` is what the sweep and parametric kinds (and :func:`casadi_model.api.sweep`)
apply to each variant. Rigidity and position changes go through
:meth:`casadi_model.pump.Pump.with_changes` (:func:`casadi_model.checks.apply_variant`); this
module adds, for every spring of the variant's ``target``:

* ``helical: {...}``: geometry keys (``wire_diameter``, ``mean_radius``, ``active_coils``,
  ``free_length``, ``installed_length``, ``model``, ``end``, ``total_coils``, ``material``, ...)
  merged into the spring's own ``helical`` (a spring given by ``rigidity`` needs a complete one);
  its rigidities are then recomputed from the geometry, as the loader does (paper rule, or the
  column model at the installed height under its share of the weight);
* ``axis: [ax, ay, az]`` and ``roll_rad``: the spring's own z axis and roll, as in a pump file;
* ``tilt_towards_centre_rad``: the axis tilted from pump z by this angle in the vertical plane
  through the spring and the centre of mass, its pump end leaning towards the centre (azimuth
  ``atan2(-ry, -rx)`` from the spring's position); ``roll_rad`` may go with it.

Python loads no study here: this module sits above the loader (it uses the loader's helical
checks), and nothing below imports it, so the package keeps no import cycle.

Examples
--------
>>> from pathlib import Path
>>> from casadi_model.loader import load_pump
>>> pump = load_pump(Path(__file__).parents[1] / "studies" / "pumps" / "baseline_column.yaml")
>>> thin = apply_variant(pump, {"name": "thin", "target": "suspension",
...                             "helical": {"wire_diameter": 0.0017}}, "s.yaml", "variants[0]")
>>> round(thin.springs[0].rigidity.kzz / pump.springs[0].rigidity.kzz, 4)  # (1.7/1.8781)^4
0.6713
>>> lean = apply_variant(pump, {"name": "lean", "target": "spring1",
...                             "tilt_towards_centre_rad": 0.2618}, "s.yaml", "variants[1]")
>>> [round(v, 4) for v in lean.springs[0].orientation]
[0.2618, -2.3274, 0.0]
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from .checks import apply_variant as apply_rigidity_position
from .checks import check_held
from .errors import StudyError
from .loader import helical_from_mapping, helical_rigidity, resolve_column_springs
from .pump import Pump
from .springs import angles_from_axis

MOUNT_KEYS = ("axis", "roll_rad", "tilt_towards_centre_rad")
DERIVED_HELICAL_KEYS = ("axial_load_N", "installed_length_given")


def apply_variant(pump: Pump, variant: dict, file, key: str) -> Pump:
    """Apply one variant (see module docstring); a bad one is a one-line StudyError.

    Parameters
    ----------
    pump : Pump
    variant : dict
        ``{name, target, rigidity, position, helical, axis, roll_rad,
        tilt_towards_centre_rad}`` (SI, schema-validated).
    file, key : str
        Where the variant comes from (for the message).
    """
    changes = [k for k in ("helical",) + MOUNT_KEYS if k in variant]
    if not changes:
        return apply_rigidity_position(pump, variant, file, key)
    if "target" not in variant:
        raise StudyError(
            file,
            key + ".target",
            "a spring name or group",
            None,
            message="missing key; expected a spring name or group to apply "
            + ", ".join(changes)
            + " to",
        )
    if variant["target"] not in pump.targets():
        raise StudyError(
            file, key + ".target", "one of " + ", ".join(pump.targets()), variant["target"]
        )
    if "axis" in variant and "tilt_towards_centre_rad" in variant:
        raise StudyError(
            file,
            key + ".tilt_towards_centre_rad",
            "either axis or tilt_towards_centre_rad, not both",
            None,
            message="expected either axis or tilt_towards_centre_rad, not both",
        )
    base = {k: v for k, v in variant.items() if k not in ("helical",) + MOUNT_KEYS}
    pump = (
        apply_rigidity_position(pump, base, file, key)
        if "target" in base and ("rigidity" in base or "position" in base)
        else pump
    )
    idx = set(pump.select(variant["target"]))
    springs = list(pump.springs)
    for i in sorted(idx):
        s = springs[i]
        if "helical" in variant:
            s = _with_helical(s, variant["helical"], file, f"{key}.helical")
        if any(k in variant for k in MOUNT_KEYS):
            s = replace(s, orientation=_orientation(s, variant, file, key))
        springs[i] = s
    changed = resolve_column_springs(replace(pump, springs=tuple(springs)), file, key)
    check_held(changed, file, key)
    return changed


def _with_helical(spring, change: dict, file, key: str):
    """The spring with ``change`` merged into its helical geometry, rigidities recomputed."""
    own = {k: v for k, v in (spring.helical or {}).items() if k not in DERIVED_HELICAL_KEYS}
    if spring.helical and not spring.helical.get("installed_length_given"):
        own.pop("installed_length", None)  # was computed from the static load: recompute
    change = dict(change)
    material = change.pop("material", {})
    merged = {**own, **change, **material}
    helical = helical_from_mapping(merged, file, key)
    return replace(spring, helical=helical, rigidity=helical_rigidity(helical))


def _orientation(spring, variant: dict, file, key: str) -> tuple:
    """``(tilt, azimuth, roll)`` of the variant's mount keys for this spring."""
    roll = float(variant.get("roll_rad", spring.orientation[2]))
    if "axis" in variant:
        axis = np.asarray(variant["axis"], dtype=float)
        if not np.linalg.norm(axis) > 1e-12:
            raise StudyError(file, key + ".axis", "a non-zero axis direction", variant["axis"])
        return angles_from_axis(axis, roll)
    if "tilt_towards_centre_rad" in variant:
        rx, ry = spring.position[0], spring.position[1]
        if math.hypot(rx, ry) < 1e-12:
            raise StudyError(
                file,
                key + ".tilt_towards_centre_rad",
                "a spring off the vertical through the centre of mass",
                spring.name,
            )
        return (float(variant["tilt_towards_centre_rad"]), math.atan2(-ry, -rx), roll)
    return (spring.orientation[0], spring.orientation[1], roll)
