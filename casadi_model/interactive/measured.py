"""Interactive figures of FRF tables (``frf.csv``: ``f_Hz, input, sensor, magnitude,
phase_rad`` in long form; kind ``frf``, and the measured/updated overlays of kind ``update``
when its ``frf.csv`` carries a label column such as ``source``): one figure per input, a trace
per sensor (and per label), magnitude on a log axis against frequency in Hz, the hover giving
Hz, rad/s, rpm and the phase; the natural frequencies of the summary marked.
"""

from __future__ import annotations

import numpy as np

from .common import COLOURS, Figure, finite, rounded, style, trace

DASHES = ("solid", "dash", "dot", "dashdot")


def _labels(frame) -> list[str]:
    """Text columns beyond input and sensor (``source``: measured / updated ...)."""
    from pandas.api.types import is_numeric_dtype

    return [
        c for c in frame.columns if c not in ("input", "sensor") and not is_numeric_dtype(frame[c])
    ]


def frf_figure(summary: dict, frame, input_name: str):
    """The FRFs of one input at every sensor."""
    part = frame[frame["input"].astype(str) == input_name]
    labels = _labels(part)
    unit = summary.get("unit", "")
    fig = Figure()
    groups = part.groupby(["sensor", *labels], sort=False) if len(part) else []
    for i, (key, curve) in enumerate(groups):
        key = key if isinstance(key, tuple) else (key,)
        f = curve["f_Hz"].to_numpy(float)
        phase = curve["phase_rad"].to_numpy(float) if "phase_rad" in curve else np.zeros_like(f)
        label_index = 0 if not labels else list(part[labels[0]].drop_duplicates()).index(key[1])
        fig.add_trace(
            trace(
                "scatter",
                x=rounded(f),
                y=finite(curve["magnitude"]),
                customdata=np.column_stack([2 * np.pi * f, 60 * f, phase]).round(5).tolist(),
                name=" ".join(map(str, key)),
                mode="lines",
                line={"color": COLOURS[i % len(COLOURS)], "dash": DASHES[label_index % 4]},
                hovertemplate=f"{input_name} → %{{fullData.name}}<br>|H| = %{{y:.5g}} {unit}"
                "<br>f = %{x:.5g} Hz (%{customdata[0]:.5g} rad/s, %{customdata[1]:.5g} rpm)"
                "<br>phase %{customdata[2]:.3f} rad<extra></extra>",
            )
        )
    for f_n in summary.get("natural_frequencies_Hz") or []:
        fig.add_vline(float(f_n), {"color": "#999999", "dash": "dash", "width": 0.8})
    style(
        fig,
        f"{summary.get('title', '')}: {summary.get('quantity', 'FRF')} from {input_name} "
        "(dashed: natural frequencies)",
        "frequency f (Hz)",
        f"|{summary.get('quantity', 'H')}| ({unit})" if unit else "magnitude",
        log_y=True,
    )
    return fig


def figures(summary: dict, tables: dict) -> dict:
    """``frf_<input>`` for every input of ``frf.csv`` (empty without it)."""
    frame = tables.get("frf")
    if frame is None or not {"f_Hz", "input", "sensor", "magnitude"} <= set(frame.columns):
        return {}
    inputs = list(dict.fromkeys(frame["input"].astype(str)))
    return {f"frf_{i}": (lambda i=i: frf_figure(summary, frame, i)) for i in inputs}
