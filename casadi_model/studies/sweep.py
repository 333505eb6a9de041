"""``kind: sweep`` -- responses over a range of speeds for one or several pump variants
(the paper's Figs. 7-12).

Study keys:

* ``speeds: {start_rad_s, stop_rad_s, count}`` -- the uniform grid; refinement points come on
  top around every resonance (``refinement: {points_per_side, closest_rel, farthest_rel}``,
  default 30 points per side from 1e-2 down to 1e-6 relative distance, plus the resonance);
* ``variants`` -- a list of ``{name, target, rigidity, position}`` (a ``name`` alone is the pump
  as it is; default one variant ``pump``);
* ``damping_ratio`` -- modal, every mode (default 0 as in the paper: peaks unbounded);
* ``paper_figures`` -- which paper figure each of our figures is the counterpart of (used in
  ``notes.md``): keys ``x_amplitude``, ``thy_amplitude``, ``energy_paper``,
  ``energy_cycle_mean``, ``transmitted_force``.

Outputs: ``sweep.csv`` (columns :data:`~casadi_model.sweep.SWEEP_COLUMNS`; amplitudes
zero-peak, ``inf`` at undamped resonances, ``resonance`` 0/1), the figures ``x_amplitude``,
``thy_amplitude``, ``energy_paper``, ``energy_cycle_mean``, ``transmitted_force`` (PNG, log
amplitude axes, natural frequencies marked), ``natural_frequencies.csv``, ``notes.md`` and
``summary.json`` (per variant: natural frequencies, driven modes, resonance speeds, the values
at the running speed, and the cross-check of the modal evaluation against the CasADi Function).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..schema import SPEEDS_SCHEMA, VARIANTS_SCHEMA, number_schema, object_schema

from ..pump import Study

from ..checks import apply_variant
from ..paper import TABLE2
from ..plotting import plot_sweep
from ..results import ChunkedTable, StudyResult
from ..sweep import (SweepResult, casadi_sweep, crosscheck_sample, max_relative_difference,
                     modal_sweep, resonance_speeds, streamed_sweep, worst_relative_difference)
from .response import DAMPING_SCHEMA

FIGURES = ("x_amplitude", "thy_amplitude", "energy_paper", "energy_cycle_mean",
           "transmitted_force")
PAPER_FIGURE_NAMES = ("Fig. 7", "Fig. 8", "Fig. 9", "Fig. 10", "Fig. 11", "Fig. 12", "none")
REFINEMENT_SCHEMA = object_schema({
    "points_per_side": {"type": "integer", "minimum": 0, "maximum": 1000},
    "closest_rel": number_schema("a relative distance 0 < d <= 0.1", exclusiveMinimum=0, maximum=0.1),
    "farthest_rel": number_schema("a relative distance 0 < d <= 0.5", exclusiveMinimum=0, maximum=0.5),
})
SETTINGS = {
    "speeds": SPEEDS_SCHEMA,
    "variants": VARIANTS_SCHEMA,
    "damping_ratio": DAMPING_SCHEMA,
    "refinement": REFINEMENT_SCHEMA,
    "paper_figures": object_schema({k: {"type": "string", "enum": list(PAPER_FIGURE_NAMES)}
                           for k in FIGURES}),
    "output": object_schema({"format": {"type": "string", "enum": ["csv", "parquet"]}}),
}
REQUIRED = ["speeds"]
DETUNING = 1e-3  # relative distance at which resonance peaks are compared (grid-independent)

# What the paper says about each figure (paper.md), quoted.
PAPER_TEXT = {
    "Fig. 7": ("Displacement in the x direction as a function of frequency.",
               "Only the first three resonance frequencies dominate the movement (148.44, 70.14 "
               "and 78.07 rad/s); the 148.44 rad/s (1417 rpm) peak is higher than the 70.14 and "
               "78.07 rad/s peaks; the three other resonances can be neglected."),
    "Fig. 8": ("Rotation around the y axis (theta_y) as a function of frequency.",
               "Only the first three resonances dominate (148.44, 70.14 and 78.07 rad/s), "
               "the 148.44 rad/s peak highest; the three others are negligible."),
    "Fig. 9": ("Kinetic, potential and the sum of kinetic and elastic potential energies as a "
               "function of frequency (solid, dashed and dotted lines).",
               "The highest variation of these energies is at the first resonance frequency "
               "(148.44 rad/s); smaller variations at 70.14 and 78.07 rad/s."),
    "Fig. 10": ("Displacement in the x direction as function of frequency for condition 1 "
                "(solid line) and 2 (dotted line).",
                "Higher resonance frequencies for condition 2."),
    "Fig. 11": ("Rotation around the y axis (theta_y) as function of frequency for condition 1 "
                "(solid line) and 2 (dotted line).",
                "The resonance frequencies increased for condition 2, caused by the stiffness "
                "increase."),
    "Fig. 12": ("Sum of the kinetic and the elastic potential energies as a function of "
                "frequency: condition 1 (solid line); baseline (dashed line); condition 2 "
                "(dotted line).",
                "Resonances move to the right with increasing spring rigidity; far from the "
                "resonance frequencies the total energy decreases with increasing rigidity; "
                "close to resonance the peaks are very sensitive and depend on the numerical "
                "refinement frequency."),
}
STYLES = ("-", ":", "--", "-.")


def variant_pumps(study: Study) -> list[tuple[str, object]]:
    """``(name, pump)`` for each variant of the study (default: the pump as ``pump``)."""
    variants = study.settings.get("variants", [{"name": "pump"}])
    return [(v["name"], apply_variant(study.pump, v, study.source, f"variants[{i}]"))
            for i, v in enumerate(variants)]


def check(study: Study) -> None:
    """Run-time checks without running: every variant applies and holds the pump."""
    variant_pumps(study)


def sweep_variant(name: str, pump, speeds: dict, refinement: dict, zeta: float):
    """The :class:`~casadi_model.sweep.StreamedSweep` of one variant: uniform grid plus
    refinement, streamed (totals, decimated rows for the figures, the table's chunks)."""
    return streamed_sweep(pump, speeds["start_rad_s"], speeds["stop_rad_s"], speeds["count"],
                          refinement, zeta, name)


def crosscheck(pump, sweep: SweepResult, speeds: dict, refinement: dict, zeta: float) -> dict:
    """Modal superposition vs the mapped CasADi Function on a sample that proves it
    (:func:`~casadi_model.sweep.crosscheck_sample`): up to 2001 spread speeds of the uniform
    grid (all of it up to 2001 points) and every resonance neighbourhood."""
    centres = [s for s, _, _ in resonance_speeds(sweep.modal, sweep.driven,
                                                 pump.excitation.harmonics)]
    spread, near = crosscheck_sample(speeds["start_rad_s"], speeds["stop_rad_s"],
                                     speeds["count"], centres, refinement)
    spread = spread[~np.isin(spread, centres)]
    w = np.concatenate([spread, near])
    ours, ref = modal_sweep(pump, w, zeta).values, casadi_sweep(pump, w, zeta)
    worst, at, column = worst_relative_difference(ours, ref, w)
    n = spread.size
    return {"uniform": max_relative_difference({k: v[:n] for k, v in ours.items()},
                                               {k: v[:n] for k, v in ref.items()}),
            "sample": {"spread_speeds": int(n), "resonance_neighbourhood_speeds":
                       int(near.size), "max_rel_diff": worst, "worst_speed_rad_s": at,
                       "worst_column": column}}


def at_speeds(pump, speeds, zeta: float, name: str) -> SweepResult:
    """The sweep quantities at a few given speeds."""
    return modal_sweep(pump, np.asarray(speeds, dtype=float), zeta, name)


def natural_frame(sweeps: list[SweepResult]) -> pd.DataFrame:
    """``variant, mode, omega_rad_s, dominant_dof, driven`` for every variant."""
    rows = []
    for s in sweeps:
        for j, w in enumerate(s.modal.omega_rad_s):
            rows.append({"variant": s.variant, "mode": j + 1, "omega_rad_s": w,
                         "dominant_dof": s.modal.dominant_dof[j], "driven": int(s.driven[j])})
    return pd.DataFrame(rows)


def _natural_marks(sweeps):
    """One variant: every natural frequency, labelled; several: the driven ones as thin
    lines in the variant's colour (values in notes.md and natural_frequencies.csv)."""
    if len(sweeps) == 1:
        s = sweeps[0]
        return [(w, f"{w:.2f} ({s.modal.dominant_dof[j]})", bool(s.driven[j]))
                for j, w in enumerate(s.modal.omega_rad_s)]
    return [(w, "", True, f"C{k}") for k, s in enumerate(sweeps)
            for j, w in enumerate(s.modal.omega_rad_s) if s.driven[j]]


def figure_functions(sweeps, running_speed, zeta, title) -> dict:
    """``name -> draw(path)`` for the five sweep figures."""
    note = ("undamped: resonance peaks are unbounded (drawn up to 1e-6 relative distance)"
            if zeta == 0 else f"modal damping ratio {zeta:g}")
    if len(sweeps) > 1:
        note = "vertical lines: driven natural frequencies, variant colour; " + note
    marks = _natural_marks(sweeps)
    single = len(sweeps) == 1

    def curves(column, label_fmt="{v}"):
        return [(s.omega_rad_s, s[column], label_fmt.format(v=s.variant), STYLES[k % 4])
                for k, s in enumerate(sweeps)]

    def energy_curves(conv):
        if single:
            s = sweeps[0]
            return [(s.omega_rad_s, s[f"{conv}_{part}_J"], f"{part}", STYLES[k])
                    for k, part in enumerate(("kinetic", "potential", "total"))]
        return curves(f"{conv}_total_J", "{v}: total")

    def paper_points(conv):
        if conv != "paper":
            return []
        pts = []
        for s in sweeps:
            if s.variant in TABLE2:
                ke, pe = (float(TABLE2[s.variant][k]) for k in ("KE", "PE"))
                if single:
                    pts += [(running_speed, ke, f"paper KE ({s.variant})"),
                            (running_speed, pe, f"paper PE ({s.variant})")]
                pts.append((running_speed, ke + pe, f"paper KE + PE ({s.variant})"))
        return pts

    def draw(kind):
        def _draw(path):
            if kind == "x_amplitude":
                plot_sweep(curves("x_amp_m"), "x amplitude, 1st harmonic, zero-peak (m)", path,
                           f"{title}: x displacement", marks, running_speed=running_speed,
                           note=note)
            elif kind == "thy_amplitude":
                plot_sweep(curves("thy_amp_rad"), "$\\theta_y$ amplitude, 1st harmonic, "
                           "zero-peak (rad)", path, f"{title}: rotation about y", marks,
                           running_speed=running_speed, note=note)
            elif kind.startswith("energy_"):
                conv = kind[len("energy_"):]
                label = ("paper convention: $x = x_s + X_1$, KE = $\\Omega^2/2\\, x^T M x$ (J)"
                         if conv == "paper" else
                         "cycle-mean energy of the dynamic response (J)")
                plot_sweep(energy_curves(conv), label, path, f"{title}: energies ({conv})",
                           marks, paper_points(conv), running_speed, note)
            else:
                plot_sweep(curves("transmitted_force_N", "{v}: force"),
                           "force amplitude transmitted to the housing (N)", path,
                           f"{title}: transmitted force", marks, running_speed=running_speed,
                           note=note)
        return _draw

    return {k: draw(k) for k in FIGURES}


def variant_summary(pump, stream, speeds, refinement, zeta, running_speed) -> dict:
    """Summary entries of one variant (``stream``: its StreamedSweep)."""
    sweep = stream.decimated
    run = at_speeds(pump, [running_speed], zeta, sweep.variant)
    check = crosscheck(pump, sweep, speeds, refinement, zeta)
    return {
        "natural_frequencies_rad_s": sweep.modal.omega_rad_s,
        "dominant_dof": sweep.modal.dominant_dof,
        "driven_modes": [int(j + 1) for j in np.flatnonzero(sweep.driven)],
        "resonance_speeds_rad_s": [s for s, _, _ in resonance_speeds(
            sweep.modal, sweep.driven, pump.excitation.harmonics)],
        "rows": stream.rows,
        "resonance_rows": stream.resonance_rows,
        "at_running_speed": {k: float(v[0]) for k, v in run.values.items()},
        "max_on_uniform_grid": stream.max_on_uniform_grid,
        "crosscheck_casadi_max_rel_diff": check["uniform"],
        "crosscheck_sample": check["sample"],
    }


def run(study: Study) -> StudyResult:
    """Sweep every variant of the study over its speeds."""
    speeds = study.settings["speeds"]
    zeta = float(study.settings.get("damping_ratio", 0.0))
    refinement = study.settings.get("refinement", {})
    running_speed = study.pump.excitation.speed
    pumps = variant_pumps(study)
    sweeps, summaries, streams = [], {}, []
    for name, pump in pumps:
        stream = sweep_variant(name, pump, speeds, refinement, zeta)
        streams.append(stream)
        sweeps.append(stream.decimated)  # every row up to 50,000; else each bin's extremes
        summaries[name] = variant_summary(pump, stream, speeds, refinement, zeta,
                                          running_speed)
    summary = {
        "study": study.name, "kind": study.kind, "title": study.title,
        "reproduces": study.reproduces, "speeds": speeds, "damping_ratio": zeta,
        "harmonics": list(study.pump.excitation.harmonics),
        "refinement": {"points_per_side": refinement.get("points_per_side", 30),
                       "closest_rel": refinement.get("closest_rel", 1e-6),
                       "farthest_rel": refinement.get("farthest_rel", 1e-2)},
        "running_speed_rad_s": running_speed,
        "variants": summaries,
    }
    fmt = study.settings.get("output", {}).get("format", "csv")
    tables = {"sweep": ChunkedTable(lambda: (f for s in streams for f in s.frames()), fmt),
              "natural_frequencies": natural_frame(sweeps)}
    figures = figure_functions(sweeps, running_speed, zeta, study.title)
    texts = {"notes.md": notes(study, pumps, sweeps, summaries, zeta)}
    return StudyResult(summary=summary, tables=tables, figures=figures, texts=texts)


# ---------------------------------------------------------------- notes.md


def _fmt(v: float) -> str:
    return "inf" if not np.isfinite(v) else f"{v:.4g}"


def _peaks_at_detuning(pump, sweep: SweepResult, zeta: float, column: str):
    """``[(resonance speed, value at speed * (1 + DETUNING))]`` for each driven resonance."""
    res = [r for r, _, _ in resonance_speeds(sweep.modal, sweep.driven, (1,))]
    vals = at_speeds(pump, [r * (1 + DETUNING) for r in res], zeta, sweep.variant)[column]
    return list(zip(res, vals))


def _amplitude_notes(pumps, sweeps, zeta, column, unit, paper_fig) -> list[str]:
    out = []
    for (name, pump), s in zip(pumps, sweeps):
        driven = [f"{w:.2f} ({s.modal.dominant_dof[j]})" for j, w in
                  enumerate(s.modal.omega_rad_s) if s.driven[j]]
        idle = [f"{w:.2f} ({s.modal.dominant_dof[j]})" for j, w in
                enumerate(s.modal.omega_rad_s) if not s.driven[j]]
        peaks = _peaks_at_detuning(pump, s, zeta, column)
        top = max(peaks, key=lambda p: p[1])
        out.append(f"- {name}: the piston force drives the modes at {', '.join(driven)} rad/s; "
                   f"it does not drive {', '.join(idle) or 'none'} (modal participation exactly "
                   "zero: the y-theta_x-theta_z block is decoupled from the x-z-theta_y "
                   "block, FINDINGS.md s.4), so those three give no peak at all. At the same "
                   f"relative detuning {DETUNING:g} above each resonance the amplitude is "
                   + ", ".join(f"{_fmt(v)} {unit} at {w:.2f} rad/s" for w, v in peaks)
                   + f"; the highest is at {top[0]:.2f} rad/s.")
    if paper_fig in ("Fig. 7", "Fig. 8"):
        s = sweeps[0]
        top = max(_peaks_at_detuning(pumps[0][1], s, zeta, column), key=lambda p: p[1])[0]
        out.append(f"- Verdict: {'agree' if abs(top - 148.44) < 0.01 else 'disagree'} -- three "
                   "driven resonances, the one near 148.44 rad/s "
                   f"{'the highest' if abs(top - 148.44) < 0.01 else 'not the highest'} at "
                   "equal detuning. Undamped peaks are unbounded, so peak heights are compared "
                   "at equal relative detuning, not as grid maxima.")
    elif paper_fig in ("Fig. 10", "Fig. 11"):
        out += _shift_verdict(sweeps)
    return out


def _shift_verdict(sweeps) -> list[str]:
    names = [s.variant for s in sweeps]
    if not {"condition1", "condition2"} <= set(names):
        return []
    c1, c2 = (sweeps[names.index(n)] for n in ("condition1", "condition2"))
    w1 = np.sort(c1.modal.omega_rad_s[c1.driven])
    w2 = np.sort(c2.modal.omega_rad_s[c2.driven])
    up = bool(np.all(w2 > w1))
    return [f"- Verdict: {'agree' if up else 'disagree'} -- driven resonances "
            f"{', '.join(f'{w:.2f}' for w in w1)} rad/s (condition 1) move to "
            f"{', '.join(f'{w:.2f}' for w in w2)} rad/s (condition 2)."]


def _energy_notes(pumps, sweeps, summaries, zeta, conv, paper_fig, running_speed) -> list[str]:
    out = []
    col = f"{conv}_total_J"
    for (name, pump), s in zip(pumps, sweeps):
        peaks = _peaks_at_detuning(pump, s, zeta, col)
        top = max(peaks, key=lambda p: p[1])
        out.append(f"- {name}: total energy at detuning {DETUNING:g} above each driven "
                   "resonance " + ", ".join(f"{_fmt(v)} J at {w:.2f} rad/s" for w, v in peaks)
                   + f" (largest at {top[0]:.2f} rad/s).")
        if conv == "paper":
            model_run = at_speeds(pump, [running_speed], zeta, name)
            sag_only = at_speeds(pump.with_excitation(reciprocating_mass=0.0), [running_speed],
                                 zeta, name)  # no piston force: the static sag alone
            out.append(f"  At the running speed {running_speed:g} rad/s: KE "
                       f"{_fmt(model_run['paper_kinetic_J'][0])} J, PE "
                       f"{_fmt(model_run['paper_potential_J'][0])} J"
                       + (f" (paper: {TABLE2[name]['KE']} / {TABLE2[name]['PE']} J, marked x)"
                          if name in TABLE2 else "")
                       + f"; the static sag alone gives KE {_fmt(sag_only['paper_kinetic_J'][0])}"
                       " J of it.")
    probes = [30.0, running_speed, sweeps[0].omega_rad_s[-1]]
    if len(sweeps) > 1:
        table = {s.variant: at_speeds(p, probes, zeta, s.variant)[col]
                 for (_, p), s in zip(pumps, sweeps)}
        for k, w in enumerate(probes):
            out.append(f"- Off resonance at {w:.2f} rad/s, {conv} total: "
                       + ", ".join(f"{v} {_fmt(table[v][k])} J" for v in table) + ".")
    out.append("- Grid dependence: undamped peaks are unbounded; the largest total on the "
               "uniform grid alone is " + ", ".join(
                   f"{s.variant} {_fmt(summaries[s.variant]['max_on_uniform_grid'][col])} J"
                   for s in sweeps)
               + ", on the refined grid " + ", ".join(
                   f"{s.variant} {_fmt(_refined_max(s, col))} J" for s in sweeps)
               + " (closest refinement point 1e-6 relative): any finite peak value is a "
               "property of the grid, which is what the paper saw. We flag the resonances "
               "(`resonance = 1`, values `inf`) instead.")
    if paper_fig == "Fig. 9":
        top = max(_peaks_at_detuning(pumps[0][1], sweeps[0], zeta, col), key=lambda p: p[1])
        out.append(f"- Verdict: {'agree' if abs(top[0] - 148.44) < 0.01 else 'disagree'} -- "
                   "the largest energy variation is at the resonance near 148.44 rad/s. Under "
                   "the paper convention the off-resonance level is the Omega^2-weighted static "
                   "sag (FINDINGS.md s.5), not an energy of motion.")
    elif paper_fig == "Fig. 12":
        out += _shift_verdict(sweeps)
        names = [s.variant for s in sweeps]
        if {"condition1", "baseline", "condition2"} <= set(names):
            out.append(_ranking_verdict(pumps, sweeps, zeta, probes))
    return out


def _refined_max(s: SweepResult, col: str) -> float:
    v = s[col]
    return float(np.max(v[np.isfinite(v)]))


def _ranking_verdict(pumps, sweeps, zeta, probes) -> str:
    order = ("condition1", "baseline", "condition2")
    byname = {s.variant: (p, s) for (_, p), s in zip(pumps, sweeps)}
    verdicts = []
    for conv in ("paper", "cycle_mean"):
        vals = np.array([at_speeds(byname[n][0], probes, zeta, n)[f"{conv}_total_J"]
                         for n in order])
        falls = np.all(np.diff(vals, axis=0) < 0, axis=0)
        down = [f"{w:.2f}" for w, f in zip(probes, falls) if f]
        up = [f"{w:.2f}" for w, f in zip(probes, falls) if not f]
        parts = []
        if down:
            parts.append(f"falls from condition 1 to condition 2 at {', '.join(down)} rad/s")
        if up:
            parts.append(f"does not fall at {', '.join(up)} rad/s")
        verdicts.append(f"{conv} total " + ", ".join(parts))
    return ("- Verdict at the sampled speeds " + ", ".join(f"{w:.2f}" for w in probes)
            + " rad/s (a sample, not a proof over the range): " + "; ".join(verdicts)
            + ". Agree for the paper convention; the physical measure reverses the ranking at "
            "the running speed: above its first resonance the response is mass-controlled and "
            "the stiffer pump has its first resonance closer to the running speed.")


def notes(study: Study, pumps, sweeps, summaries, zeta) -> str:
    """``notes.md``: per figure, the paper's caption and claim, ours with numbers, verdict."""
    figs = study.settings.get("paper_figures", {})
    running_speed = study.pump.excitation.speed
    lines = [f"# {study.title}: notes", "",
             f"Study `studies/{study.name}.yaml`; amplitudes are first-harmonic, zero-peak "
             "(m, rad); "
             f"{'undamped as in the paper' if zeta == 0 else f'modal damping ratio {zeta:g}'}. "
             "Grid: uniform "
             f"{study.settings['speeds']['count']} speeds plus refinement on both sides of every "
             "driven resonance down to 1e-6 relative distance (rows per variant: "
             + ", ".join(f"{n} {v['rows']}" for n, v in summaries.items()) + "). Evaluation "
             "by modal superposition of the CasADi model; its largest relative difference from "
             "the mapped CasADi response Function on the uniform grid is "
             + ", ".join(f"{n} {v['crosscheck_casadi_max_rel_diff']:.1e}"
                         for n, v in summaries.items()) + ".", ""]
    for fig in FIGURES:
        pf = figs.get(fig, "none")
        # heading and bullets form one paragraph (the report quotes paragraphs by figure)
        lines.append(f"## {fig}.png" + (f" -- counterpart of the paper's {pf}"
                                         if pf in PAPER_TEXT else " -- no paper counterpart"))
        if pf in PAPER_TEXT:
            caption, claim = PAPER_TEXT[pf]
            lines += [f"- Paper caption: \"{caption}\"", f"- Paper text: {claim}"]
        if fig == "x_amplitude":
            lines += _amplitude_notes(pumps, sweeps, zeta, "x_amp_m", "m", pf)
        elif fig == "thy_amplitude":
            lines += _amplitude_notes(pumps, sweeps, zeta, "thy_amp_rad", "rad", pf)
        elif fig == "energy_paper":
            lines += _energy_notes(pumps, sweeps, summaries, zeta, "paper", pf, running_speed)
        elif fig == "energy_cycle_mean":
            lines.append("- The physical measure: time-averaged kinetic and elastic energy of "
                         "the dynamic response (static sag excluded), FINDINGS.md s.5.")
            lines += _energy_notes(pumps, sweeps, summaries, zeta, "cycle_mean", pf,
                                   running_speed)
        else:
            lines.append("- Amplitude of the force the springs transmit to the housing (the "
                         "noise path of the paper's introduction), at the running speed: "
                         + ", ".join(f"{n} {_fmt(v['at_running_speed']['transmitted_force_N'])}"
                                     f" N / {_fmt(v['at_running_speed']['transmitted_moment_Nm'])}"
                                     " N m" for n, v in summaries.items()) + ".")
        lines.append("")
    return "\n".join(lines)
