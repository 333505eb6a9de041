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

import textwrap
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
    ax.set_title(wrap_title(title))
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
    ax.set_title(wrap_title(title))
    ax.legend(loc="best")
    return fig


def wrap_title(title: str, width: int = 64) -> str:
    """A long title broken into lines of at most ``width`` characters (no title is cut by the
    figure's edge).

    Examples
    --------
    >>> print(wrap_title("Beyond the paper: a sweep with the motor's torque ripple: x", 40))
    Beyond the paper: a sweep with the
    motor's torque ripple: x
    """
    return "\n".join(textwrap.wrap(title, width)) if len(title) > width else title


#: a log speed axis when every mark lies in this first fraction of a linear one
CROWDED = 0.3
#: smallest distance between two rotated labels, in label heights
LABEL_GAP = 1.3


def crowded(speeds, stop: float) -> bool:
    """Whether marks at ``speeds`` all sit in the first :data:`CROWDED` of ``[0, stop]``.

    Examples
    --------
    >>> crowded([50.0, 52.0, 56.0], 471.0), crowded([70.0, 148.0, 197.0], 471.0)
    (True, False)
    """
    speeds = [s for s in speeds if s > 0]
    return bool(speeds) and stop > 0 and max(speeds) < CROWDED * stop


def thin_labels(positions, labels, gap: float) -> tuple[list[int], list[int]]:
    """Indices of the labels drawn and of those left out (to be listed instead): in the
    given order (the first have priority), a label is drawn when it lies in ``[0, 1]`` and at
    least ``gap`` from every label drawn before it.

    Examples
    --------
    >>> thin_labels([0.10, 0.11, 0.30, 0.305], ["a", "b", "c", "d"], 0.05)
    ([0, 2], [1, 3])
    >>> thin_labels([0.11, 0.10], ["first", "second"], 0.05)
    ([0], [1])
    """
    kept, left = [], []
    for k, x in enumerate(positions):
        if 0.0 <= x <= 1.0 and all(abs(x - positions[j]) >= gap for j in kept):
            kept.append(k)
        else:
            left.append(k)
    return kept, left


def mark_lines(ax, natural, log_x: bool = False, fontsize: float = 6.0) -> list[str]:
    """Vertical lines at marks ``(x, label, driven[, color[, linestyle]])`` with rotated
    labels at the top where they do not touch (:func:`thin_labels`); returns the labels left
    out, in x order, for the caller to list.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Its x limits are final (data plotted).
    natural : sequence of tuple
        ``(x, label, driven[, color[, linestyle]])``; dotted when not driven.
    log_x : bool
        The x axis is logarithmic.
    fontsize : float
        Label size (points).

    Returns
    -------
    list of str
    """
    x0, x1 = ax.get_xlim()

    def frac(w):
        if log_x:
            return (np.log(w) - np.log(x0)) / (np.log(x1) - np.log(x0))
        return (w - x0) / (x1 - x0)

    labelled = []
    for omega, label, driven, *rest in natural:
        color = rest[0] if rest else "grey"
        style = rest[1] if len(rest) > 1 else ("-" if driven else ":")
        ax.axvline(omega, color=color, lw=0.6, ls=style, alpha=0.8)
        if label and (omega > 0 or not log_x):
            labelled.append((frac(omega), omega, label))
    width_px = ax.figure.get_figwidth() * ax.figure.dpi * ax.get_position().width
    gap = LABEL_GAP * fontsize * ax.figure.dpi / 72 / max(width_px, 1.0)
    kept, left = thin_labels([f for f, _, _ in labelled], [lb for *_, lb in labelled], gap)
    for k in kept:
        _, omega, label = labelled[k]
        ax.annotate(
            label,
            (omega, 0.99),
            xycoords=("data", "axes fraction"),
            rotation=90,
            ha="right",
            va="top",
            fontsize=fontsize,
            color="dimgrey",
        )
    return [labelled[k][2] for k in sorted(left, key=lambda k: labelled[k][1])]


def plain_log_ticks(ax, which: str = "y") -> None:
    """Plain numbers (``2``, ``3``, ``5``, not ``3x10^0``) on a log axis spanning less than two
    decades: ticks at 1, 2, 3, 5 times the powers of ten it spans."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    axis = ax.yaxis if which == "y" else ax.xaxis
    lo, hi = sorted(ax.get_ylim() if which == "y" else ax.get_xlim())
    if lo <= 0 or hi / lo >= 100:
        return
    axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 3.0, 5.0)))
    axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_formatter(NullFormatter())


def plot_sweep(
    curves, ylabel, title="", natural=(), paper_points=(), running_speed=None, note="", *, ax=None
) -> Figure:
    """Response against speed on a log amplitude axis, natural frequencies marked, rpm on top.

    The speed axis is logarithmic when every mark sits in the first :data:`CROWDED` of the
    range (modes crowding at low speed); mark labels that would touch are left out of the plot
    and listed under it; the legend sits below the axes.

    Parameters
    ----------
    curves : sequence of (omega_rad_s, values, label, linestyle)
        Non-finite and non-positive values are left out (``inf`` marks undamped resonances).
    ylabel : str
        Axis label with unit.
    title : str
    natural : sequence of (omega_rad_s, label, driven[, color[, linestyle]])
        Vertical lines at resonance speeds (dotted when the force does not drive the mode;
        an empty label draws the line only).
    paper_points : sequence of (omega_rad_s, value, label)
        Published values, marked with :data:`PAPER_STYLE`.
    running_speed : float, optional
        Marked with a vertical dash-dot line (rad/s).
    note : str
        Small text in the lower right corner (e.g. "undamped: peaks unbounded").
    ax : matplotlib.axes.Axes, optional
        Draw here (default: a new figure).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = figure_and_axes(ax)
    stop = max((float(np.nanmax(np.asarray(c[0], dtype=float))) for c in curves), default=1.0)
    log_x = crowded([m[0] for m in natural], stop)
    for k, (omega, values, label, style) in enumerate(curves):
        omega = np.asarray(omega)
        values = np.asarray(values, dtype=float)
        ok = np.isfinite(values) & (values > 0) & ((omega > 0) if log_x else True)
        ax.plot(omega[ok], values[ok], style, lw=0.9, label=label, color=f"C{k}")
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
    plain_log_ticks(ax, "y")
    if log_x:
        ax.set_xscale("log")
    left = mark_lines(ax, natural, log_x)
    ax.set_xlabel("crank speed $\\Omega$ (rad/s)" + (", log scale" if log_x else ""))
    add_rpm_axis(ax, "x")
    ax.set_ylabel(ylabel)
    ax.set_title(wrap_title(title))
    lines = [note] if note else []
    if left:
        lines += textwrap.wrap("also marked (labels would touch): " + ", ".join(left), 100)
    if lines:
        ax.text(
            0.99,
            0.01,
            "\n".join(lines),
            transform=ax.transAxes,
            ha="right",
            va="bottom",
            fontsize=6,
            color="dimgrey",
        )
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), fontsize=7, ncol=3, frameon=False)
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
    ax.set_title(wrap_title(title))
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


def _all_axes(fig) -> list:
    """The figure's axes with their child axes (secondary rpm axes)."""
    out = []
    for ax in fig.axes:
        out += [ax, *getattr(ax, "child_axes", [])]
    return out


def _drawn_texts(fig) -> list:
    """The text artists a draw of ``fig`` shows: figure texts, per axes the titles, axis
    labels, annotations and texts, the tick labels of the ticks inside the view (matplotlib
    keeps label objects for ticks it does not draw), and every legend's entries."""
    texts = list(fig.texts)
    for ax in _all_axes(fig):
        if not ax.get_visible():
            continue
        texts += [ax.title, ax._left_title, ax._right_title, *ax.texts]
        for axis in (ax.xaxis, ax.yaxis):
            if not axis.get_visible():
                continue
            texts.append(axis.label)
            for tick in axis._update_ticks():
                texts += [label for label in (tick.label1, tick.label2) if label.get_visible()]
        if ax.get_legend() is not None:
            texts += ax.get_legend().get_texts()
    for legend in fig.legends:
        texts += legend.get_texts()
    unique = {id(x): x for x in texts}
    return [x for x in unique.values() if x.get_visible() and str(x.get_text()).strip()]


def _text_boxes(fig, renderer) -> list[tuple[str, object, object]]:
    """``(text, bounding box in pixels, legend it belongs to or None)`` of each drawn text."""
    legends = [a.get_legend() for a in _all_axes(fig) if a.get_legend() is not None]
    in_legend = {id(x): leg for leg in legends + list(fig.legends) for x in leg.get_texts()}
    out = []
    for text in _drawn_texts(fig):
        box = text.get_window_extent(renderer)
        if box.width > 0 and box.height > 0:
            out.append((str(text.get_text()), box, in_legend.get(id(text))))
    return out


def label_overlaps(fig) -> list[str]:
    """Text labels of a drawn figure that collide: two texts whose boxes overlap (by more
    than one pixel each way), a text under a legend it does not belong to, or a text cut by
    the figure's edge.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        Drawn or not (it is drawn here, under the package style).

    Returns
    -------
    list of str
        One line per collision (empty when every label is clear).

    Examples
    --------
    >>> fig, ax = new_figure()
    >>> _ = ax.text(0.5, 0.5, "one"); _ = ax.text(0.5, 0.5, "two")
    >>> label_overlaps(fig)
    ["'one' overlaps 'two'"]
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    with matplotlib.rc_context(STYLE):
        canvas = fig.canvas if hasattr(fig.canvas, "get_renderer") else FigureCanvasAgg(fig)
        canvas.draw()
        renderer = canvas.get_renderer()
        boxes = _text_boxes(fig, renderer)
        frames = [
            (leg, leg.get_window_extent(renderer))
            for leg in [a.get_legend() for a in fig.axes if a.get_legend()] + list(fig.legends)
        ]
    page = fig.bbox
    out = []
    for i, (a, box_a, leg_a) in enumerate(boxes):
        if box_a.x0 < page.x0 - 1 or box_a.x1 > page.x1 + 1 or box_a.y1 > page.y1 + 1:
            out.append(f"{a!r} is cut by the figure's edge")
        for b, box_b, _ in boxes[i + 1 :]:
            w = min(box_a.x1, box_b.x1) - max(box_a.x0, box_b.x0)
            h = min(box_a.y1, box_b.y1) - max(box_a.y0, box_b.y0)
            if w > 1 and h > 1:
                out.append(f"{a!r} overlaps {b!r}")
        for leg, frame in frames:
            if leg is not leg_a:
                w = min(box_a.x1, frame.x1) - max(box_a.x0, frame.x0)
                h = min(box_a.y1, frame.y1) - max(box_a.y0, frame.y0)
                if w > 1 and h > 1:
                    out.append(f"{a!r} is under the legend")
    return out
