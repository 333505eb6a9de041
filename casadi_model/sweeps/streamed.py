"""A study's sweep streamed chunk by chunk: totals, the decimated rows to draw, and the table
again on demand, in memory bounded by a chunk whatever the number of speeds."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..assembly import has_spring_damping
from ..pump import Pump
from .forces import resonance_speeds
from .grid import refinement_options, speed_grid_chunks
from .kernel import blocked_values, modal_constants, modal_sweep
from .result import NUMERIC_COLUMNS, SweepResult


@dataclass(frozen=True)
class StreamedSweep:
    """One variant's sweep computed chunk by chunk: totals, and the rows to draw.

    Attributes
    ----------
    decimated : SweepResult
        The rows :mod:`casadi_model.decimate` keeps (every row up to its ``LIMIT``): every
        bin's min and max of every column, the global peaks exactly.
    rows, resonance_rows : int
        Of the whole sweep.
    max_on_uniform_grid : dict
        Column -> largest finite value on the uniform grid points.
    frames : callable
        ``frames() -> iterator of DataFrame``: the sweep table again, chunk by chunk.
    """

    decimated: SweepResult
    rows: int
    resonance_rows: int
    max_on_uniform_grid: dict
    frames: object


def streamed_sweep(
    pump: Pump,
    start: float,
    stop: float,
    count: int,
    refinement: dict,
    damping_ratio: float = 0.0,
    variant: str = "pump",
    chunk: int = 65_536,
) -> StreamedSweep:
    """Sweep the uniform grid plus refinement around every driven resonance
    (:func:`speed_grid_chunks`), chunk by chunk: memory is bounded by a chunk and the
    decimated rows, whatever ``count``.

    Parameters
    ----------
    pump : Pump
        The pump.
    start, stop : float
        Range (rad/s).
    count : int
        Points of the uniform grid.
    refinement : dict
        The study's ``refinement`` (:func:`~casadi_model.sweeps.grid.refinement_options`).
    damping_ratio : float
        Modal damping ratio of every mode.
    variant : str
        Label of the rows.
    chunk : int
        Uniform speeds per chunk.

    Returns
    -------
    StreamedSweep

    Examples
    --------
    >>> from casadi_model.loader import load_pump
    >>> s = streamed_sweep(load_pump("studies/pumps/baseline.yaml"), 0.0, 471.24, 2001, {})
    >>> s.rows, s.resonance_rows, s.decimated.omega_rad_s.size
    (2184, 3, 2184)
    """
    from ..decimate import Decimator

    loaded = bool(pump.excitation.load_harmonics) or has_spring_damping(pump)
    if loaded:  # loads or damped springs: the per-harmonic sweeps of modal_sweep
        probe = modal_sweep(pump, [float(start)], damping_ratio, variant)
        modal, driven, by_h = probe.modal, probe.driven, probe.driven_by_harmonic
        harmonics = pump.excitation.solved_harmonics if by_h else pump.excitation.harmonics
        centres = [s for s, _, _ in probe.resonances(harmonics)]
    else:
        c = modal_constants(pump, damping_ratio)
        modal, driven, by_h = c.modal, c.driven, ()
        centres = [s for s, _, _ in resonance_speeds(modal, driven, pump.excitation.harmonics)]
    ref = refinement_options(refinement)

    def pieces():
        for w, _, uniform in speed_grid_chunks(start, stop, count, centres, *ref, chunk=chunk):
            if loaded:
                yield modal_sweep(pump, w, damping_ratio, variant), uniform
                continue
            values, resonance = blocked_values(c, w)
            yield (
                SweepResult(variant, w, values, resonance, modal, driven, float(damping_ratio)),
                uniform,
            )

    rows, resonance_rows, top, (x, cols) = _stream(
        pieces(), Decimator(start, stop, NUMERIC_COLUMNS)
    )
    resonance = cols.pop("resonance").astype(bool)
    decimated = SweepResult(variant, x, cols, resonance, modal, driven, float(damping_ratio), by_h)
    return StreamedSweep(
        decimated, rows, resonance_rows, top, lambda: (part.to_frame() for part, _ in pieces())
    )


def _stream(pieces, decimator) -> tuple:
    """``(rows, resonance rows, largest finite value of each column on the uniform grid,
    the decimator's result)`` of a sweep's pieces, one pass, memory bounded by a piece."""
    rows = resonance_rows = 0
    top = dict.fromkeys(NUMERIC_COLUMNS, -np.inf)
    for part, uniform in pieces:
        rows += part.omega_rad_s.size
        resonance_rows += int(part.resonance.sum())
        for k in NUMERIC_COLUMNS:
            v = part.values[k][uniform]
            v = v[np.isfinite(v)]
            if v.size:
                top[k] = max(top[k], float(v.max()))
        decimator.add(part.omega_rad_s, {**part.values, "resonance": part.resonance})
    return rows, resonance_rows, top, decimator.result()
