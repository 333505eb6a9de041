"""The parameters a model update fits, and how they set the parameter vector ``p``.

An updating parameter is one number that sets entries of ``p`` linearly,
``p = p0 + A (theta - theta0)`` (:func:`parameter_map`):

* ``{target, parameter: kxx .. ktz | rx | ry | rz}``: that entry of every spring of ``target``
  (a spring name or group; the springs must share the value);
* ``{target, parameter: tilt_rad | azimuth_rad | roll_rad}``: a mount angle (the model is built
  with those springs inclined, :func:`model_for_update`);
* ``{parameter: mass.m | mass.Ixx .. mass.Iyz}``: the mass and the inertia entries;
* ``{parameter: mass.cog_x | mass.cog_y | mass.cog_z}``: an offset of the centre of mass
  (m): every spring's position moves by ``-offset`` (positions are measured from the centre of
  mass) and so does every sensor's point.

Helical coil geometry is not an updating parameter (update the rigidities it gives instead).

Examples
--------
>>> from pathlib import Path
>>> from casadi_model.loader import load_pump
>>> pump = load_pump(Path(__file__).parents[1] / "studies" / "pumps" / "tap_pump.yaml")
>>> ps = parameters_from(pump, [{"target": "suspension", "parameter": "kxx", "lower": 1e4,
...                               "upper": 2e4}, {"parameter": "mass.Izz", "lower": 0.02,
...                               "upper": 0.04}], "s.yaml")
>>> [p.name for p in ps], ps[0].initial
(['suspension.kxx', 'mass.Izz'], 16000.0)
>>> A, theta0, inclined = parameter_map(pump, ps)
>>> int(A[:, 0].sum()), float(theta0[1])
(4, 0.028)
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from .assembly import model_for, model_key, parameter_layout, parameter_vector
from .errors import StudyError
from .pump import INERTIA_KEYS, ORIENTATION_KEYS, POSITION_KEYS, RIGIDITY_KEYS, Pump

MASS_KEYS = ("m", *INERTIA_KEYS)
COG_KEYS = ("cog_x", "cog_y", "cog_z")
SPRING_KEYS = RIGIDITY_KEYS + POSITION_KEYS + ORIENTATION_KEYS
UNITS = {
    **{k: "N/m" for k in RIGIDITY_KEYS[:3]},
    **{k: "N m/rad" for k in RIGIDITY_KEYS[3:]},
    **{k: "m" for k in POSITION_KEYS + COG_KEYS},
    **{k: "rad" for k in ORIENTATION_KEYS},
    "m": "kg",
    **{k: "kg m^2" for k in INERTIA_KEYS},
}


@dataclass(frozen=True)
class UpdateParameter:
    """One fitted parameter.

    Attributes
    ----------
    name : str
        ``<target>.<parameter>`` or ``mass.<key>``.
    target : str or None
        Spring name or group (None for mass parameters).
    key : str
        ``kxx .. rz``, ``tilt_rad ..``, ``m``, ``Ixx ..`` or ``cog_x ..``.
    lower, upper, initial : float
        Bounds and the nominal pump's value (SI).
    """

    name: str
    target: str | None
    key: str
    lower: float
    upper: float
    initial: float

    @property
    def unit(self) -> str:
        return UNITS[self.key]

    @property
    def span(self) -> float:
        return self.upper - self.lower


def _spring_initial(pump: Pump, target, key: str, file, where: str) -> float:
    try:
        idx = pump.select(target)
    except KeyError:
        raise StudyError(
            file, where + ".target", "one of " + ", ".join(pump.targets()), target
        ) from None
    layout, p0 = parameter_layout(pump), parameter_vector(pump)
    values = [p0[_spring_entry(layout, i, key)] for i in idx]
    if max(values) - min(values) > 1e-12 * max(1.0, max(abs(v) for v in values)):
        raise StudyError(
            file,
            where + ".target",
            f"springs sharing one {key} (these differ: name one spring)",
            target,
        )
    return float(values[0])


def _spring_entry(layout, spring: int, key: str) -> int:
    if key in ORIENTATION_KEYS:
        return layout.tail_index(spring, key)
    return layout.spring_index(spring, key)


def parameters_from(pump: Pump, raw: list, file, key: str = "parameters") -> list:
    """:class:`UpdateParameter` objects from a study's validated ``parameters`` list.

    Parameters
    ----------
    pump : Pump
        The nominal pump (the initial values are read from it).
    raw : list of dict
        ``{parameter, target, lower, upper}`` entries (SI numbers; ``target`` for spring
        parameters only).
    file : str or os.PathLike
        The study file, named in an error.
    key : str
        The study key of ``raw``, named in an error.

    Returns
    -------
    list of UpdateParameter
        One per entry, in order.

    Raises
    ------
    StudyError
        An unknown parameter, a missing or unknown target, springs of a target that do not
        share the value, lower not below upper, the nominal value outside the bounds, or a
        parameter given twice.
    """
    out = []
    for k, entry in enumerate(raw):
        where = f"{key}[{k}]"
        name, target = entry["parameter"], entry.get("target")
        lo, hi = float(entry["lower"]), float(entry["upper"])
        if name.startswith("mass."):
            sub = name.split(".", 1)[1]
            if sub not in MASS_KEYS + COG_KEYS or target is not None:
                raise StudyError(file, where + ".parameter",
                                 "mass.m, mass.Ixx .. mass.Iyz or mass.cog_x/y/z (no target)",
                                 name)  # fmt: skip
            initial = 0.0 if sub in COG_KEYS else float(getattr(pump.mass, sub))
            item = UpdateParameter(name, None, sub, lo, hi, initial)
        else:
            if name not in SPRING_KEYS:
                allowed = ", ".join(SPRING_KEYS) + ", mass.m, mass.Ixx .., mass.cog_x .."
                raise StudyError(file, where + ".parameter", allowed, name)
            if target is None:
                raise StudyError(file, where + ".target", "a spring name or group", None)
            initial = _spring_initial(pump, target, name, file, where)
            item = UpdateParameter(f"{target}.{name}", target, name, lo, hi, initial)
        if not lo < hi:
            raise StudyError(file, where + ".lower", f"a bound below upper ({hi:g})", lo)
        if not lo <= item.initial <= hi:
            raise StudyError(file, where, f"bounds around the nominal {item.initial:g}", [lo, hi])
        if any(o.name == item.name for o in out):
            raise StudyError(file, where + ".parameter", "a parameter not given before", name)
        out.append(item)
    return out


def parameter_map(pump: Pump, params) -> tuple[np.ndarray, np.ndarray, tuple]:
    """``(A, theta0, inclined)``: ``p = p0 + A (theta - theta0)``, and the springs the model
    must treat as inclined (those with an angle parameter, and those already inclined).

    Parameters
    ----------
    pump : Pump
        The nominal pump.
    params : sequence of UpdateParameter
        The parameters.

    Returns
    -------
    A : numpy.ndarray, shape (n_p, n)
        0/1 (and -1 for a cog offset, which moves every spring) map from the parameters to the
        entries of the model's parameter vector.
    theta0 : numpy.ndarray, shape (n,)
        The nominal parameter values (SI).
    inclined : tuple of int
        Indices of the springs built inclined.

    Raises
    ------
    StudyError
        Two parameters setting one entry.
    """
    layout = parameter_layout(pump)
    A = np.zeros((layout.size, len(params)))
    angled = set(model_key(pump).inclined)
    for j, par in enumerate(params):
        if par.key in MASS_KEYS:
            A[layout.index(f"mass.{par.key}"), j] = 1.0
        elif par.key in COG_KEYS:
            axis = COG_KEYS.index(par.key)
            for i in range(len(pump.springs)):
                A[layout.spring_index(i, POSITION_KEYS[axis]), j] = -1.0
        else:
            for i in pump.select(par.target):
                A[_spring_entry(layout, i, par.key), j] = 1.0
                if par.key in ORIENTATION_KEYS:
                    angled.add(i)
    if np.any(np.abs(A).sum(axis=1) > 1):
        raise StudyError(pump.source, "parameters", "parameters that set different entries", None)
    return A, np.array([p.initial for p in params]), tuple(sorted(angled))


def model_for_update(pump: Pump, inclined: tuple):
    """The pump's model (:func:`~casadi_model.assembly.model_key`: its own inclined springs,
    loads and dampers), with the ``inclined`` springs too built with their symbolic
    orientation blocks (so angle parameters act).

    Parameters
    ----------
    pump : Pump
        The pump.
    inclined : tuple of int
        Indices of the springs to build with symbolic orientation blocks.

    Returns
    -------
    casadi_model.assembly.PumpModel
        The model (cached by its key).
    """
    return model_for(model_key(pump, turned=inclined))


def cog_offset(params, theta) -> np.ndarray:
    """The centre-of-mass offset (m) the ``mass.cog_*`` parameters give at ``theta``.

    Parameters
    ----------
    params : sequence of UpdateParameter
        The parameters.
    theta : sequence of float
        Their values (SI), one per parameter.

    Returns
    -------
    numpy.ndarray, shape (3,)
        The offset (m); zero for the axes no ``mass.cog_*`` parameter names.
    """
    out = np.zeros(3)
    for par, value in zip(params, theta):
        if par.key in COG_KEYS:
            out[COG_KEYS.index(par.key)] = float(value)
    return out


def apply_parameters(pump: Pump, params, theta) -> Pump:
    """The pump with the parameters set to ``theta`` (SI): rigidities, positions, angles,
    mass and inertia, and a centre-of-mass offset applied to every spring position.

    Parameters
    ----------
    pump : Pump
        The nominal pump.
    params : sequence of UpdateParameter
        The parameters.
    theta : sequence of float
        Their values (SI), one per parameter.

    Returns
    -------
    Pump
        A new pump (the nominal one is unchanged); a spring given a rigidity loses its helical
        geometry.
    """
    from .pump import MassProperties

    mass = {k: getattr(pump.mass, k) for k in MASS_KEYS}
    springs = list(pump.springs)
    for par, value in zip(params, theta):
        value = float(value)
        if par.key in MASS_KEYS:
            mass[par.key] = value
        elif par.key in COG_KEYS:
            continue
        else:
            for i in pump.select(par.target):
                s = springs[i]
                if par.key in RIGIDITY_KEYS:
                    s = replace(s, rigidity=replace(s.rigidity, **{par.key: value}), helical=None)
                elif par.key in POSITION_KEYS:
                    pos = list(s.position)
                    pos[POSITION_KEYS.index(par.key)] = value
                    s = replace(s, position=tuple(pos))
                else:
                    ori = list(s.orientation)
                    ori[ORIENTATION_KEYS.index(par.key)] = value
                    s = replace(s, orientation=tuple(ori))
                springs[i] = s
    offset = cog_offset(params, theta)
    if np.any(offset):
        springs = [replace(s, position=tuple(np.asarray(s.position) - offset)) for s in springs]
    return replace(pump, mass=MassProperties(**mass), springs=tuple(springs))


def _flow(value) -> str:
    """A value as a YAML 1.2 flow node (JSON is a subset of YAML 1.2)."""
    import json

    return json.dumps(value, allow_nan=False)


def updated_pump_text(study, updated: Pump, table) -> str:
    """The updated pump as a pump file (YAML 1.2), with a provenance line per updated value.

    Parameters
    ----------
    study : casadi_model.pump.Study
        The update study (its name, title and nominal pump file are cited).
    updated : Pump
        The nominal pump with the updated values (:func:`apply_parameters`).
    table : pandas.DataFrame
        ``parameters.csv`` (``parameter, initial, updated, ci95_low, ci95_high, unit``).

    Returns
    -------
    str
        The pump file's text, comment lines first.
    """
    from .pump import pump_to_mapping

    mapping = pump_to_mapping(updated)
    source = study.pump_source or study.source
    provenance = dict(study.pump.provenance)
    for row in table.to_dict("records"):
        provenance[f"updated {row['parameter']}"] = (
            f"{row['updated']:.6g} {row['unit']} (nominal {row['initial']:.6g}; 95 % interval "
            f"[{row['ci95_low']:.6g}, {row['ci95_high']:.6g}]"
            + ("" if row["identifiable"] else ", NOT identifiable from these data")
            + f") by model updating, study {study.name} ({study.title})"
        )
    lines = [
        f"# Updated pump: {Path(source).name} updated by study {study.name} (kind update).",
        "# SI units throughout. Generated by casadi-model: every other study kind can run it.",
        "mass: " + _flow(mapping["mass"]),
        "gravity: " + _flow(mapping["gravity"]),
        "springs:",
        *[f"  - {_flow(s)}" for s in mapping["springs"]],
        "excitation: " + _flow(mapping["excitation"]),
        "provenance:",
        *[f"  {_flow(k)}: {_flow(v)}" for k, v in provenance.items()],
    ]
    return "\n".join(lines) + "\n"
