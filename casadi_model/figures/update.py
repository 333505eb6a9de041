"""Figures of ``kind: update`` (model updating): MAC before/after, frequency errors, FRF
overlays and the stability chart.

Each ``plot_*`` takes arrays and returns a :class:`~matplotlib.figure.Figure` drawn with the
package style (:func:`casadi_model.plotting.new_figure`); nothing is written.

Examples
--------
>>> import numpy as np
>>> fig = plot_frequency_errors([1, 2], [1.5, -2.0], [0.1, 0.0], "Demo")
>>> fig.axes[0].get_ylabel()
'frequency error, model - measured (%)'
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..plotting import new_figure
from .frf import db

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def plot_mac_pair(mac_before, mac_after, measured_labels, model_labels, title) -> Figure:
    """MAC matrices (measured rows, model columns) before and after updating, side by side."""
    fig, (*axes, cax) = new_figure(
        1, 3, figsize=(9.5, 4.4), gridspec_kw={"width_ratios": [1.0, 1.0, 0.05]}
    )
    for ax, mac, name in zip(axes, (mac_before, mac_after), ("initial", "updated")):
        image = ax.imshow(mac, vmin=0.0, vmax=1.0, cmap="viridis")
        ax.grid(False)
        ax.set_xticks(range(len(model_labels)), model_labels, rotation=45, fontsize=7)
        ax.set_yticks(range(len(measured_labels)), measured_labels, fontsize=7)
        ax.set_xlabel("model mode")
        ax.set_ylabel("measured mode")
        ax.set_title(f"MAC, {name} model")
        for (r, c), v in np.ndenumerate(mac):
            ax.text(c, r, f"{v:.2f}", ha="center", va="center", fontsize=6,
                    color="white" if v < 0.5 else "black")  # fmt: skip
    fig.colorbar(image, cax=cax, label="MAC (-)")
    fig.suptitle(title, fontsize=10)
    return fig


def plot_frequency_errors(modes, error_initial_pct, error_updated_pct, title) -> Figure:
    """Bars of the relative frequency error of each paired mode, initial and updated model."""
    fig, ax = new_figure()
    x = np.arange(len(modes))
    ax.bar(x - 0.2, error_initial_pct, 0.4, label="initial model")
    ax.bar(x + 0.2, error_updated_pct, 0.4, label="updated model")
    ax.axhline(0.0, color="black", linewidth=0.8)
    ax.set_xticks(x, [f"mode {m}" for m in modes])
    ax.set_ylabel("frequency error, model - measured (%)")
    fig.suptitle(title, fontsize=10)
    ax.set_title("frequency error of each paired mode", fontsize=9)
    ax.legend()
    return fig


def plot_frf_overlay(f_Hz, measured, initial, updated, label, unit, title) -> Figure:
    """One FRF: measured, initial model and updated model (magnitude in dB)."""
    fig, ax = new_figure()
    ax.plot(f_Hz, db(measured), color="black", linewidth=1.4, label="measured")
    ax.plot(f_Hz, db(initial), linestyle="--", linewidth=1.0, label="initial model")
    ax.plot(f_Hz, db(updated), linewidth=1.0, label="updated model")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel(f"|H| (dB re 1 {unit})")
    fig.suptitle(title, fontsize=10)
    ax.set_title(label, fontsize=9)
    ax.legend()
    return fig


def plot_stability(orders, poles_Hz, stable, title) -> Figure:
    """Stability chart: pole frequency against model order, stable poles filled."""
    fig, ax = new_figure()
    orders, poles_Hz, stable = (np.asarray(v) for v in (orders, poles_Hz, stable))
    ax.plot(poles_Hz[~stable], orders[~stable], "o", mfc="none", color="0.6", ms=3,
            label="pole")  # fmt: skip
    ax.plot(poles_Hz[stable], orders[stable], "o", color="tab:red", ms=3, label="stable pole")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("model order")
    fig.suptitle(title, fontsize=10)
    ax.set_title("stability chart (LSCF)", fontsize=9)
    ax.legend()
    return fig
