"""Figures of a ``spring_design`` study: the worst-force band of the designs."""

from __future__ import annotations

from ..plotting import plot_sweep


def plot_band(band, quantity: str, reference: str | None = None, ax=None, title: str = ""):
    """The band objective against speed at the start, the optimum and the reference design.

    Parameters
    ----------
    band : object
        ``omega_rad_s``, ``start_value``, ``optimum_value`` (and ``reference_value``) arrays.
    quantity : str
        The objective (an energy output; ``..._N``: a force).
    reference : str, optional
        The reference design's name (drawn when given).
    ax : matplotlib.axes.Axes, optional
    title : str
        The study's title (the figure is titled by it).

    Returns
    -------
    matplotlib.figure.Figure
    """
    curves = [
        (band.omega_rad_s, band.start_value, "start (pump's springs)", "--"),
        (band.omega_rad_s, band.optimum_value, "optimum geometry", "-"),
    ]
    if reference is not None:
        curves.append((band.omega_rad_s, band.reference_value, f"reference: {reference}", ":"))
    return plot_sweep(
        curves,
        "transmitted force amplitude (N)" if quantity.endswith("_N") else quantity,
        f"{title}: transmitted force over the band" if title else "Spring design over the band",
        ax=ax,
    )
