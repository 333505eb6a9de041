"""The gas-torque figure: cylinder pressure, crank torque and its harmonics.

One figure per study of a pump with ``excitation.gas``: ``p(theta)`` (bar) over a revolution,
``T_g(theta)`` (N m) with its mean and the body moment rebuilt from the harmonics kept, and bars
of the harmonic amplitudes (the crank's ``|T_h|`` and the body's ``|factor_h T_h|``). The numbers
plotted are the study's ``gas_torque`` table (:func:`casadi_model.gas.harmonic_frame`).

Examples
--------
>>> import numpy as np
>>> from casadi_model.gas import gas_torque
>>> th = np.arange(360.0)
>>> g = gas_torque(th, 1e5 + 5e5 * np.exp(-((th - 20) / 40) ** 2), 0.022, 1e5, 0.0055, 0.022, harmonics=4)
>>> fig = plot_gas_torque(g, "demo")
>>> [ax.get_xlabel() for ax in fig.axes]
['crank angle from TDC (deg)', 'crank angle from TDC (deg)', 'harmonic of the crank speed h']
"""

from __future__ import annotations

import numpy as np

from ..plotting import new_figure


def plot_gas_torque(torque, title: str = ""):
    """Three panels: pressure, torque (crank and body), harmonic bars.

    Parameters
    ----------
    torque : casadi_model.gas.GasTorque
    title : str
        The study's title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = new_figure(1, 3, figsize=(11.0, 3.8))
    deg = np.degrees(torque.theta_rad)
    axes[0].plot(deg, torque.pressure_Pa / 1e5, color="tab:blue", lw=1.0, label="cylinder p")
    axes[0].set_ylabel("cylinder pressure p (bar, absolute)")
    axes[0].legend(loc="upper center")
    axes[1].plot(deg, torque.torque_Nm, color="tab:red", lw=1.0, label="crank $T_g$")
    axes[1].axhline(
        torque.mean_Nm, color="grey", ls="--", lw=0.8, label=f"mean {torque.mean_Nm:.3g} N m"
    )
    body = torque.body_moment(torque.theta_rad)
    axes[1].plot(
        deg,
        body,
        color="tab:green",
        ls="-.",
        lw=0.9,
        label=f"body $M_z$ ({len(torque.harmonics)} harmonics)",
    )
    axes[1].set_ylabel("torque (N m)")
    axes[1].legend(loc="upper left")
    for ax in axes[:2]:
        ax.set_xlabel("crank angle from TDC (deg)")
        ax.set_xticks(np.arange(0, 361, 90))
    h = np.asarray(torque.harmonics)
    axes[2].bar(h - 0.2, np.abs(torque.crank_complex), width=0.4, label="crank $|T_h|$")
    axes[2].bar(h + 0.2, torque.moment_Nm, width=0.4, label="body $|M_{z,h}|$")
    axes[2].set_xticks(h)
    axes[2].set_xlabel("harmonic of the crank speed h")
    axes[2].set_ylabel("zero-peak amplitude (N m)")
    axes[2].legend(loc="upper right")
    fig.suptitle(f"{title}: gas torque" if title else "gas torque")
    return fig
