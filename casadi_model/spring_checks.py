"""Spring design checks in every study whose springs give their coil geometry.

A spring gives its geometry when its ``helical`` mapping holds every key of
:data:`DESIGN_GEOMETRY_KEYS` (wire, coil, coils, free length, moduli, density, tensile
strength). Its checks are :func:`casadi_model.helical.design_checks` (the one copy of the
formulas) at

* the static load: the spring's compressive axial load in the static sag (or the axial load its
  column rigidities were computed with), the installed length the file's or
  ``free_length - P / kzz``;
* plus, where a study solves the motion, the dynamic load ``F_a``: for a response or a sweep
  (at its running speed) the zero-peak axial force amplitude ``|a . S_h|`` summed over the
  harmonics (an upper bound of the peak); for a transient the largest excursion of the axial
  force ``a . (K_i (x(t) - x_s))`` over the run (springs' own axis ``a``). A modal study takes
  the static load alone.

``surge_ratio_h<h>`` is the surge frequency over the excitation frequency ``h Omega / 2 pi``.

Limits (:data:`LIMITS`; a broken one is one line on stderr, the run still exits 0): spring index
4 to 12 (the usual manufacturing range), ``stress_ratio <= 1`` (Wahl-corrected stress at
``F_m + F_a`` against ``0.45 Rm``), ``goodman_factor >= 1``, the surge frequency at least 10 %
above every excitation harmonic, ``buckling_ratio < 1`` and ``solid_clearance_m > 0``.

Examples
--------
>>> from pathlib import Path
>>> from casadi_model.loader import load_pump
>>> pump = load_pump(Path(__file__).parents[1] / "studies" / "pumps" / "baseline_column.yaml")
>>> frame = spring_check_frame(pump)
>>> list(frame.spring), round(float(frame.spring_index.iloc[0]), 3)
(['spring1', 'spring2', 'spring3', 'spring4'], 7.454)
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from .assembly import model_for, parameter_vector, static_axial_loads
from .helical import design_checks, surge_ratios
from .lazy import lazy_module
from .pump import Pump
from .springs import axis_from_angles

pd = lazy_module("pandas")

DESIGN_GEOMETRY_KEYS = (
    "wire_diameter",
    "mean_radius",
    "active_coils",
    "free_length",
    "E",
    "G",
    "density",
    "tensile_strength",
)
SUMMARY_KEYS = (
    "spring_index",
    "wahl_factor",
    "max_stress_Pa",
    "stress_ratio",
    "goodman_factor",
    "surge_frequency_Hz",
)
TAIL_KEYS = ("buckling_ratio", "solid_clearance_m")
INDEX_RANGE = (4.0, 12.0)
SURGE_MARGIN = 0.1


def designed(pump: Pump) -> list[int]:
    """Indices of the springs that give their whole coil geometry.

    Parameters
    ----------
    pump : Pump
        The pump.

    Returns
    -------
    list of int
        Spring indices whose ``helical`` mapping holds every key of :data:`DESIGN_GEOMETRY_KEYS`.
    """
    return [
        i
        for i, s in enumerate(pump.springs)
        if s.helical and all(k in s.helical for k in DESIGN_GEOMETRY_KEYS)
    ]


def spring_axis(pump: Pump, i: int) -> np.ndarray:
    """The own z axis of spring ``i`` in pump coordinates.

    Parameters
    ----------
    pump : Pump
        The pump.
    i : int
        The spring's index.

    Returns
    -------
    numpy.ndarray, shape (3,)
        Unit vector of the spring's axis (from its tilt and azimuth).
    """
    tilt, azimuth, _ = pump.springs[i].orientation
    return np.asarray(ca.evalf(axis_from_angles(tilt, azimuth))).ravel()


def spring_check_rows(pump: Pump, amplitudes=None, speed=None, harmonics=None) -> list[dict]:
    """Design checks of every spring that gives its geometry, one row per spring.

    Parameters
    ----------
    pump : Pump
    amplitudes : sequence of float, optional
        Dynamic axial load amplitude of each spring of the pump (N, zero-peak; by spring index);
        0 (static load alone) by default.
    speed : float, optional
        Crank speed for the surge ratios (rad/s); the pump's by default.
    harmonics : sequence of int, optional
        Excitation harmonics for the surge ratios; the pump's solved harmonics by default.

    Returns
    -------
    list of dict
        ``spring``, ``axial_load_N``, ``load_amplitude_N``, the
        :data:`~casadi_model.helical.DESIGN_CHECKS` entries and ``surge_ratio_h<h>``.
    """
    if not designed(pump):
        return []
    speed = float(pump.excitation.speed if speed is None else speed)
    harmonics = tuple(pump.excitation.solved_harmonics if harmonics is None else harmonics)
    loads = static_axial_loads(pump)
    rows = []
    for i in designed(pump):
        s = pump.springs[i]
        h = s.helical
        load = float(h.get("axial_load_N", loads[i]))
        amplitude = 0.0 if amplitudes is None else float(amplitudes[i])
        geometry = {
            **h,
            "installed_length": h.get("installed_length", h["free_length"] - load / s.rigidity.kzz),
        }
        checks = design_checks(geometry, load, amplitude)
        row = {
            "spring": s.name,
            "axial_load_N": load,
            "load_amplitude_N": amplitude,
            **{k: float(v) for k, v in checks.items()},
        }
        ratios = surge_ratios(checks["surge_frequency_Hz"], speed, harmonics)
        row.update({f"surge_ratio_h{hh}": float(r) for hh, r in zip(harmonics, ratios)})
        rows.append(row)
    return rows


def spring_check_frame(pump: Pump, amplitudes=None, speed=None, harmonics=None):
    """:func:`spring_check_rows` as a table (``spring_checks.csv``), one row per spring.

    Parameters
    ----------
    pump : Pump
        The pump.
    amplitudes : sequence of float, optional
        Dynamic axial load amplitude of each spring (N, zero-peak; by spring index).
    speed : float, optional
        Crank speed for the surge ratios (rad/s).
    harmonics : sequence of int, optional
        Excitation harmonics for the surge ratios.

    Returns
    -------
    pandas.DataFrame
        The rows of :func:`spring_check_rows` (empty when no spring gives its geometry).
    """
    return pd.DataFrame(spring_check_rows(pump, amplitudes, speed, harmonics))


def steady_amplitudes(pump: Pump, response) -> np.ndarray:
    """Each spring's axial load amplitude in a steady state, ``sum_h |a . S_h|`` (N).

    Parameters
    ----------
    pump : Pump
        The pump.
    response : casadi_model.response.SteadyState
        A steady state of the pump (its ``spring_forces``, (n_springs, 3, H) complex, N).

    Returns
    -------
    numpy.ndarray, shape (n_springs,)
        The amplitudes (N), an upper bound of each spring's peak axial load.
    """
    return np.array(
        [
            float(np.abs(spring_axis(pump, i) @ response.spring_forces[i]).sum())
            for i in range(len(pump.springs))
        ]
    )


def axial_force_function(pump: Pump) -> ca.Function:
    """``(p, u) -> (n_springs,)``: each spring's axial force ``a_i . (K_i u)[0:3]`` for a
    displacement ``u`` from the static equilibrium (the model's SX spring blocks).

    Parameters
    ----------
    pump : Pump
        The pump (its model, :func:`~casadi_model.assembly.model_for`).

    Returns
    -------
    casadi.Function
        ``p`` (parameter vector) and ``u`` (6, m and rad) to ``P`` (n_springs, N).
    """
    model = model_for(pump)
    u = ca.SX.sym("u", 6)
    out = ca.vertcat(
        *[
            ca.dot(model.spring_axis(i), (model.spring_blocks[i] @ u)[0:3])
            for i in range(len(pump.springs))
        ]
    )
    return ca.Function("axial_forces", [model.p, u], [out], ["p", "u"], ["P"])


def transient_amplitudes(pump: Pump, x: np.ndarray, static: np.ndarray) -> np.ndarray:
    """Each spring's largest axial force excursion over a trajectory ``x`` (n, 6) (N).

    Parameters
    ----------
    pump : Pump
        The pump.
    x : numpy.ndarray, shape (n, 6)
        Positions along the trajectory (m, rad).
    static : numpy.ndarray, shape (6,)
        The static equilibrium (m, rad).

    Returns
    -------
    numpy.ndarray, shape (n_springs,)
        The largest ``|axial force - static axial force|`` of each spring (N).
    """
    u = np.asarray(x, float) - np.asarray(static, float)[None, :]
    f = axial_force_function(pump).map(u.shape[0])
    forces = np.asarray(f(parameter_vector(pump), u.T))  # (n_springs, n)
    return np.abs(forces).max(axis=1)


def check_summary(frame) -> dict:
    """``{spring: {spring_index, wahl_factor, max_stress_Pa, stress_ratio, goodman_factor,
    surge_frequency_Hz, surge_ratio_h<h>..., buckling_ratio, solid_clearance_m}}``.

    Parameters
    ----------
    frame : pandas.DataFrame
        The table of :func:`spring_check_frame`.

    Returns
    -------
    dict
        Per spring name its check values (SI units, ratios dimensionless).
    """
    out = {}
    for _, row in frame.iterrows():
        surge = [c for c in frame.columns if c.startswith("surge_ratio_h")]
        keys = (*SUMMARY_KEYS, *surge, *TAIL_KEYS)
        out[row["spring"]] = {k: float(row[k]) for k in keys}
    return out


def broken_limits(rows) -> list[str]:
    """One sentence per broken limit of each spring (empty when every check passes); ``rows``
    from :func:`spring_check_rows` (or its frame).

    Parameters
    ----------
    rows : list of dict or pandas.DataFrame
        The checks of each spring.

    Returns
    -------
    list of str
        The sentences (stresses in MPa, lengths in mm).
    """
    if hasattr(rows, "to_dict"):
        rows = rows.to_dict("records")
    out = []
    lo, hi = INDEX_RANGE
    for r in rows:
        name = r["spring"]
        if not lo <= r["spring_index"] <= hi:
            out.append(
                f"spring {name}: spring index {r['spring_index']:.3g} outside {lo:g}..{hi:g}"
            )
        if r["stress_ratio"] > 1:
            out.append(
                f"spring {name}: stress {r['max_stress_Pa'] / 1e6:.4g} MPa is "
                f"{r['stress_ratio']:.3g} x the allowable {r['allowable_stress_Pa'] / 1e6:.4g} MPa"
            )
        if r["goodman_factor"] < 1:
            out.append(f"spring {name}: Goodman fatigue factor {r['goodman_factor']:.3g} < 1")
        for c in (c for c in r if c.startswith("surge_ratio_h")):
            if r[c] < 1 + SURGE_MARGIN:
                out.append(
                    f"spring {name}: surge frequency {r['surge_frequency_Hz']:.4g} Hz is "
                    f"{r[c]:.3g} x harmonic {c[len('surge_ratio_h') :]} (needs >= {1 + SURGE_MARGIN:g})"
                )
        if r["buckling_ratio"] >= 1:
            out.append(
                f"spring {name}: deflection {r['buckling_ratio']:.3g} x the buckling deflection "
                f"{r['buckling_deflection_m'] * 1e3:.4g} mm"
            )
        if r["solid_clearance_m"] <= 0:
            out.append(
                f"spring {name}: installed length {r['solid_clearance_m'] * 1e3:.4g} mm from "
                f"solid (solid height {r['solid_height_m'] * 1e3:.4g} mm)"
            )
    return out


def steady_frame(pump: Pump, response):
    """The checks with the dynamic load of a steady state (response, sweep, time history).

    Parameters
    ----------
    pump : Pump
        The pump.
    response : casadi_model.response.SteadyState
        A steady state of the pump (its spring forces, speed and harmonics).

    Returns
    -------
    pandas.DataFrame
        The table of :func:`spring_check_frame`.
    """
    amplitudes = steady_amplitudes(pump, response)
    return spring_check_frame(pump, amplitudes, response.speed_rad_s, response.harmonics)


def attach(result, frame):
    """The study result with ``spring_checks`` in its summary, ``spring_checks.csv`` and one
    warning per broken limit (nothing when no spring gives its geometry).

    Parameters
    ----------
    result : casadi_model.results.StudyResult
        The study result (changed in place).
    frame : pandas.DataFrame
        The table of :func:`spring_check_frame`.

    Returns
    -------
    casadi_model.results.StudyResult
        ``result`` itself.
    """
    if frame.empty:
        return result
    result.summary["spring_checks"] = check_summary(frame)
    result.tables["spring_checks"] = frame
    result.warnings.extend(f"springs: warning: {w}" for w in broken_limits(frame))
    return result
