"""Study and pump files: schema, loading, validation, and the Pump/Study data classes.

Units are SI everywhere: metres, kilograms, seconds, radians, newtons, pascals
(stiffness N/m, rotational stiffness N m/rad, inertia kg m^2, speed rad/s).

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
import dataclasses
import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import yaml

from .errors import ModelError, StudyError
from .validation import validate
from .yaml12 import DuplicateKeyError, load_yaml_text

RIGIDITY_KEYS = ("kxx", "kyy", "kzz", "ktx", "kty", "ktz")
POSITION_KEYS = ("rx", "ry", "rz")
SPRING_PARAMETERS = RIGIDITY_KEYS + POSITION_KEYS
INERTIA_KEYS = ("Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")

# ---------------------------------------------------------------------------- schema pieces


def _num(expected=None, **bounds):
    s = {"type": "number", **bounds}
    if expected:
        s["x-expected"] = expected
    return s


def _obj(properties, required=(), **extra):
    return {"type": "object", "additionalProperties": False, "properties": properties,
            "required": list(required), **extra}


FINITE = _num()
NONNEG = _num(minimum=0)
POSITIVE = _num(exclusiveMinimum=0)
LENGTH_M = _num("a length in metres with |value| < 1 (SI: metres, not mm)",
                minimum=-1, maximum=1)
STIFFNESS = _num("a stiffness >= 0 in N/m or N m/rad", minimum=0, maximum=1e9)
MODULUS_PA = _num("a modulus in Pa between 1e8 and 1e13 (SI: Pa, not N/mm^2)",
                  minimum=1e8, maximum=1e13)

RIGIDITY_SCHEMA = _obj({k: STIFFNESS for k in RIGIDITY_KEYS}, RIGIDITY_KEYS)
HELICAL_SCHEMA = _obj(
    {
        "wire_diameter": _num("a wire diameter in metres, 0 < d < 0.1", exclusiveMinimum=0,
                              maximum=0.1),
        "mean_radius": _num("a mean coil radius in metres, 0 < r < 0.5", exclusiveMinimum=0,
                            maximum=0.5),
        "active_coils": _num("a number of active coils > 0", exclusiveMinimum=0),
        "E": MODULUS_PA,
        "G": MODULUS_PA,
        "ktx": STIFFNESS,
        "kty": STIFFNESS,
        "ktz": STIFFNESS,
    },
    ("wire_diameter", "mean_radius", "active_coils", "E", "G", "ktx", "kty", "ktz"),
)
SPRING_SCHEMA = _obj(
    {
        "name": {"type": "string", "minLength": 1},
        "group": {"type": "string", "minLength": 1},
        "position": {"type": "array", "items": LENGTH_M, "minItems": 3, "maxItems": 3,
                     "x-expected": "a list of 3 coordinates [x, y, z] in metres"},
        "rigidity": RIGIDITY_SCHEMA,
        "helical": HELICAL_SCHEMA,
        "note": {"type": "string"},
    },
    ("name", "position"),
    oneOf=[{"required": ["rigidity"]}, {"required": ["helical"]}],
)
INERTIA_SCHEMA = _obj(
    {"Ixx": POSITIVE, "Iyy": POSITIVE, "Izz": POSITIVE, "Ixy": FINITE, "Ixz": FINITE,
     "Iyz": FINITE},
    INERTIA_KEYS,
)
MASS_SCHEMA = _obj(
    {
        "m": _num("a mass > 0 in kg", exclusiveMinimum=0),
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
EXCITATION_SCHEMA = _obj(
    {
        "speed": _num("a crank speed in rad/s, 0 <= speed <= 1e5", minimum=0, maximum=1e5),
        "reciprocating_mass": _num("a mass >= 0 in kg", minimum=0),
        "crank_radius": _num("a crank radius in metres, 0 < R < 1", exclusiveMinimum=0,
                             exclusiveMaximum=1),
        "rod_length": _num("a rod length in metres, 0 < L < 10", exclusiveMinimum=0,
                           exclusiveMaximum=10),
        "cylinder_offset": LENGTH_M,
        "harmonics": HARMONICS_SCHEMA,
    },
    ("speed", "reciprocating_mass", "crank_radius", "rod_length", "cylinder_offset", "harmonics"),
)
PUMP_SCHEMA = _obj(
    {
        "mass": MASS_SCHEMA,
        "gravity": _num("a gravitational acceleration >= 0 in m/s^2", minimum=0, maximum=1e3),
        "springs": {"type": "array", "items": SPRING_SCHEMA, "minItems": 1,
                    "x-expected": "a list of springs"},
        "excitation": EXCITATION_SCHEMA,
        "provenance": {"type": "object", "additionalProperties": {"type": "string"},
                       "x-expected": "a mapping of key to text"},
    },
    ("mass", "gravity", "springs", "excitation"),
)
VARIANT_SCHEMA = _obj(
    {
        "name": {"type": "string", "minLength": 1},
        "target": {"type": "string", "minLength": 1},
        "rigidity": _obj({k: STIFFNESS for k in RIGIDITY_KEYS}),
        "position": {"type": "array", "items": LENGTH_M, "minItems": 3, "maxItems": 3},
    },
    ("name",),
)
VARIANTS_SCHEMA = {"type": "array", "items": VARIANT_SCHEMA, "minItems": 1,
                   "x-expected": "a list of variants {name, target, rigidity}"}
SPEEDS_SCHEMA = _obj(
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


# ---------------------------------------------------------------------------- data classes


@dataclass(frozen=True)
class Rigidity:
    """The six rigidities of one spring: translational (N/m) and rotational (N m/rad)."""

    kxx: float
    kyy: float
    kzz: float
    ktx: float
    kty: float
    ktz: float

    def as_tuple(self) -> tuple[float, ...]:
        return tuple(getattr(self, k) for k in RIGIDITY_KEYS)


@dataclass(frozen=True)
class Spring:
    """One spring: a name, an optional group label, its position from the CoM (m), rigidities."""

    name: str
    position: tuple[float, float, float]
    rigidity: Rigidity
    group: str | None = None
    helical: dict | None = None  # geometry it was computed from, when given that way

    def parameters(self) -> tuple[float, ...]:
        """(kxx, kyy, kzz, ktx, kty, ktz, rx, ry, rz) in SI units."""
        return self.rigidity.as_tuple() + tuple(self.position)


@dataclass(frozen=True)
class MassProperties:
    """Mass (kg) and inertia tensor about the CoM (kg m^2); products of inertia as in Eq. 7."""

    m: float
    Ixx: float
    Iyy: float
    Izz: float
    Ixy: float = 0.0
    Ixz: float = 0.0
    Iyz: float = 0.0

    def as_tuple(self) -> tuple[float, ...]:
        return (self.m,) + tuple(getattr(self, k) for k in INERTIA_KEYS)


@dataclass(frozen=True)
class Excitation:
    """Slider-crank excitation: speed (rad/s), reciprocating mass (kg), crank radius, rod
    length and cylinder-axis offset from the CoM (m), and the harmonics that enter."""

    speed: float
    reciprocating_mass: float
    crank_radius: float
    rod_length: float
    cylinder_offset: float
    harmonics: tuple[int, ...] = (1,)


@dataclass(frozen=True)
class Pump:
    """Everything the model needs about one pump."""

    mass: MassProperties
    gravity: float
    springs: tuple[Spring, ...]
    excitation: Excitation
    provenance: dict = field(default_factory=dict, compare=False)
    source: str = field(default="<inline>", compare=False)

    # -- selection -------------------------------------------------------------------------
    def select(self, target: str) -> tuple[int, ...]:
        """Indices of the springs whose ``name`` or ``group`` is ``target``.

        Raises
        ------
        KeyError
            When no spring matches.
        """
        idx = tuple(i for i, s in enumerate(self.springs) if target in (s.name, s.group))
        if not idx:
            raise KeyError(target)
        return idx

    def targets(self) -> list[str]:
        """Every name and group a study may target."""
        out = [s.name for s in self.springs]
        out += sorted({s.group for s in self.springs if s.group and s.group not in out})
        return out

    # -- modification ----------------------------------------------------------------------
    def with_rigidity(self, target: str, overrides: dict) -> "Pump":
        """A copy with some rigidities of the targeted springs replaced."""
        idx = set(self.select(target))
        springs = tuple(
            replace(s, rigidity=replace(s.rigidity, **overrides), helical=None) if i in idx else s
            for i, s in enumerate(self.springs)
        )
        return replace(self, springs=springs)

    def with_position(self, target: str, position) -> "Pump":
        """A copy with the targeted springs moved to ``position`` (m)."""
        idx = set(self.select(target))
        springs = tuple(replace(s, position=tuple(float(v) for v in position)) if i in idx else s
                        for i, s in enumerate(self.springs))
        return replace(self, springs=springs)

    def with_spring_parameter(self, target: str, parameter: str, value: float) -> "Pump":
        """A copy with one of ``kxx..ktz, rx, ry, rz`` set on every targeted spring."""
        if parameter in RIGIDITY_KEYS:
            return self.with_rigidity(target, {parameter: float(value)})
        axis = POSITION_KEYS.index(parameter)
        idx = set(self.select(target))
        springs = []
        for i, s in enumerate(self.springs):
            if i in idx:
                pos = list(s.position)
                pos[axis] = float(value)
                s = replace(s, position=tuple(pos))
            springs.append(s)
        return replace(self, springs=tuple(springs))

    def with_excitation(self, **changes) -> "Pump":
        """A copy with excitation fields replaced (``speed``, ``harmonics``, ...)."""
        if "harmonics" in changes:
            changes["harmonics"] = tuple(changes["harmonics"])
        return replace(self, excitation=replace(self.excitation, **changes))


@dataclass(frozen=True)
class Study:
    """A validated study: its kind, title, pump and kind-specific settings."""

    kind: str
    title: str
    pump: Pump
    settings: dict
    source: str
    reproduces: str | None = None
    description: str | None = None
    pump_source: str | None = None

    @property
    def name(self) -> str:
        """The study's name: its file stem (``studies/table2.yaml`` -> ``table2``)."""
        return Path(self.source).stem


# ---------------------------------------------------------------------------- loading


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
    except yaml.YAMLError as exc:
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
    validate(data, PUMP_SCHEMA, file, key_prefix)
    pre = f"{key_prefix}." if key_prefix else ""
    mass = _mass_properties(data["mass"], file, pre + "mass")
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
            from .springs import helical_spring_rigidities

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
    _check_held(pump, file, pre + "springs")
    return pump


def _mass_properties(raw: dict, file, key: str) -> MassProperties:
    if "matrix" in raw:
        mat = np.asarray(raw["matrix"], dtype=float)
        m = mat[0, 0]
        expected = np.zeros((6, 6))
        expected[:3, :3] = m * np.eye(3)
        expected[3:, 3:] = mat[3:, 3:]
        if not np.allclose(mat, expected, rtol=0, atol=1e-12 * max(1.0, abs(m))):
            raise StudyError(file, key + ".matrix",
                             "an Eq. 7 mass matrix (translation block m*I, no translation-"
                             "rotation coupling: the origin is the centre of mass)", None,
                             message="expected an Eq. 7 mass matrix (translation block m*I and no "
                             "translation-rotation coupling, since the origin is the centre of "
                             "mass)")
        if not np.allclose(mat, mat.T, rtol=0, atol=1e-14):
            raise StudyError(file, key + ".matrix", "a symmetric matrix", None,
                             message="expected a symmetric matrix, got an unsymmetric one")
        props = MassProperties(m=m, Ixx=mat[3, 3], Iyy=mat[4, 4], Izz=mat[5, 5],
                               Ixy=-mat[3, 4], Ixz=-mat[3, 5], Iyz=-mat[4, 5])
        where = key + ".matrix"
    else:
        props = MassProperties(m=float(raw["m"]),
                               **{k: float(raw["inertia"][k]) for k in INERTIA_KEYS})
        where = key + ".inertia"
    if not props.m > 0:
        raise StudyError(file, key + (".matrix[0][0]" if "matrix" in raw else ".m"),
                         "a mass > 0 in kg", props.m)
    from .assembly import mass_matrix_numeric

    eig = np.linalg.eigvalsh(mass_matrix_numeric(props)[3:, 3:])
    if eig.min() <= 0:
        raise StudyError(file, where, "a positive definite inertia tensor", None,
                         message="expected a positive definite inertia tensor, got principal "
                         f"moments {', '.join(f'{v:.6g}' for v in eig)} kg m^2")
    principal = np.sort(eig)
    if principal[0] + principal[1] < principal[2] * (1 - 1e-9):
        raise StudyError(file, where, "principal moments obeying the triangle inequality", None,
                         message="expected a physical inertia tensor (principal moments obeying the "
                         "triangle inequality "
                         "I1 + I2 >= I3), got principal moments "
                         f"{', '.join(f'{v:.6g}' for v in principal)} kg m^2")
    return props


def _check_held(pump: Pump, file, key: str) -> None:
    """A pump file must hold the pump in all six DOF: K positive definite."""
    from .assembly import stiffness_matrix_numeric

    k = stiffness_matrix_numeric(pump)
    scale = np.sqrt(np.outer(np.diag(k), np.diag(k)))
    with np.errstate(divide="ignore", invalid="ignore"):
        kn = np.where(scale > 0, k / np.where(scale > 0, scale, 1), 0.0)
    eig, vec = np.linalg.eigh(kn)
    dof = ("x", "y", "z", "theta_x", "theta_y", "theta_z")
    if np.any(np.diag(k) <= 0) or eig.min() <= 1e-10:
        free = vec[:, int(np.argmin(eig))]
        if np.any(np.diag(k) <= 0):
            names = [dof[i] for i in range(6) if k[i, i] <= 0]
        else:
            names = [dof[i] for i in np.argsort(-np.abs(free))[:2]]
        raise StudyError(file, key, "springs that hold the pump in all six DOF", None,
                         message="expected springs that hold the pump in all six DOF (K positive "
                         f"definite), got a singular stiffness matrix: free motion along "
                         f"{', '.join(names)}")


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
    schema = _obj({**COMMON_STUDY_PROPERTIES, **settings_props},
                  ["kind", "title", "pump", *settings_required])
    validate(data, schema, path)
    pump_raw = data["pump"]
    if isinstance(pump_raw, str):
        pump_path = (path.parent / pump_raw).resolve()
        if not pump_path.is_file():
            raise StudyError(path, "pump", "an existing pump file", pump_raw,
                             message=f"pump file not found: {pump_raw!r} "
                             f"(resolved to {pump_path})")
        try:
            pump = load_pump(pump_path)
        except StudyError:
            raise
        pump_source = str(pump_path)
    else:
        pump = pump_from_mapping(pump_raw, path, "pump")
        pump_source = None
    settings = {k: copy.deepcopy(v) for k, v in data.items() if k in settings_props}
    return Study(kind=kind, title=data["title"], pump=pump, settings=settings, source=str(path),
                 reproduces=data.get("reproduces"), description=data.get("description"),
                 pump_source=pump_source)


def apply_variant(pump: Pump, variant: dict, file, key: str) -> Pump:
    """Apply one ``{name, target, rigidity, position}`` variant to a pump (validated).

    A variant with only a ``name`` is the pump as it is.
    """
    if "target" not in variant:
        if "rigidity" in variant or "position" in variant:
            raise StudyError(file, key + ".target", "a spring name or group to apply "
                             "the change to", None, message="missing key; expected a spring "
                             "name or group to apply rigidity/position to")
        return pump
    target = variant["target"]
    try:
        pump.select(target)
    except KeyError:
        raise StudyError(file, key + ".target", "one of " + ", ".join(pump.targets()),
                         target) from None
    if "rigidity" in variant:
        pump = pump.with_rigidity(target, {k: float(v) for k, v in variant["rigidity"].items()})
    if "position" in variant:
        pump = pump.with_position(target, variant["position"])
    try:
        _check_held(pump, file, key)
    except StudyError as exc:
        raise StudyError(file, key, "", None, message=exc.reason) from None
    return pump


def pump_to_mapping(pump: Pump) -> dict:
    """The pump as a plain mapping in the pump-file format (for summaries and round trips)."""
    return {
        "mass": {"m": pump.mass.m, "inertia": {k: getattr(pump.mass, k) for k in INERTIA_KEYS}},
        "gravity": pump.gravity,
        "springs": [
            {"name": s.name, **({"group": s.group} if s.group else {}),
             "position": list(s.position), "rigidity": dataclasses.asdict(s.rigidity)}
            for s in pump.springs
        ],
        "excitation": {**dataclasses.asdict(pump.excitation),
                       "harmonics": list(pump.excitation.harmonics)},
    }


def is_finite_number(value) -> bool:
    """True for a finite int/float that is not a bool."""
    return (isinstance(value, (int, float)) and not isinstance(value, bool)
            and math.isfinite(value))


__all__ = [
    "Excitation", "MassProperties", "ModelError", "Pump", "Rigidity", "Spring", "Study",
    "apply_variant", "load_pump", "load_study", "pump_from_mapping", "pump_to_mapping",
    "read_yaml",
]
