"""``kind: transient`` -- a start and a stop: the pump driven through a speed profile, its
resonance crossings and the clearance to the shell.

Study keys: ``profile: [{t_s, speed_rad_s}, ...]`` (required; piecewise-linear crank speed,
times increasing, speeds >= 0, at least two knots; the crank at top dead centre at the first
knot), ``samples`` (required; equally spaced output times, >= 2), ``damping_ratio`` (modal,
default 0 as in the paper), ``force: exact | harmonics`` (default ``exact``), ``initial:
static | unloaded`` (default ``static``), ``tolerances: {reltol, abstol}`` (CVODES, default
1e-12 / 1e-15 as ``time_history``) and ``clearance: [{name, point_m, direction, gap_m}, ...]``
(``direction`` a 3-vector, normalised, or ``radial_xy`` / ``radial``; the gaps are
assumptions a user sets).

Outputs: ``transient.csv`` (``t_s, speed_rad_s``, the six DOF from the unloaded position, one
``<point>_excursion_m`` per clearance point from its static position, ``transmitted_force_N``
the norm of the dynamic spring + damper force on the shell), ``summary.json`` (per point
``max_excursion_m``, ``time_of_max_s``, ``margin_m``; the peak transmitted force and its time;
``crossings``; the energy balance of the integration), ``excursion_time.png`` and
``excursion_speed.png`` (the run-up diagram) and ``notes.md``
(:mod:`casadi_model.notes.transient`).
"""

from __future__ import annotations

import textwrap

import numpy as np

from ..notes import transient as transient_notes
from ..plotting import mark_lines, new_figure, wrap_title
from ..pump import Study
from ..results import StudyResult
from ..spring_checks import attach, designed, spring_check_frame, transient_amplitudes
from ..transient import (
    TOLERANCES,
    ClearancePoint,
    SpeedProfile,
    Transient,
    clearance_points_from,
    force_harmonics,
    speed_profile_from,
    transient,
)


def profile_from(study: Study) -> SpeedProfile:
    """The study's :class:`SpeedProfile`; times must increase strictly."""
    return speed_profile_from(study.settings["profile"], study.source)


def clearance_from(study: Study) -> tuple[ClearancePoint, ...]:
    """The study's clearance points; directions non-zero, names unique."""
    return clearance_points_from(study.settings.get("clearance", []), study.source)


def check(study: Study) -> None:
    """Run-time checks without running: times increase, directions non-zero, names unique."""
    profile_from(study)
    clearance_from(study)


def summarise(tr: Transient, settings: dict) -> dict:
    """The summary entries of a transient."""
    k = int(np.argmax(tr.transmitted_N))
    residual = np.abs(tr.energy_residual_J()).max()
    scale = max(np.abs(tr.work_J).max(), tr.mechanical_energy_J().max())
    return {
        "settings": settings,
        "static_displacement": tr.static + 0.0,
        "clearance": tr.clearance_summary(),
        "knocks": any(c["knocks"] for c in tr.clearance_summary().values()),
        "transmitted_force": {
            "peak_N": float(tr.transmitted_N[k]),
            "time_s": float(tr.t_s[k]),
            "speed_rad_s": float(tr.speed_rad_s[k]),
            "phase": tr.phase(k),
        },
        "crossings": tr.crossings,
        "energy_balance": {
            "max_residual_J": float(residual),
            "scale_J": float(scale),
            "relative": float(residual / scale),
        },
    }


def _mark_crossings(ax, crossings, key: str) -> None:
    """Dotted lines where h Omega = omega_j; labels ``m<mode> h<harmonic>`` where they do not
    touch, the others listed under the plot (:func:`casadi_model.plotting.mark_lines`)."""
    marks = [(c[key], f"m{c['mode']} h{c['harmonic']}", True, "0.6", ":") for c in crossings]
    left = mark_lines(ax, marks)
    if crossings:
        ax.plot(
            [],
            [],
            color="0.6",
            linestyle=":",
            linewidth=0.8,
            label="$h\\Omega = \\omega_j$ (driven mode)",
        )
    if left:
        unit = "s" if key == "t_s" else "rad/s"
        where = [f"{lb} at {x:.3g} {unit}" for x, lb, *_ in marks if lb in left]
        ax.text(
            0.01,
            0.87,
            "\n".join(textwrap.wrap("also crossed: " + ", ".join(dict.fromkeys(where)), 120)),
            transform=ax.transAxes,
            fontsize=5.5,
            color="0.35",
            va="top",
        )


def _leave_room(ax, tr: Transient) -> None:
    top = max([pt.gap_m for pt in tr.points] + [float(np.nanmax(tr.excursion, initial=0))])
    ax.set_ylim(top=1.45 * top * 1e3)  # room above the gaps for the crossing labels and list


def excursion_time_figure(tr: Transient, title: str, ax=None):
    """Excursion of each clearance point against time, gaps dashed, crossings dotted."""
    fig, ax = new_figure() if ax is None else (ax.figure, ax)
    for i, pt in enumerate(tr.points):
        (line,) = ax.plot(tr.t_s, tr.excursion[:, i] * 1e3, linewidth=0.6, label=pt.name)
        ax.axhline(pt.gap_m * 1e3, color=line.get_color(), linestyle="--", label=f"{pt.name} gap")
    _mark_crossings(ax, tr.crossings, "t_s")
    _leave_room(ax, tr)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("excursion from static position (mm)")
    ax.set_title(wrap_title(title))
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3, frameon=False)
    return fig


def excursion_speed_figure(tr: Transient, title: str, ax=None):
    """Run-up diagram: excursion against crank speed, run-up solid, coast-down dashed."""
    fig, ax = new_figure() if ax is None else (ax.figure, ax)
    dw = np.gradient(tr.speed_rad_s, tr.t_s)
    for i, pt in enumerate(tr.points):
        up = np.where(dw > 0, tr.excursion[:, i], np.nan) * 1e3
        down = np.where(dw < 0, tr.excursion[:, i], np.nan) * 1e3
        (line,) = ax.plot(tr.speed_rad_s, up, linewidth=0.6, label=f"{pt.name} run-up")
        ax.plot(
            tr.speed_rad_s,
            down,
            linewidth=0.6,
            linestyle="--",
            color=line.get_color(),
            label=f"{pt.name} coast-down",
        )
        ax.axhline(
            pt.gap_m * 1e3,
            color=line.get_color(),
            linestyle="-.",
            linewidth=0.8,
            label=f"{pt.name} gap",
        )
    unique = {(c["mode"], c["harmonic"]): c for c in tr.crossings}
    _mark_crossings(ax, list(unique.values()), "speed_rad_s")
    _leave_room(ax, tr)
    ax.set_xlabel("crank speed (rad/s)")
    ax.set_ylabel("excursion from static position (mm)")
    ax.set_title(wrap_title(title))
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3, frameon=False)
    return fig


def run(study: Study) -> StudyResult:
    """Integrate the study's pump through its profile."""
    profile, points = profile_from(study), clearance_from(study)
    s = study.settings
    tol = {**TOLERANCES, **s.get("tolerances", {})}
    settings = {
        "profile": s["profile"],
        "samples": s["samples"],
        "damping_ratio": s.get("damping_ratio", 0.0),
        "force": s.get("force", "exact"),
        "initial": s.get("initial", "static"),
        "integrator": {"method": "cvodes", **tol},
    }
    tr = transient(
        study.pump,
        profile,
        s["samples"],
        settings["damping_ratio"],
        settings["force"],
        settings["initial"],
        points,
        tol["reltol"],
        tol["abstol"],
        label=study.name,
    )
    summary = {
        "study": study.name,
        "kind": study.kind,
        "title": study.title,
        "reproduces": study.reproduces,
        **summarise(tr, settings),
        "resolution": {
            "output_step_s": tr.resolution.output_dt_s,
            "fastest_period_s": tr.resolution.fastest_period_s,
            "integration_steps_per_output_step": tr.resolution.fine,
        },
    }
    warnings = []
    if tr.resolution.under_resolved:
        warnings.append(f"samples: warning: {tr.resolution.warning()}")
        summary["warnings"] = warnings
    figures = {
        "excursion_time": lambda ax=None: excursion_time_figure(
            tr, f"{study.title}: clearance excursions against time", ax=ax
        ),
        "excursion_speed": lambda ax=None: excursion_speed_figure(
            tr, f"{study.title}: run-up diagram (excursion against speed)", ax=ax
        ),
    }
    result = StudyResult(
        summary=summary,
        tables={"transient": tr.to_frame()},
        figures=figures,
        texts={"notes.md": transient_notes.render(study.name, study.title, summary)},
        warnings=warnings,
    )
    return attach(result, transient_frame(study.pump, tr, settings["force"]))


def transient_frame(pump, tr, force: str = "exact"):
    """The checks with the largest axial force excursion of a transient (surge ratios at its
    highest speed, for the harmonics of its force model)."""
    if not designed(pump):
        return spring_check_frame(pump)  # empty
    amplitudes = transient_amplitudes(pump, tr.x, tr.static)
    speed = float(np.max(tr.speed_rad_s))
    return spring_check_frame(pump, amplitudes, speed, force_harmonics(pump, force))
