"""``kind: tolerance`` -- the pump under manufacturing scatter (Monte Carlo, Sobol indices).

Study keys:

* ``scatter``: list of ``{target, parameter, distribution, relative_sd | sd |
  relative_half_width | half_width, per_spring}`` or ``{parameter: mass.m, ...}`` (any entry of
  the parameter vector; see :mod:`casadi_model.sampling`);
* ``samples`` (with ``sobol_indices: true`` SALib's base N, a power of two: ``N (2 D + 2)``
  evaluations), ``sampler`` (``sobol`` | ``lhs`` | ``random``), ``seed``;
* ``speeds: {start_rad_s, stop_rad_s, count}`` or ``speed``: the band of the transmitted force
  and of the resonance risk; ``margin`` (default 0.10);
* ``execution: {scheduler, workers, chunk_size}`` (:mod:`casadi_model.engine`).

Outputs: ``samples.parquet`` (one row per evaluation, in sample order, streamed chunk by chunk
into the results folder), ``summary.json`` (``samples``, ``evaluations``, ``unphysical``,
``statistics``, ``resonance_risk``, ``sobol``), ``notes.md`` and the figures ``frequencies``,
``force_cdf`` and (with Sobol indices) ``sobol``. The statistics are computed after the table is
written, column by column from the file, so memory stays bounded by a chunk plus one column.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..assembly import model_for, parameter_vector
from ..engine import Execution, check_reachable, execution_from, map_chunks
from ..errors import ModelError, StudyError
from ..modal import eigenmodes
from ..notes.tolerance import tolerance_notes
from ..plotting import new_figure, save_figure
from ..pump import Study
from ..results import ChunkedTable, StudyResult, write_chunked, write_json
from ..sampling import scatter_spec
from ..tolerance import (
    OMEGA_COLUMNS,
    OUTPUT_COLUMNS,
    Reference,
    TolerancePlan,
    evaluate_chunk,
    summarise,
)

DEFAULT_MARGIN = 0.10


def band_speeds(study: Study) -> np.ndarray:
    """The band's speeds (rad/s): ``speeds`` as a uniform grid, or the one ``speed``."""
    s = study.settings
    if ("speeds" in s) == ("speed" in s):
        raise StudyError(
            study.source,
            "speeds",
            "exactly one of speeds or speed",
            "both" if "speeds" in s else None,
        )
    if "speed" in s:
        return np.array([float(s["speed"])])
    sp = s["speeds"]
    if sp["stop_rad_s"] < sp["start_rad_s"]:
        raise StudyError(
            study.source,
            "speeds.stop_rad_s",
            f"a speed >= start_rad_s ({sp['start_rad_s']})",
            sp["stop_rad_s"],
        )
    return np.linspace(sp["start_rad_s"], sp["stop_rad_s"], sp["count"])


def reference_of(study: Study, speeds: np.ndarray) -> Reference:
    """The nominal pump's layout, modes (from the model's M and K) and the band."""
    pump = study.pump
    model = model_for(pump)
    p0 = parameter_vector(pump)
    modal = eigenmodes(model.evaluate("stiffness_matrix", p0), model.evaluate("mass_matrix", p0))
    return Reference(
        len(pump.springs),
        tuple(pump.excitation.harmonics),
        p0,
        modal.shapes,
        modal.mass_matrix,
        speeds,
        float(study.settings.get("margin", DEFAULT_MARGIN)),
    )


#: the smallest Saltelli base N with sobol_indices (below it the estimates and their bootstrap
#: intervals are noise: N = 1 gives S1 = 1.37 with a 4e-16 interval)
MIN_SOBOL_BASE = 16


def plan_of(study: Study, execution: Execution | None = None) -> TolerancePlan:
    """The study's :class:`~casadi_model.tolerance.TolerancePlan` (validates every key)."""
    s = study.settings
    spec = scatter_spec(study.pump, s["scatter"], study.source)
    execution = execution or execution_from(s)
    samples = int(s["samples"])
    saltelli = bool(s.get("sobol_indices", False))
    chunk = execution.chunk_rows
    evaluations = samples
    if saltelli:
        if samples & (samples - 1) or samples < MIN_SOBOL_BASE:
            raise StudyError(
                study.source,
                "samples",
                f"a power of two >= {MIN_SOBOL_BASE} with sobol_indices (SALib's base N; "
                "fewer gives indices and intervals without meaning)",
                samples,
            )
        per = 2 * spec.dimension + 2
        evaluations = samples * per
        chunk = max(1, chunk // per) * per
    return TolerancePlan(
        reference_of(study, band_speeds(study)),
        spec,
        s.get("sampler", "sobol"),
        int(s["seed"]),
        evaluations,
        chunk,
        saltelli,
    )


def check(study: Study) -> None:
    """Validate the scatter against the pump, the band, the Sobol settings and the scheduler."""
    plan_of(study)
    check_reachable(execution_from(study.settings), study.source)


@dataclass
class StreamedStudyResult(StudyResult):
    """A StudyResult whose tables are written first, then summarised from the written files.

    ``finish(directory, header)`` returns ``(summary, texts, figures)`` computed from the files the
    tables left in ``directory``; :meth:`save` merges them in before writing the rest, so
    after ``save`` :attr:`summary` is complete.
    """

    finish: Callable[[Path, dict], tuple[dict, dict, dict]] | None = field(default=None)

    def save(self, directory) -> None:
        directory = Path(directory)
        for name, table in self.tables.items():
            write_chunked(directory / f"{name}.{table.fmt}", table)
        summary, texts, figs = self.finish(directory, self.summary)
        self.summary.update(summary)
        self.texts.update(texts)
        self.figures.update(figs)
        write_json(directory / "summary.json", self.summary)
        for name, text in self.texts.items():
            (directory / name).write_text(text, encoding="utf-8")
        for name in self.figures:
            save_figure(self.figure(name), directory / f"{name}.png")


def column_reader(path: Path) -> Callable[[str], np.ndarray]:
    """``name -> numpy column`` of a Parquet file (one column in memory at a time)."""
    import pyarrow.parquet as pq

    return lambda name: pq.read_table(path, columns=[name]).column(name).to_numpy()


def frequency_histograms(read, plan: TolerancePlan, title: str):
    """``make(ax=None) -> Figure``: a histogram per tracked mode, band and margins drawn."""
    lo, hi = float(plan.reference.speeds.min()), float(plan.reference.speeds.max())
    m = plan.reference.margin

    def make(ax=None):
        fig, axes = new_figure(2, 3, figsize=(11, 6)) if ax is None else (ax.figure, None)
        axes = np.atleast_1d(axes if axes is not None else ax).ravel()
        for k, (a, col) in enumerate(zip(axes, OMEGA_COLUMNS)):
            v = read(col)
            v = v[np.isfinite(v)]
            if v.size == 0:
                continue
            a.hist(v, bins=60, color="C0", label="samples")
            span = (v.min(), v.max())
            for h in plan.reference.harmonics:
                a.axvspan(
                    h * lo, h * hi, color="C3", alpha=0.25, label=f"{h} x band" if k == 0 else None
                )
                a.axvspan(
                    h * lo * (1 - m),
                    h * hi * (1 + m),
                    color="C3",
                    alpha=0.1,
                    label=f"{h} x band +- margin" if k == 0 else None,
                )
            pad = 0.05 * (span[1] - span[0] or 1.0)
            a.set_xlim(span[0] - pad, span[1] + pad)
            a.text(
                0.02,
                0.97,
                _band_distance(span, plan),
                transform=a.transAxes,
                va="top",
                fontsize="small",
            )
            a.set_xlabel(f"omega{k + 1} (rad/s)")
            a.set_ylabel("samples")
        axes[0].legend(loc="upper right", fontsize="small")
        fig.suptitle(f"{title}: natural frequencies (band {lo:.1f}-{hi:.1f} rad/s, margin {m:.0%})")
        return fig

    return make


def _band_distance(span, plan: TolerancePlan) -> str:
    """Where the nearest harmonic of the band (with its margin) lies relative to ``span``."""
    lo, hi = float(plan.reference.speeds.min()), float(plan.reference.speeds.max())
    m = plan.reference.margin
    edges = [(h * lo * (1 - m), h * hi * (1 + m), h) for h in plan.reference.harmonics]
    if any(a <= span[1] and b >= span[0] for a, b, _ in edges):
        return "band +- margin overlaps"
    gaps = [
        (a - span[1], f"{h} x band +- margin from {a:.1f} rad/s")
        if a > span[1]
        else (span[0] - b, f"{h} x band +- margin up to {b:.1f} rad/s")
        for a, b, h in edges
    ]
    return min(gaps)[1]


def force_cdf(read, title: str):
    """``make(ax=None) -> Figure``: the empirical CDF of the worst transmitted force."""

    def make(ax=None):
        fig, ax = new_figure() if ax is None else (ax.figure, ax)
        v = np.sort(read("transmitted_force_worst_N"))
        v = v[np.isfinite(v)]
        q = np.linspace(0, 1, min(v.size, 2001))
        ax.plot(np.quantile(v, q), q, color="C0", label="samples")
        for p in (0.05, 0.5, 0.95):
            ax.axvline(np.quantile(v, p), color="0.5", ls=":", lw=0.8)
        ax.set_xlabel("worst transmitted force over the band (N)")
        ax.set_ylabel("cumulative probability")
        ax.set_title(
            f"{title}:\nworst transmitted force over the band (dotted: p05, p50, p95)",
            fontsize="medium",
        )
        ax.legend()
        return fig

    return make


SOBOL_PANELS = ("transmitted_force_worst_N", "sag_m")


def sobol_bars(summary: dict, title: str):
    """``make(ax=None) -> Figure``: first-order and total indices (95 % CI) per factor."""

    def make(ax=None):
        fig, axes = new_figure(1, 2, figsize=(11, 5)) if ax is None else (ax.figure, [ax])
        for a, out in zip(np.atleast_1d(axes), SOBOL_PANELS):
            s = summary["sobol"].get(out)
            if not s:
                continue
            names = list(s)
            y = np.arange(len(names))
            a.barh(
                y - 0.2,
                [s[n]["S1"] for n in names],
                0.4,
                xerr=[s[n]["S1_conf"] for n in names],
                label="first order S1",
            )
            a.barh(
                y + 0.2,
                [s[n]["ST"] for n in names],
                0.4,
                xerr=[s[n]["ST_conf"] for n in names],
                label="total ST",
            )
            a.set_yticks(y, names, fontsize="small")
            a.set_xlabel(f"Sobol index of {out} (-)")
            a.legend(fontsize="small")
        fig.suptitle(f"{title}: Sobol indices (95 % confidence)")
        return fig

    return make


def figure_makers(read, plan: TolerancePlan, summary: dict, title: str) -> dict:
    """The study's figures as ``name -> make(ax=None) -> Figure``."""
    makes = {
        "frequencies": frequency_histograms(read, plan, title),
        "force_cdf": force_cdf(read, title),
    }
    if plan.saltelli:
        makes["sobol"] = sobol_bars(summary, title)
    return makes


def _finish(study: Study, plan: TolerancePlan):
    def finish(directory: Path, header: dict):
        read = column_reader(directory / "samples.parquet")
        physical = read("physical")
        if physical.size and not physical.any():
            raise ModelError(
                f"{study.source}: scatter: every one of the {physical.size} samples leaves the "
                "pump unphysical (mass matrix or stiffness not positive definite): nothing to "
                "summarise; narrow the scatter"
            )
        summary = summarise(read, plan)
        makes = figure_makers(read, plan, summary, study.title)
        notes = tolerance_notes(study, plan, {**header, **summary})
        return summary, {"notes.md": notes}, makes

    return finish


def run(study: Study) -> StudyResult:
    """The tolerance study: a plan now; the samples are evaluated as ``save`` streams them."""
    execution = execution_from(study.settings)
    plan = plan_of(study, execution)
    check_reachable(execution, study.source)

    def chunks():
        return map_chunks(
            evaluate_chunk,
            plan,
            plan.chunks,
            execution,
            label=f"{study.name} chunks",
            source=study.source,
        )

    header = {
        "study": study.name,
        "kind": study.kind,
        "title": study.title,
        "sampler": "saltelli" if plan.saltelli else plan.sampler,
        "seed": plan.seed,
        "samples": int(study.settings["samples"]),
        "evaluations": plan.evaluations,
        "chunk_rows": plan.chunk_rows,
        "factors": list(plan.spec.factors),
        "factor_entries": list(plan.spec.entries),
        "scattered_inputs": list(plan.spec.columns),
        "band_rad_s": [float(plan.reference.speeds.min()), float(plan.reference.speeds.max())],
        "band_speeds": int(plan.reference.speeds.size),
        "margin": plan.reference.margin,
        "harmonics": list(plan.reference.harmonics),
        "outputs": list(OUTPUT_COLUMNS),
        "mode_columns": list(OMEGA_COLUMNS),
    }
    return StreamedStudyResult(
        summary=header,
        tables={"samples": ChunkedTable(chunks, fmt="parquet")},
        finish=_finish(study, plan),
    )
