"""Figures for engineers: labelled axes with units, legends, the paper's values marked.

Every ``plot_*`` function takes data (arrays, frames), never a study, and returns a
:class:`matplotlib.figure.Figure`: it draws into ``ax`` (and ``ax.figure``) when one is given,
else into a new figure made by :func:`new_figure`. Nothing is written; :func:`save_figure` saves
a figure with fixed metadata (no date, no software version string, fixed SVG hash salt) so that
a rerun writes byte-identical files and leaves ``git status`` clean.

Importing this module selects no matplotlib backend (a notebook keeps its inline figures):
figures are plain :class:`~matplotlib.figure.Figure` objects, not registered with pyplot, and
the command line selects Agg.

Speed axes carry a secondary axis in rpm (:func:`add_rpm_axis`, the conversion of
:func:`casadi_model.modal.rpm_of`).

Examples
--------
>>> fig = plot_time_history([0.0, 1.0], [[0, 0, 0], [1, 2, 3]], ("x", "y", "z"), "x (mm)")
>>> fig.axes[0].get_xlabel()
'time t (s)'
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .lazy import lazy_module
from .modal import rad_s_of, rpm_of

matplotlib = lazy_module("matplotlib")

if TYPE_CHECKING:
    from matplotlib.figure import Figure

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
    """A figure and axes created under the package style (a pyplot-free ``Figure``).

    Parameters
    ----------
    nrows, ncols : int
        Grid of axes.
    kwargs : dict
        ``figsize`` goes to the figure, the rest to :meth:`Figure.subplots` (``squeeze``...).

    Examples
    --------
    >>> fig, ax = new_figure()
    >>> fig.get_size_inches().tolist()
    [7.0, 4.2]
    """
    from matplotlib.figure import Figure

    fig_kw = {k: kwargs.pop(k) for k in ("figsize",) if k in kwargs}
    with matplotlib.rc_context(STYLE):
        fig = Figure(**fig_kw)
        axes = fig.subplots(nrows, ncols, **kwargs)
    return fig, axes


def figure_and_axes(ax=None):
    """``(figure, axes)``: ``ax`` and its figure when given, else a new one (:func:`new_figure`)."""
    if ax is not None:
        return ax.figure, ax
    return new_figure()


def save_figure(fig, path) -> None:
    """Save deterministically (PNG or SVG by suffix); a pyplot figure is closed afterwards.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : path-like
        ``.svg`` writes SVG, anything else PNG.
    """
    path = Path(path)
    with matplotlib.rc_context(STYLE):
        fig.tight_layout()
        if path.suffix == ".svg":
            fig.savefig(path, metadata={"Date": None, "Creator": None})
        else:
            fig.savefig(path, metadata={"Software": None})
    if getattr(fig.canvas, "manager", None) is not None:
        import matplotlib.pyplot as plt

        plt.close(fig)


def add_rpm_axis(ax, which: str = "x"):
    """A secondary axis in rpm beside a speed axis in rad/s (top for ``x``, right for ``y``).

    Examples
    --------
    >>> fig, ax = new_figure()
    >>> add_rpm_axis(ax).get_xlabel()
    'crank speed (rpm)'
    """
    functions = (rpm_of, rad_s_of)
    if which == "x":
        sec = ax.secondary_xaxis("top", functions=functions)
        sec.set_xlabel("crank speed (rpm)")
    else:
        sec = ax.secondary_yaxis("right", functions=functions)
        sec.set_ylabel("natural frequency (rpm)")
    return sec


def plot_natural_frequencies(
    omega_rad_s, labels, paper_rad_s=None, title="", *, ax=None, paper_label="paper (Table 2)"
) -> Figure:
    """Bar chart of natural frequencies, published values marked, rpm on the right axis.

    Parameters
    ----------
    omega_rad_s : sequence of float
        Our frequencies (rad/s), in the order of ``labels``.
    labels : sequence of str
        Bar labels (``"mode 1 (z)"``, or ``"f1 (x)"`` in the paper's order).
    paper_rad_s : sequence of float or None
        Published values in the same order (None: not marked).
    title : str
        Axes title.
    ax : matplotlib.axes.Axes, optional
        Draw here (default: a new figure).
    paper_label : str
        Legend entry of the published values.

    Examples
    --------
    >>> fig = plot_natural_frequencies([1.0, 2.0], ["mode 1 (x)", "mode 2 (z)"])
    >>> [t.get_text() for t in fig.axes[0].get_xticklabels()]
    ['mode 1 (x)', 'mode 2 (z)']
    """
    fig, ax = figure_and_axes(ax)
    pos = np.arange(len(omega_rad_s))
    ax.bar(pos, omega_rad_s, color="tab:blue", alpha=0.8, label="this model")
    if paper_rad_s is not None:
        ax.plot(pos, paper_rad_s, label=paper_label, **PAPER_STYLE)
    for x, w in zip(pos, omega_rad_s):
        ax.annotate(f"{w:.2f}", (x, w), ha="center", va="bottom", fontsize=7)
    ax.set_xticks(pos, labels)
    ax.set_ylabel("natural frequency $\\omega$ (rad/s)")
    add_rpm_axis(ax, "y")
    ax.set_title(title)
    ax.legend(loc="upper left")
    return fig


# ---------------------------------------------------------------- responses (Figs. 5-12)

LINESTYLES = ("-", "--", ":", "-.")


def plot_time_history(t_s, values, labels, ylabel, title="", references=(), *, ax=None) -> Figure:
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
    title : str
    references : sequence of (value, label)
        Horizontal reference lines (e.g. twice the static sag).
    ax : matplotlib.axes.Axes, optional
        Draw here (default: a new figure).
    """
    fig, ax = figure_and_axes(ax)
    values = np.asarray(values)
    for k, label in enumerate(labels):
        ax.plot(t_s, values[:, k], LINESTYLES[k], lw=0.9, label=label)
    for value, label in references:
        ax.axhline(value, color="grey", lw=0.7, ls="-.", label=label)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(loc="best")
    return fig


def plot_sweep(
    curves, ylabel, title="", natural=(), paper_points=(), running_speed=None, note="", *, ax=None
) -> Figure:
    """Response against speed on a log amplitude axis, natural frequencies marked, rpm on top.

    Parameters
    ----------
    curves : sequence of (omega_rad_s, values, label, linestyle)
        Non-finite and non-positive values are left out (``inf`` marks undamped resonances).
    ylabel : str
        Axis label with unit.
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
    ax : matplotlib.axes.Axes, optional
        Draw here (default: a new figure).
    """
    fig, ax = figure_and_axes(ax)
    for k, (omega, values, label, style) in enumerate(curves):
        omega = np.asarray(omega)
        values = np.asarray(values, dtype=float)
        ok = np.isfinite(values) & (values > 0)
        ax.plot(omega[ok], values[ok], style, lw=0.9, label=label, color=f"C{k}")
    for omega, label, driven, *color in natural:
        ax.axvline(
            omega, color=color[0] if color else "grey", lw=0.6, ls="-" if driven else ":", alpha=0.8
        )
        if label:
            ax.annotate(
                label,
                (omega, 1.0),
                xycoords=("data", "axes fraction"),
                rotation=90,
                ha="right",
                va="top",
                fontsize=6,
                color="dimgrey",
            )
    for k, (omega, value, label) in enumerate(paper_points):
        marker = ("x", "+", "*", "1", "D")[k % 5]
        ax.plot([omega], [value], label=label, **{**PAPER_STYLE, "marker": marker})
    if running_speed is not None:
        ax.axvline(
            running_speed,
            color="black",
            lw=0.8,
            ls="-.",
            label=f"running speed {running_speed:g} rad/s ({float(rpm_of(running_speed)):.0f} rpm)",
        )
    ax.set_yscale("log")
    ax.set_xlabel("crank speed $\\Omega$ (rad/s)")
    add_rpm_axis(ax, "x")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    if note:
        ax.text(
            0.99,
            0.01,
            note,
            transform=ax.transAxes,
            ha="right",
            va="bottom",
            fontsize=6,
            color="dimgrey",
        )
    ax.legend(loc="upper right", fontsize=7)
    return fig


def plot_energy_ranking(
    variants, measures, title="", paper=None, *, ax=None, paper_label="paper KE + PE (Table 2)"
) -> Figure:
    """Grouped bars: each measure per variant as a ratio to the baseline variant (log axis).

    Parameters
    ----------
    variants : sequence of str
        Variant names (bar groups), one of them ``"baseline"`` (the reference; else the first).
    measures : dict of str to sequence of float
        Label -> value per variant (any unit: each is divided by its baseline value).
    title : str
    paper : sequence of float or None, optional
        Published total energy per variant (None entries skipped), marked as ratios over
        the first measure's bars.
    ax : matplotlib.axes.Axes, optional
        Draw here (default: a new figure).
    paper_label : str
        Legend entry of the published values.
    """
    fig, ax = figure_and_axes(ax)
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
            ax.annotate(
                f"{r:.3g}", (xi, r), ha="center", va="bottom" if r >= 1 else "top", fontsize=6
            )
    if paper is not None and paper[ref]:
        first_bar = -0.4 + width * 0.5  # over the first measure (the paper convention)
        pts = [(i + first_bar, v / paper[ref]) for i, v in enumerate(paper) if v is not None]
        ax.plot([i for i, _ in pts], [r for _, r in pts], label=paper_label, **PAPER_STYLE)
    ax.set_yscale("log")
    ax.axhline(1.0, color="black", lw=0.8)
    ax.set_xticks(pos, variants)
    ax.set_ylabel(f"ratio to {variants[ref]} (-), log scale")
    ax.set_title(title)
    ax.legend(loc="best", fontsize=7)
    return fig


# ---------------------------------------------------------------- calibration


def plot_fit_residuals(frame, *, ax=None) -> Figure:
    """Bars of each fitted published number's residual, in half units of its printed digit.

    Parameters
    ----------
    frame : pandas.DataFrame
        Columns ``quantity`` and ``residual_in_half_units``.
    ax : matplotlib.axes.Axes, optional
        Draw here (default: a new 8 x 4.2 inch figure).
    """
    fig, ax = (ax.figure, ax) if ax is not None else new_figure(figsize=(8.0, 4.2))
    pos = np.arange(len(frame))
    ax.bar(pos, frame.residual_in_half_units, color="tab:blue")
    ax.axhline(1.0, color="k", lw=0.8, ls="--", label="+-1 half unit of the printed digit")
    ax.axhline(-1.0, color="k", lw=0.8, ls="--")
    ax.set_xticks(pos, frame.quantity, rotation=90, fontsize=6)
    ax.set_ylabel("residual (half units of the last printed digit)")
    ax.set_title("Layout and Ixx fit: residual of every fitted published number")
    ax.legend(loc="upper right")
    return fig


def plot_crank_intervals(frame, reading, interval_m, radius_m, *, ax=None) -> Figure:
    """The crank-radius interval each published energy allows, under both readings.

    Parameters
    ----------
    frame : pandas.DataFrame
        ``quantity`` and ``{truncated,rounded}_R_{low,high}_m`` per published energy.
    reading : str
        The reading kept (``"none"``: no common interval drawn).
    interval_m : (float, float)
        The common interval (m).
    radius_m : float
        The radius chosen (m).
    ax : matplotlib.axes.Axes, optional
        Draw here (default: a new figure).
    """
    fig, ax = figure_and_axes(ax)
    for k, rec in enumerate(frame.itertuples()):
        ax.plot(
            [rec.truncated_R_low_m * 1e3, rec.truncated_R_high_m * 1e3],
            [k + 0.1] * 2,
            color="tab:blue",
            lw=3,
            label="truncated reading" if k == 0 else None,
        )
        ax.plot(
            [rec.rounded_R_low_m * 1e3, rec.rounded_R_high_m * 1e3],
            [k - 0.1] * 2,
            color="tab:orange",
            lw=3,
            label="rounded reading" if k == 0 else None,
        )
    if reading != "none":
        ax.axvspan(
            interval_m[0] * 1e3,
            interval_m[1] * 1e3,
            color="tab:green",
            alpha=0.2,
            label=f"common interval ({reading})",
        )
        ax.axvline(radius_m * 1e3, color="tab:green", lw=1, label="R chosen")
    ax.set_yticks(range(len(frame)), frame.quantity)
    ax.set_xlim(3.5, 7.0)
    ax.set_xlabel("crank radius R (mm)")
    ax.set_title("Crank radius consistent with each published energy")
    ax.legend(loc="upper left")
    return fig
