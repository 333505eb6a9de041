"""A study's ``variants``: changes of rigidity, position, helical geometry and mount orientation.

:func:`apply_variant` is what the sweep and parametric kinds (and :func:`casadi_model.api.sweep`)
apply to each variant. Rigidity and position changes go through
:meth:`casadi_model.pump.Pump.with_changes` (data only); this module adds, for every spring of
the variant's ``target``:

* ``helical: {...}``: geometry keys (``wire_diameter``, ``mean_radius``, ``active_coils``,
  ``free_length``, ``installed_length``, ``model``, ``end``, ``total_coils``, ``material``, ...)
  merged into the spring's own ``helical`` (a spring given by ``rigidity`` needs a complete one);
  its rigidities are then recomputed from the geometry, as the loader does (paper rule, or the
  column model at the installed height under its share of the weight);
* ``axis: [ax, ay, az]`` and ``roll_rad``: the spring's own z axis and roll, as in a pump file;
* ``tilt_towards_centre_rad``: the axis tilted from pump z by this angle in the vertical plane
  through the spring and the centre of mass, its pump end leaning towards the centre (azimuth
  ``atan2(-ry, -rx)`` from the spring's position); ``roll_rad`` may go with it;

and checks that every changed pump is still held in all six DOF
(:func:`casadi_model.checks.check_held`).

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

from .checks import check_held
from .errors import StudyError
from .loader import helical_from_mapping, helical_rigidity, resolve_column_springs
from .pump import Pump
from .springs import angles_from_axis

MOUNT_KEYS = ("axis", "roll_rad", "tilt_towards_centre_rad")
DERIVED_HELICAL_KEYS = ("axial_load_N", "installed_length_given")


def apply_variant(pump: Pump, variant: dict, file, key: str) -> Pump:
    """Apply one variant (see module docstring); a bad one is a one-line StudyError.

    Rigidity and position changes are :meth:`~casadi_model.pump.Pump.with_changes`; geometry
    and mount changes follow; the changed pump must still be held in all six DOF.

    Parameters
    ----------
    pump : Pump
        The pump the variant changes.
    variant : dict
        ``{name, target, rigidity, position, helical, axis, roll_rad,
        tilt_towards_centre_rad}`` (SI, schema-validated). A variant with only a ``name`` is
        the pump as it is.
    file, key : str
        Where the variant comes from (for the message).

    Returns
    -------
    Pump
        The changed pump (the same pump for a variant with only a ``name``).

    Raises
    ------
    StudyError
        A change without a ``target``, an unknown target, a bad value, or a changed pump no
        longer held in all six DOF.
    """
    changes = [k for k in ("helical",) + MOUNT_KEYS if k in variant]
    if "target" not in variant:
        _refuse_untargeted(variant, changes, file, key)
        return pump
    changed = pump.with_changes(
        variant["target"], variant.get("rigidity"), variant.get("position"), file=file, key=key
    )
    if changes:
        changed = _with_geometry(changed, variant, file, key)
    check_held(changed, file, key)
    return changed


def variant_pumps(study) -> list[tuple[str, Pump]]:
    """``(name, pump)`` for each of a study's ``variants`` (default: the pump as ``pump``).

    Shared by the kinds that compare variants (sweep, parametric); each variant is applied and
    checked by :func:`apply_variant` (a bad one is a one-line error).

    Parameters
    ----------
    study : casadi_model.pump.Study
        Its ``settings["variants"]``: ``{name, target, rigidity, position, ...}`` mappings.

    Returns
    -------
    list of (str, Pump)
    """
    variants = study.settings.get("variants", [{"name": "pump"}])
    return [
        (v["name"], apply_variant(study.pump, v, study.source, f"variants[{i}]"))
        for i, v in enumerate(variants)
    ]


def _refuse_untargeted(variant: dict, changes: list, file, key: str) -> None:
    """A variant that changes something must name a spring or group to change."""
    if changes:
        what = ", ".join(changes)
    elif "rigidity" in variant or "position" in variant:
        what = "rigidity/position"
    else:
        return
    raise StudyError(
        file,
        key + ".target",
        "a spring name or group to apply the change to",
        None,
        message=f"missing key; expected a spring name or group to apply {what} to",
    )


def _with_geometry(pump: Pump, variant: dict, file, key: str) -> Pump:
    """The targeted springs with the variant's helical geometry and mount keys applied."""
    if "axis" in variant and "tilt_towards_centre_rad" in variant:
        raise StudyError(
            file,
            key + ".tilt_towards_centre_rad",
            "either axis or tilt_towards_centre_rad, not both",
            None,
            message="expected either axis or tilt_towards_centre_rad, not both",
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
    return resolve_column_springs(replace(pump, springs=tuple(springs)), file, key)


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
