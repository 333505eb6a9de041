"""``kind: time_history`` -- the response from rest to the gravity step plus the piston force
(the paper's Figs. 5 and 6).

Study keys: ``window: {t_end_s, samples}`` (required) and ``tolerances: {reltol, abstol}``
(CVODES, default 1e-12 / 1e-15).

Outputs: ``time_history.csv`` (``t_s, x_m, y_m, z_m, thx_rad, thy_rad, thz_rad``, the CVODES
solution), ``displacements.png`` (Fig. 5), ``rotations.png`` (Fig. 6), ``notes.md`` and
``summary.json`` (the integrator's largest error against the exact modal solution relative to
each DOF group's peak, peaks, the z range against twice the static sag, dominant frequencies,
and the steady-state first-harmonic amplitude for comparison).
"""

from __future__ import annotations

import numpy as np

from ..pump import Study

from ..schema import number_schema, object_schema
from ..plotting import plot_time_history
from ..response import steady_state
from ..results import StudyResult
from ..sweep import driven_modes
from ..time_history import TimeHistory, time_history

SETTINGS = {
    "window": object_schema({
        "t_end_s": number_schema("a window length in s, 0 < t_end <= 100", "s", exclusiveMinimum=0,
                        maximum=100),
        "samples": {"type": "integer", "minimum": 2, "maximum": 1_000_000},
    }, ("t_end_s", "samples")),
    "tolerances": object_schema({
        "reltol": number_schema("a relative tolerance 0 < tol < 1e-3", "1", exclusiveMinimum=0,
                       exclusiveMaximum=1e-3),
        "abstol": number_schema("an absolute tolerance 0 < tol < 1e-3", "SI", exclusiveMinimum=0,
                       exclusiveMaximum=1e-3),
    }),
}
REQUIRED = ["window"]
AGREEMENT = 1e-8

FIG5 = ("Displacement in x, y and z (solid, dashed and dotted lines) as a function of time",
        "No movement in y; x excited at the frequency of 361 rad/s; z moves due to gravity with "
        "amplitude equal to twice the static displacement; the most important movement is in "
        "x.")
FIG6 = ("Rotations theta_x, theta_y and theta_z (solid, dashed and dotted lines) as a function "
        "of time",
        "The main rotation is about y, at the excitation frequency, small because b = 0.01741 m "
        "is small; no theta_x, theta_z by symmetry.")


def free_vibration_peak(th: TimeHistory, steady, dof: int) -> float:
    """Peak of the exact response minus the steady state ``x_s + X_1 cos(Omega t)``."""
    ss = steady.displacement(th.t_s)[:, dof]
    return float(np.abs(th.exact[:, dof] - ss).max())


def driven_frequencies(th: TimeHistory, steady) -> list[float]:
    """Natural frequencies (rad/s) of the modes gravity or the piston force drives."""
    pump_modal = th.modal
    forces = np.column_stack([th.gravity_force, steady.force])
    return [float(w) for w, d in zip(pump_modal.omega_rad_s, driven_modes(pump_modal, forces))
            if d]


def summarise(th: TimeHistory, steady, window: dict, tol: dict) -> dict:
    """The summary entries of a time history."""
    err = th.max_error_relative()
    return {
        "window": window, "integrator": {"method": "cvodes", **tol},
        "max_error_relative": err, "agrees_with_exact": bool(max(err.values()) <= AGREEMENT),
        "agreement_tolerance": AGREEMENT,
        "speed_rad_s": th.speed_rad_s,
        "static_displacement": th.static + 0.0,
        "steady_amplitude_h1": steady.amplitude[:, 0].real + 0.0,
        "peak": th.peak(),
        "z_range_m": [float(th.x[:, 2].min()), float(th.x[:, 2].max())],
        "twice_static_sag_m": float(2 * th.static[2]),
        "dominant_frequency_rad_s": {d: th.dominant_frequency_rad_s(i)
                                     for d, i in (("x", 0), ("z", 2), ("thy", 4))},
        "driven_natural_frequencies_rad_s": driven_frequencies(th, steady),
        "free_vibration_peak": {"x_m": free_vibration_peak(th, steady, 0),
                                "thy_rad": free_vibration_peak(th, steady, 4)},
    }


def notes(study: Study, s: dict) -> str:
    """``notes.md`` for Figs. 5-6, with the computed checks."""
    pk, dom, amp = s["peak"], s["dominant_frequency_rad_s"], s["steady_amplitude_h1"]
    w = s["speed_rad_s"]
    zmin, zmax = s["z_range_m"]
    ratio = zmin / s["twice_static_sag_m"]
    x_at_speed = abs(dom["x"] - s["speed_rad_s"]) < 0.02 * s["speed_rad_s"]
    thy_main = pk["thy"] > max(pk["thx"], pk["thz"])
    return "\n".join([
        f"# {study.title}: notes", "",
        f"Study `studies/{study.name}.yaml`. Undamped response from rest (x = 0, x' = 0 at "
        "t = 0, the "
        "unloaded position) to the gravity step plus the piston force, crank at top dead "
        f"centre at t = 0, over {s['window']['t_end_s']:g} s ({s['window']['samples']} samples). "
        "CVODES (CasADi integrator) against the exact modal solution: largest error "
        f"{s['max_error_relative']['translations']:.1e} of the translation peak and "
        f"{s['max_error_relative']['rotations']:.1e} of the rotation peak "
        f"({'within' if s['agrees_with_exact'] else 'NOT within'} {AGREEMENT:g}).", "",
        "## displacements.png -- counterpart of the paper's Fig. 5",
        f"- Paper caption: \"{FIG5[0]}\"", f"- Paper text: {FIG5[1]}",
        f"- y: peak |y| = {pk['y']:.1e} m. Agree: the y-theta_x-theta_z block is not excited "
        "(exactly zero).",
        f"- z: between {zmin * 1e3:.4f} and {zmax * 1e3:.4f} mm; twice the static sag is "
        f"{s['twice_static_sag_m'] * 1e3:.4f} mm (ratio {ratio:.5f}). Agree: the gravity step "
        "makes z swing between 0 and twice the sag (the small excess comes from the coupling "
        "of z with x and theta_y in the x-z-theta_y block). The paper's \"amplitude equal to "
        "twice the static displacement\" is this peak-to-peak swing; in the zero-peak "
        "convention of this package it is an amplitude of one sag about the static position.",
        f"- x: the {s['speed_rad_s']:g} rad/s steady-state component has amplitude "
        f"{abs(amp[0]) * 1e3:.4f} mm, but from rest and undamped the step also starts free "
        "vibration at the driven natural frequencies that never decays (free-vibration peak "
        f"{s['free_vibration_peak']['x_m'] * 1e3:.4f} mm); "
        f"peak |x| = {pk['x'] * 1e3:.4f} mm and the dominant spectral frequency of x is "
        f"{dom['x']:.1f} rad/s (spectral resolution 2 pi / T = "
        f"{2 * np.pi / s['window']['t_end_s']:.1f} rad/s over this window, too coarse to tell "
        "the driven modes apart). "
        + (f"Agree: x moves at {w:g} rad/s." if x_at_speed else
           f"Partly agree: the {w:g} rad/s component is there but the free vibration dominates; "
           "the paper's curve may have omitted the transient."),
        f"- Largest movement: peak |z| = {pk['z'] * 1e3:.4f} mm against peak |x| = "
        f"{pk['x'] * 1e3:.4f} mm, but the z excursion is the static sag plus the free vibration "
        "the gravity step starts. At the running speed the steady vibration is x: "
        f"{abs(amp[0]) * 1e3:.4f} mm against z {abs(amp[2]) * 1e3:.2e} mm (first harmonic, "
        "zero-peak). Agree with \"the most important movement is in x\" for the vibration at "
        "running speed; disagree for the total motion from rest (the paper's optimisation "
        "section itself says the highest displacement is in z; FINDINGS.md s.6).", "",
        "## rotations.png -- counterpart of the paper's Fig. 6",
        f"- Paper caption: \"{FIG6[0]}\"", f"- Paper text: {FIG6[1]}",
        f"- Peaks: theta_x {pk['thx']:.1e}, theta_y {pk['thy']:.4e}, theta_z {pk['thz']:.1e} rad. "
        + ("Agree: theta_y is the only rotation." if thy_main else "Disagree: theta_y is not "
           "the main rotation."),
        f"- theta_y: the {w:g} rad/s component is {abs(amp[4]) * 1e3:.4f} mrad; the static "
        f"theta_y sag is {s['static_displacement'][4] * 1e3:.4f} mrad (the suspension is not "
        "symmetric about the CoM in x, so gravity tilts the pump), and the gravity step starts "
        "free theta_y vibration at the modes the step drives ("
        + ", ".join(f"{w:.2f}" for w in s["driven_natural_frequencies_rad_s"])
        + f" rad/s; free-vibration peak "
        f"{s['free_vibration_peak']['thy_rad'] * 1e3:.4f} mrad, dominant frequency "
        f"{dom['thy']:.1f} rad/s). Disagree with \"at the excitation frequency\" for a start "
        f"from rest; agree that the {w:g} rad/s rotation is small.",
        "",
    ])


def run(study: Study) -> StudyResult:
    """Integrate the study's pump from rest over its window."""
    window = study.settings["window"]
    tol = {"reltol": 1e-12, "abstol": 1e-15, **study.settings.get("tolerances", {})}
    th = time_history(study.pump, window["t_end_s"], window["samples"], tol["reltol"],
                      tol["abstol"])
    steady = steady_state(study.pump, source=study.source)
    summary = {"study": study.name, "kind": study.kind, "title": study.title,
               "reproduces": study.reproduces, **summarise(th, steady, window, tol)}
    sag = 2 * th.static[2]
    figures = {
        "displacements": lambda path: plot_time_history(
            th.t_s, th.x[:, 0:3] * 1e3, ("x", "y", "z"), "displacement (mm)", path,
            f"{study.title}: displacements (Fig. 5)",
            references=((sag * 1e3, "twice the static z sag"),)),
        "rotations": lambda path: plot_time_history(
            th.t_s, th.x[:, 3:6] * 1e3, ("$\\theta_x$", "$\\theta_y$", "$\\theta_z$"),
            "rotation (mrad)", path, f"{study.title}: rotations (Fig. 6)"),
    }
    return StudyResult(summary=summary, tables={"time_history": th.to_frame()},
                       figures=figures, texts={"notes.md": notes(study, summary)})
