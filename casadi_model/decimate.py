"""Decimation for plotting: keep, in every pixel column, the rows that set what is drawn.

A curve of a million points drawn into a few hundred pixel columns shows, in each column, the
segment from its smallest to its largest value (plus the joins to the neighbouring columns).
:func:`extreme_rows` keeps, for every one of ``bins`` equal columns of the x range, the first
and last row and the rows of the minimum and maximum of each column of values -- and of the
minimum and maximum over *finite* values, so that a column holding an ``inf`` (an undamped
resonance) still keeps its largest finite neighbour. Every bin's extremes are therefore kept
exactly: the global peak, each local peak wider than a bin, and the range drawn in each pixel
column (a pixel spanning several bins) are those of the full data. The rows kept are rows of
the data (no interpolation), in order, so all columns share one x array.

:class:`Decimator` does the same over a stream of chunks in bounded memory: chunks are
buffered, and the buffer is reduced to its extreme rows whenever it exceeds ``limit`` rows
(the extremes of a union are the extremes of the parts' extremes). Streams of at most
``limit`` rows are returned whole, unreduced.

Examples
--------
>>> x = np.linspace(0.0, 1.0, 1_000_001)
>>> y = np.sin(40 * x) + (x == 0.5) * 3.0
>>> keep = extreme_rows(x, {"y": y}, 0.0, 1.0, bins=500)
>>> keep.size < 4 * 500 + 1, bool(y[keep].max() == y.max()), float(x[keep][y[keep].argmax()])
(True, True, 0.5)
"""

from __future__ import annotations

import numpy as np

BINS = 2048  # more than the pixel columns of a figure axis (7 in at 110 dpi: ~600)
LIMIT = 50_000  # streams up to this many rows are drawn as they are


def _first_in_segment(hit: np.ndarray, segment: np.ndarray) -> np.ndarray:
    """Row index of the first ``hit`` in each segment that has one (``segment`` ascending)."""
    rows = np.flatnonzero(hit)
    seg = segment[rows]
    first = np.ones(rows.size, dtype=bool)
    first[1:] = seg[1:] != seg[:-1]
    return rows[first]


def extreme_rows(x, columns: dict, start: float, stop: float, bins: int = BINS) -> np.ndarray:
    """Sorted indices of the rows to draw: per bin of ``[start, stop]`` (x ascending), the
    first and last row and the rows of the min and max (also over finite values) of every
    column of ``columns`` (name -> array like x).

    Parameters
    ----------
    x : array_like, shape (n,)
        The abscissa of the rows, ascending (e.g. time in s).
    columns : dict
        Column name -> values (shape of ``x``) whose extremes must survive.
    start, stop : float
        The drawn range of ``x`` (its unit).
    bins : int
        Number of bins of ``[start, stop]``.

    Returns
    -------
    numpy.ndarray of int64
        Row indices, sorted and distinct.
    """
    x = np.asarray(x, dtype=float)
    n = x.size
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    width = (stop - start) / bins if stop > start else 1.0
    b = np.clip(np.floor((x - start) / width), 0, bins - 1).astype(np.int64)
    starts = np.concatenate([[0], np.flatnonzero(np.diff(b)) + 1])
    counts = np.diff(np.append(starts, n))
    segment = np.repeat(np.arange(starts.size), counts)
    keep = [starts, starts + counts - 1]
    for v in columns.values():
        v = np.asarray(v, dtype=float)
        finite = np.isfinite(v)
        variants = (
            [v] if finite.all() else [v, np.where(finite, v, -np.inf), np.where(finite, v, np.inf)]
        )
        for k, u in enumerate(variants):
            if k != 1:
                low = np.repeat(np.fmin.reduceat(u, starts), counts)
                keep.append(_first_in_segment(u == low, segment))
            if k != 2:
                high = np.repeat(np.fmax.reduceat(u, starts), counts)
                keep.append(_first_in_segment(u == high, segment))
    return np.unique(np.concatenate(keep))


class Decimator:
    """Streamed :func:`extreme_rows`: ``add`` chunks in x order, then ``result``.

    Parameters
    ----------
    start, stop : float
        The x range split into ``bins`` columns.
    value_names : sequence of str
        The columns whose extremes are kept (other columns added are carried along).
    bins, limit : int

    Examples
    --------
    >>> d = Decimator(0.0, 1.0, ["y"], bins=10, limit=50)
    >>> for s in range(0, 1000, 100):
    ...     x = np.arange(s, s + 100) / 1000
    ...     d.add(x, {"y": np.cos(20 * x), "flag": x > 0.5})
    >>> x, cols = d.result()
    >>> x.size <= 10 * 4, bool(cols["y"].max() == np.cos(20 * np.arange(1000) / 1000).max())
    (True, True)
    """

    def __init__(
        self, start: float, stop: float, value_names, bins: int = BINS, limit: int = LIMIT
    ):
        self.start, self.stop, self.bins, self.limit = start, stop, bins, limit
        self.value_names = list(value_names)
        self._x: list[np.ndarray] = []
        self._cols: list[dict] = []
        self._buffered = 0
        self.rows = 0

    def add(self, x, columns: dict) -> None:
        """Append a chunk (x ascending, after every earlier chunk)."""
        x = np.asarray(x, dtype=float)
        self._x.append(x)
        self._cols.append({k: np.asarray(v) for k, v in columns.items()})
        self._buffered += x.size
        self.rows += x.size
        if self._buffered > self.limit:
            self._reduce()

    def _joined(self):
        x = np.concatenate(self._x) if self._x else np.zeros(0)
        cols = {
            k: np.concatenate([c[k] for c in self._cols])
            for k in (self._cols[0] if self._cols else {})
        }
        return x, cols

    def _reduce(self) -> None:
        x, cols = self._joined()
        keep = extreme_rows(
            x, {k: cols[k] for k in self.value_names}, self.start, self.stop, self.bins
        )
        self._x = [x[keep]]
        self._cols = [{k: v[keep] for k, v in cols.items()}]
        self._buffered = keep.size

    def result(self):
        """``(x, columns)``: every row if at most ``limit`` were added, else the extremes."""
        if self.rows > self.limit:
            self._reduce()
        return self._joined()
