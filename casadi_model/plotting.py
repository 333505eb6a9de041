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


# ---------------------------------------------------------------- optimisation (Figs. 13-14)
