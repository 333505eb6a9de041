"""Speed grids of a sweep: a uniform grid plus refinement around every resonance, whole or in
chunks of bounded memory, and the sample of speeds that cross-checks a long sweep.

Examples
--------
>>> grid, centre = speed_grid(0.0, 10.0, 11, [5.0], points_per_side=2)
>>> grid.size, int(centre.sum()), float(grid[centre][0])
(15, 1, 5.0)
"""

from __future__ import annotations

import numpy as np


def speed_grid(
    start: float,
    stop: float,
    count: int,
    centres,
    points_per_side: int = 30,
    closest_rel: float = 1e-6,
    farthest_rel: float = 1e-2,
):
    """A uniform grid plus refinement around each centre (resonance) speed.

    Parameters
    ----------
    start, stop : float
        Range (rad/s).
    count : int
        Points of the uniform grid.
    centres : sequence of float
        Speeds to refine around (rad/s); each is added itself, and ``points_per_side`` points
        at relative distances log-spaced from ``farthest_rel`` to ``closest_rel`` on each side.
    points_per_side : int
    closest_rel, farthest_rel : float

    Returns
    -------
    speeds : numpy.ndarray
        Sorted, unique speeds within ``[start, stop]``.
    is_centre : numpy.ndarray of bool
        True at the centre speeds.
    """
    extra = refinement_points(start, stop, centres, points_per_side, closest_rel, farthest_rel)
    speeds = np.concatenate([np.linspace(start, stop, count), extra])
    speeds = np.unique(speeds[(speeds >= start) & (speeds <= stop)])
    return speeds, np.isin(speeds, [c for c in centres if start <= c <= stop])


def refinement_points(
    start, stop, centres, points_per_side=30, closest_rel=1e-6, farthest_rel=1e-2
) -> np.ndarray:
    """The refinement speeds of :func:`speed_grid` (centres included), sorted, in range.

    Parameters
    ----------
    start, stop : float
        Range (rad/s).
    centres : sequence of float
        Resonance speeds (rad/s).
    points_per_side : int
        Points on each side of a centre.
    closest_rel, farthest_rel : float
        Relative distances of the nearest and farthest points.

    Returns
    -------
    numpy.ndarray
    """
    centres = np.asarray([c for c in centres if start <= c <= stop], dtype=float)
    parts = [centres]
    if points_per_side > 0 and centres.size:
        d = np.geomspace(farthest_rel, closest_rel, points_per_side)
        parts += [np.outer(centres, 1 - d).ravel(), np.outer(centres, 1 + d).ravel()]
    r = np.concatenate(parts)
    return np.unique(r[(r >= start) & (r <= stop)])


def speed_grid_chunks(
    start: float,
    stop: float,
    count: int,
    centres,
    points_per_side=30,
    closest_rel=1e-6,
    farthest_rel=1e-2,
    chunk: int = 65_536,
):
    """:func:`speed_grid` in chunks of about ``chunk`` uniform speeds, in bounded memory.

    Parameters
    ----------
    start, stop : float
        Range (rad/s).
    count : int
        Points of the uniform grid.
    centres : sequence of float
        Resonance speeds to refine around (rad/s).
    points_per_side : int
        Points on each side of a centre (as :func:`speed_grid`).
    closest_rel, farthest_rel : float
        Relative distances of the nearest and farthest refinement points.
    chunk : int
        Uniform speeds per chunk.

    Yields
    ------
    speeds, is_centre, is_uniform : numpy.ndarray
        Consecutive pieces of ``speed_grid(...)``'s speeds and centre flags, and whether each
        speed is a point of the uniform grid.

    Examples
    --------
    >>> parts = list(speed_grid_chunks(0.0, 10.0, 11, [5.0], points_per_side=2, chunk=4))
    >>> whole, centre = speed_grid(0.0, 10.0, 11, [5.0], points_per_side=2)
    >>> bool(np.array_equal(np.concatenate([p[0] for p in parts]), whole))
    True
    """
    centres_in = np.asarray([c for c in centres if start <= c <= stop], dtype=float)
    extra = refinement_points(start, stop, centres, points_per_side, closest_rel, farthest_rel)
    for i0 in range(0, count, chunk):
        i1 = min(count, i0 + chunk)
        u = uniform_points(start, stop, count, np.arange(i0, i1))
        lo = -np.inf if i0 == 0 else u[0]
        hi = np.inf if i1 == count else uniform_points(start, stop, count, [i1])[0]
        r = extra[(extra >= lo) & (extra < hi)]
        w = np.unique(np.concatenate([u, r]))
        w = w[(w >= start) & (w <= stop)]
        yield w, np.isin(w, centres_in), np.isin(w, u)


def crosscheck_sample(
    start: float, stop: float, count: int, centres, refinement: dict, spread: int = 2001
) -> tuple[np.ndarray, np.ndarray]:
    """Speeds that prove the modal path: ``(spread speeds, resonance neighbourhoods)``.

    The spread speeds are ``spread`` points of the uniform grid, evenly spaced in index (the
    whole uniform grid when it has at most ``spread`` points); the neighbourhoods are every
    refinement speed around every resonance (the resonance itself excluded: ``inf`` there).

    Parameters
    ----------
    start, stop : float
        Range of the uniform grid (rad/s).
    count : int
        Points of the uniform grid.
    centres : sequence of float
        Resonance speeds (rad/s).
    refinement : dict
        The study's ``refinement`` (:func:`refinement_options`).
    spread : int
        Number of spread speeds.

    Returns
    -------
    spread_speeds, near : numpy.ndarray
        The sampled uniform speeds and the refinement speeds around the resonances (rad/s).

    Examples
    --------
    >>> a, b = crosscheck_sample(0.0, 10.0, 1_000_001, [5.0], {"points_per_side": 3})
    >>> a.size, b.size, bool(5.0 in b)
    (2001, 6, False)
    """
    idx = np.unique(np.linspace(0, count - 1, min(count, spread)).round().astype(np.int64))
    uniform = uniform_points(start, stop, count, idx)
    near = refinement_points(start, stop, centres, *refinement_options(refinement))
    near = near[~np.isin(near, centres)]
    return uniform, near


def uniform_points(start: float, stop: float, count: int, idx) -> np.ndarray:
    """``numpy.linspace(start, stop, count)[idx]``, bit for bit, without the whole grid.

    Parameters
    ----------
    start, stop : float
        Range of the uniform grid (rad/s).
    count : int
        Points of the uniform grid.
    idx : array_like of int
        Indices into the grid.

    Returns
    -------
    numpy.ndarray

    Examples
    --------
    >>> bool(np.array_equal(uniform_points(0.0, 1.0, 7, np.arange(2, 7)), np.linspace(0, 1, 7)[2:]))
    True
    """
    idx = np.asarray(idx, dtype=np.int64)
    if count == 1:
        return np.full(idx.size, float(start))
    step = (stop - start) / (count - 1)
    y = idx.astype(float)
    y = y * step if step != 0 else y / (count - 1) * (stop - start)
    y = y + start
    y[idx == count - 1] = stop
    return y


def refinement_options(refinement: dict) -> tuple:
    """``(points_per_side, closest_rel, farthest_rel)`` of a study's ``refinement`` mapping, with
    the defaults (30, 1e-6, 1e-2).

    Parameters
    ----------
    refinement : dict
        The sweep study's ``refinement`` key (possibly empty).

    Returns
    -------
    tuple of (int, float, float)

    Examples
    --------
    >>> refinement_options({"points_per_side": 3})
    (3, 1e-06, 0.01)
    """
    return (
        refinement.get("points_per_side", 30),
        refinement.get("closest_rel", 1e-6),
        refinement.get("farthest_rel", 1e-2),
    )
