"""Loading study and pump files: YAML, schema validation, physical checks, data classes.

A *pump file* describes the hardware (mass properties, springs, excitation); a *study file*
names a ``kind`` of analysis, a ``title``, optionally what paper artefact it ``reproduces``,
and a ``pump`` (a path relative to the study file, or the same mapping inline), plus the
settings of its kind. Every file is validated on load; the first problem is reported as
``FILE: key.path: expected X, got Y``.

Examples
--------
>>> from pathlib import Path
>>> pump = load_pump(Path(__file__).parents[1] / "studies" / "pumps" / "baseline.yaml")
>>> [s.name for s in pump.springs]
['spring1', 'spring2', 'spring3', 'spring4', 'shockloop']
>>> pump.select("suspension")
(0, 1, 2, 3)
"""

from __future__ import annotations

import copy
from pathlib import Path

from .checks import check_held, mass_properties_from_mapping
from .errors import StudyError
from .pump import RIGIDITY_KEYS, Excitation, Pump, Rigidity, Spring, Study
from .schema import COMMON_STUDY_PROPERTIES, PUMP_SCHEMA, object_schema
from .springs import helical_spring_rigidities
from .units import to_si
from .validation import validate
from .yaml12 import DuplicateKeyError, YAMLError, load_yaml_text


def read_yaml(path) -> object:
    """Read a YAML 1.2 file; any failure to read or parse is a :class:`StudyError`."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise StudyError(path, "(file)", "an existing file", None,
                         message="file not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise StudyError(path, "(file)", "a readable UTF-8 file", None,
                         message=f"cannot read: {exc}") from None
    try:
        return load_yaml_text(text)
    except DuplicateKeyError as exc:
        raise StudyError(path, "(document)", "unique keys", None, message=str(exc)) from None
    except YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise StudyError(path, "(document)", "valid YAML", None,
                         message=f"YAML syntax error{where}: {problem}") from None


def load_pump(path) -> Pump:
    """Load and validate a pump file.

    Parameters
    ----------
    path : str or path-like
        YAML pump file.

    Returns
    -------
    Pump
    """
    data = read_yaml(path)
    return pump_from_mapping(data, path)


def pump_from_mapping(data, file, key_prefix: str = "") -> Pump:
    """Validate a parsed pump mapping and build a :class:`Pump` (see :func:`load_pump`)."""
    data = to_si(data, PUMP_SCHEMA, file, key_prefix)
    validate(data, PUMP_SCHEMA, file, key_prefix)
    pre = f"{key_prefix}." if key_prefix else ""
    mass = mass_properties_from_mapping(data["mass"], file, pre + "mass")
    springs = []
    names = set()
    for i, raw in enumerate(data["springs"]):
        key = f"{pre}springs[{i}]"
        if raw["name"] in names:
            raise StudyError(file, key + ".name", "a unique spring name", raw["name"])
        names.add(raw["name"])
        if "rigidity" in raw:
            rigidity = Rigidity(**{k: float(raw["rigidity"][k]) for k in RIGIDITY_KEYS})
            helical = None
        else:
            helical = {k: float(v) for k, v in raw["helical"].items()}
            rigidity = Rigidity(*helical_spring_rigidities(**helical))
        springs.append(Spring(name=raw["name"], group=raw.get("group"),
                              position=tuple(float(v) for v in raw["position"]),
                              rigidity=rigidity, helical=helical))
    for s in springs:
        if s.group is not None and s.group in names and s.group != s.name:
            raise StudyError(file, f"{pre}springs.{s.name}.group",
                             "a group label that is not also a spring name", s.group)
    exc = data["excitation"]
    excitation = Excitation(
        speed=float(exc["speed"]), reciprocating_mass=float(exc["reciprocating_mass"]),
        crank_radius=float(exc["crank_radius"]), rod_length=float(exc["rod_length"]),
        cylinder_offset=float(exc["cylinder_offset"]), harmonics=tuple(exc["harmonics"]),
    )
    if excitation.rod_length <= excitation.crank_radius:
        raise StudyError(file, f"{pre}excitation.rod_length",
                         f"a rod length > crank_radius ({excitation.crank_radius:g} m)",
                         excitation.rod_length)
    pump = Pump(mass=mass, gravity=float(data["gravity"]), springs=tuple(springs),
                excitation=excitation, provenance=dict(data.get("provenance", {})),
                source=str(file))
    check_held(pump, file, pre + "springs")
    return pump


def load_study(path) -> Study:
    """Load and validate a study file and the pump it names.

    Parameters
    ----------
    path : str or path-like
        YAML study file.

    Returns
    -------
    Study
    """
    from .studies import kind_schema, known_kinds

    path = Path(path)
    data = read_yaml(path)
    if not isinstance(data, dict):
        raise StudyError(path, "(document)", "a mapping with kind, title and pump", data)
    kind = data.get("kind")
    if kind is None:
        raise StudyError(path, "kind", "this key", None,
                         message=f"missing key; expected one of {', '.join(known_kinds())}")
    if kind not in known_kinds():
        raise StudyError(path, "kind", "one of " + ", ".join(known_kinds()), kind)
    settings_props, settings_required = kind_schema(kind)
    schema = object_schema({**COMMON_STUDY_PROPERTIES, **settings_props},
                  ["kind", "title", "pump", *settings_required])
    data = to_si(data, schema, path)
    validate(data, schema, path)
    pump_raw = data["pump"]
    if isinstance(pump_raw, str):
        pump_path = (path.parent / pump_raw).resolve()
        if not pump_path.is_file():
            raise StudyError(path, "pump", "an existing pump file", pump_raw,
                             message=f"pump file not found: {pump_raw!r} "
                             f"(resolved to {pump_path})")
        pump = load_pump(pump_path)
        pump_source = str(pump_path)
    else:
        pump = pump_from_mapping(pump_raw, path, "pump")
        pump_source = None
    settings = {k: copy.deepcopy(v) for k, v in data.items() if k in settings_props}
    return Study(kind=kind, title=data["title"], pump=pump, settings=settings, source=str(path),
                 reproduces=data.get("reproduces"), description=data.get("description"),
                 pump_source=pump_source)


