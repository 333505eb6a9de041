"""Figures of the virtual tap test and of model updating (kinds ``frf`` and ``update``).

Each ``plot_*`` takes arrays and returns a :class:`~matplotlib.figure.Figure` drawn with the
package style (:func:`casadi_model.plotting.new_figure`); nothing is written.

Examples
--------
>>> import numpy as np
>>> f = np.linspace(1.0, 50.0, 50)
>>> fig = plot_frf(f, np.ones((50, 2)) * (1 + 1j), ["a", "b"], [10.0], "h1", "accelerance",
...                "(m/s^2)/N", "Demo")
>>> fig.axes[1].get_xlabel()
'frequency (Hz)'
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .plotting import new_figure

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def db(values) -> np.ndarray:
    """``20 log10 |H|`` (dB re 1 unit of H); -inf-safe (zeros give -400 dB).

    >>> db([10.0, 1.0]).tolist()
    [20.0, 0.0]
    """
    return 20.0 * np.log10(np.maximum(np.abs(np.asarray(values)), 1e-20))


def mark_frequencies(ax, f_Hz, label: bool = True) -> None:
    """Dotted vertical lines at the natural frequencies, numbered at the top of ``ax``."""
    for j, f in enumerate(f_Hz):
        ax.axvline(f, color="0.4", linestyle=":", linewidth=0.8)
        if label:
            ax.annotate(
                f"{j + 1}",
                (f, 1.0),
                xycoords=("data", "axes fraction"),
                xytext=(2, -10),
                textcoords="offset points",
                fontsize=7,
                color="0.3",
            )


def plot_frf(f_Hz, H, sensors, natural_Hz, input_name, quantity, unit, title) -> Figure:
    """Magnitude (dB) and phase of every sensor's FRF to one input, natural frequencies marked.

    Parameters
    ----------
    f_Hz : (n_f,) array
    H : (n_f, n_sensors) complex array
    sensors : sequence of str
    natural_Hz : sequence of float
    input_name, quantity, unit, title : str
    """
    fig, (top, bottom) = new_figure(2, 1, sharex=True, figsize=(7.5, 6.0))
    for i, name in enumerate(sensors):
        top.plot(f_Hz, db(H[:, i]), linewidth=1.0, label=name)
        bottom.plot(f_Hz, np.angle(H[:, i]), linewidth=0.8, label=name)
    mark_frequencies(top, natural_Hz)
    mark_frequencies(bottom, natural_Hz, label=False)
    top.set_ylabel(f"|H| (dB re 1 {unit})")
    bottom.set_ylabel("phase (rad)")
    bottom.set_xlabel("frequency (Hz)")
    bottom.set_ylim(-np.pi * 1.05, np.pi * 1.05)
    fig.suptitle(title, fontsize=10)
    top.set_title(f"{quantity} to input {input_name} (dotted: natural frequencies)", fontsize=9)
    top.legend(ncol=min(6, len(sensors)), loc="lower left", fontsize=7)
    fig.tight_layout()
    return fig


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
