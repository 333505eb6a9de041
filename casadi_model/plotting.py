"""Figures for engineers: labelled axes with units, legends, the paper's values marked.

All figures go through :func:`save_figure`, which fixes the metadata (no date, no software
version string, fixed SVG hash salt) so that a rerun writes byte-identical files and leaves
``git status`` clean. Matplotlib runs on the non-interactive Agg backend.

One function per figure type; each takes data (arrays, frames) and a path, never a study.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

STYLE = {
    "figure.figsize": (7.0, 4.2),
    "figure.dpi": 100,
    "savefig.dpi": 110,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "font.size": 9,
    "legend.fontsize": 8,
    "axes.titlesize": 10,
    "svg.hashsalt": "casadi-model",
    "path.simplify": False,
}
PAPER_STYLE = {"color": "black", "marker": "x", "linestyle": "none", "markersize": 7}


def new_figure(nrows: int = 1, ncols: int = 1, **kwargs):
    """A figure and axes created under the package style."""
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(nrows, ncols, **kwargs)
    return fig, axes


def save_figure(fig, path) -> None:
    """Save deterministically (PNG or SVG by suffix) and close the figure."""
    path = Path(path)
    with plt.rc_context(STYLE):
        fig.tight_layout()
        if path.suffix == ".svg":
            fig.savefig(path, metadata={"Date": None, "Creator": None})
        else:
            fig.savefig(path, metadata={"Software": None})
    plt.close(fig)


def plot_natural_frequencies(omega_rad_s, labels, paper_rad_s, path, title="") -> None:
    """Bar chart of natural frequencies in the paper's f1..f6 order, paper values marked.

    Parameters
    ----------
    omega_rad_s : sequence of float
        Our frequencies (rad/s), in the paper's order.
    labels : sequence of str
        Bar labels (``"f1 (x)"`` ...).
    paper_rad_s : sequence of float or None
        Published values in the same order (None: not marked).
    path : path-like
        Output PNG.
    title : str
        Axes title.
    """
    fig, ax = new_figure()
    pos = np.arange(len(omega_rad_s))
    ax.bar(pos, omega_rad_s, color="tab:blue", alpha=0.8, label="this model")
    if paper_rad_s is not None:
        ax.plot(pos, paper_rad_s, label="paper (Table 2)", **PAPER_STYLE)
    for x, w in zip(pos, omega_rad_s):
        ax.annotate(f"{w:.2f}", (x, w), ha="center", va="bottom", fontsize=7)
    ax.set_xticks(pos, labels)
    ax.set_ylabel("natural frequency $\\omega$ (rad/s)")
    ax.set_title(title)
    ax.legend(loc="upper left")
    save_figure(fig, path)


# ---------------------------------------------------------------- responses (Figs. 5-12)

LINESTYLES = ("-", "--", ":", "-.")


def plot_time_history(t_s, values, labels, ylabel, path, title="", references=()) -> None:
    """Time history of three DOF (solid, dashed, dotted, as in the paper's Figs. 5-6).

    Parameters
    ----------
    t_s : (n,) array_like
        Times (s).
    values : (n, 3) array_like
        The three DOF, in the unit of ``ylabel``.
    labels : sequence of 3 str
        Legend labels.
    ylabel : str
        Axis label with unit.
    path : path-like
        Output PNG.
    title : str
    references : sequence of (value, label)
        Horizontal reference lines (e.g. twice the static sag).
    """
    fig, ax = new_figure()
    values = np.asarray(values)
    for k, label in enumerate(labels):
        ax.plot(t_s, values[:, k], LINESTYLES[k], lw=0.9, label=label)
    for value, label in references:
        ax.axhline(value, color="grey", lw=0.7, ls="-.", label=label)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(loc="best")
    save_figure(fig, path)


def plot_sweep(curves, ylabel, path, title="", natural=(), paper_points=(), running_speed=None,
               note="") -> None:
    """Response against speed on a log amplitude axis, natural frequencies marked.

    Parameters
    ----------
    curves : sequence of (omega_rad_s, values, label, linestyle)
        Non-finite and non-positive values are left out (``inf`` marks undamped resonances).
    ylabel : str
        Axis label with unit.
    path : path-like
        Output PNG.
    title : str
    natural : sequence of (omega_rad_s, label, driven[, color])
        Vertical lines at natural frequencies (dotted when the force does not drive the mode;
        an empty label draws the line only).
    paper_points : sequence of (omega_rad_s, value, label)
        Published values, marked with :data:`PAPER_STYLE`.
    running_speed : float, optional
        Marked with a vertical dash-dot line (rad/s).
    note : str
        Small text in the lower right corner (e.g. "undamped: peaks unbounded").
    """
    fig, ax = new_figure()
    for k, (omega, values, label, style) in enumerate(curves):
        omega = np.asarray(omega)
        values = np.asarray(values, dtype=float)
        ok = np.isfinite(values) & (values > 0)
        ax.plot(omega[ok], values[ok], style, lw=0.9, label=label, color=f"C{k}")
    for omega, label, driven, *color in natural:
        ax.axvline(omega, color=color[0] if color else "grey", lw=0.6,
                   ls="-" if driven else ":", alpha=0.8)
        if label:
            ax.annotate(label, (omega, 1.0), xycoords=("data", "axes fraction"), rotation=90,
                        ha="right", va="top", fontsize=6, color="dimgrey")
    for k, (omega, value, label) in enumerate(paper_points):
        marker = ("x", "+", "*", "1", "D")[k % 5]
        ax.plot([omega], [value], label=label, **{**PAPER_STYLE, "marker": marker})
    if running_speed is not None:
        ax.axvline(running_speed, color="black", lw=0.8, ls="-.",
                   label=f"running speed {running_speed:g} rad/s")
    ax.set_yscale("log")
    ax.set_xlabel("crank speed $\\Omega$ (rad/s)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    if note:
        ax.text(0.99, 0.01, note, transform=ax.transAxes, ha="right", va="bottom", fontsize=6,
                color="dimgrey")
    ax.legend(loc="upper right", fontsize=7)
    save_figure(fig, path)


def plot_energy_ranking(variants, measures, path, title="", paper=None) -> None:
    """Grouped bars: each measure per variant as a ratio to the baseline variant (log axis).

    Parameters
    ----------
    variants : sequence of str
        Variant names (bar groups), one of them ``"baseline"`` (the reference; else the first).
    measures : dict of str to sequence of float
        Label -> value per variant (any unit: each is divided by its baseline value).
    path : path-like
        Output PNG.
    title : str
    paper : sequence of float or None, optional
        The paper's total energy per variant (None entries skipped), marked as ratios over
        the first measure's bars.
    """
    fig, ax = new_figure()
    ref = list(variants).index("baseline") if "baseline" in variants else 0
    pos = np.arange(len(variants))
    width = 0.8 / max(len(measures), 1)
    for k, (label, values) in enumerate(measures.items()):
        values = np.asarray(values, dtype=float)
        ratio = values / values[ref]
        x = pos - 0.4 + width * (k + 0.5)
        # bars grow from the reference (ratio 1) up or down: on a log axis that is the honest
        # baseline, where a bar from the axis floor would have an arbitrary length
        ax.bar(x, ratio - 1.0, width, bottom=1.0, label=label, color=f"C{k}", alpha=0.85)
        for xi, r in zip(x, ratio):
            ax.annotate(f"{r:.3g}", (xi, r), ha="center", va="bottom" if r >= 1 else "top",
                        fontsize=6)
    if paper is not None and paper[ref]:
        first_bar = -0.4 + width * 0.5  # over the first measure (the paper convention)
        pts = [(i + first_bar, v / paper[ref]) for i, v in enumerate(paper) if v is not None]
        ax.plot([i for i, _ in pts], [r for _, r in pts], label="paper KE + PE (Table 2)",
                **PAPER_STYLE)
    ax.set_yscale("log")
    ax.axhline(1.0, color="black", lw=0.8)
    ax.set_xticks(pos, variants)
    ax.set_ylabel(f"ratio to {variants[ref]} (-), log scale")
    ax.set_title(title)
    ax.legend(loc="best", fontsize=7)
    save_figure(fig, path)

