"""The points a proof of an optimum evaluates: space-filling samples (scrambled Sobol, Halton)
and the budgeted grid plan (a full grid when it fits, else the finest that fits, else a Halton
sample), handed out in chunks of bounded memory.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .problem import EVAL_CHUNK


def sobol_points(dim: int, count: int, seed: int) -> np.ndarray:
    """``count`` scrambled Sobol points in [0, 1]^dim (deterministic for a seed).

    >>> sobol_points(2, 3, seed=0).shape
    (3, 2)

    Parameters
    ----------
    dim : int
        Dimension.
    count : int
        Number of points.
    seed : int
        Scrambling seed.

    Returns
    -------
    numpy.ndarray
        (count, dim).
    """
    from scipy.stats import qmc  # lazy: scipy.stats costs 0.5 s at import

    m = max(0, math.ceil(math.log2(max(count, 1))))
    return qmc.Sobol(dim, scramble=True, seed=seed).random_base2(m)[:count]


PRIMES = (
    2,
    3,
    5,
    7,
    11,
    13,
    17,
    19,
    23,
    29,
    31,
    37,
    41,
    43,
    47,
    53,
    59,
    61,
    67,
    71,
    73,
    79,
    83,
    89,
    97,
    101,
    103,
    107,
    109,
    113,
)


def halton_points(dim: int, count: int, skip: int = 1) -> np.ndarray:
    """``count`` Halton points in (0, 1)^dim: radical inverses of ``skip, skip + 1, ...`` in
    the first ``dim`` primes (numpy only, deterministic; the sample of the multistart and of
    the no-effect test, which need no scipy.stats import).

    >>> halton_points(2, 3).tolist()
    [[0.5, 0.3333333333333333], [0.25, 0.6666666666666666], [0.75, 0.1111111111111111]]

    Parameters
    ----------
    dim : int
        Dimension (at most the number of primes tabulated).
    count : int
        Number of points.
    skip : int
        Index of the first point.

    Returns
    -------
    numpy.ndarray
        (count, dim).
    """
    if dim > len(PRIMES):
        raise ValueError(f"Halton points in {dim} > {len(PRIMES)} dimensions")
    idx = np.arange(skip, skip + count)
    out = np.zeros((count, dim))
    for d, base in enumerate(PRIMES[:dim]):
        i, f = idx.copy(), np.ones(count)
        while np.any(i > 0):
            f /= base
            out[:, d] += f * (i % base)
            i //= base
    return out


DEFAULT_BUDGET = 50_000  # evaluations (points x speeds) of the proof grid: about 0.5 s


SAMPLE_ABOVE = 3  # above this many variables a grid over budget becomes a Halton sample


@dataclass(frozen=True)
class GridPlan:
    """What the verification grid covers: a full grid, or a Halton (space-filling) sample.

    Attributes
    ----------
    kind : ``"grid"`` (``per_axis`` points per axis) or ``"halton"`` (the first ``points``
        Halton points of the box, :func:`halton_points`)
    dim : variables the grid spans
    points : points of the box evaluated
    per_axis : points per axis (``grid``; ``None`` for ``halton``)
    requested_per_axis : what the study asked for
    speeds : speeds of the objective's band (evaluations per point)
    budget : the evaluation budget (points x speeds)
    """

    kind: str
    dim: int
    points: int
    per_axis: int | None
    requested_per_axis: int
    speeds: int
    budget: int

    @property
    def evaluations(self) -> int:
        return self.points * self.speeds

    def describe(self) -> str:
        """One line: what the grid covers.

        >>> grid_plan(2, 201, 1, 50_000).describe()
        'grid 201^2 = 40401 points x 1 speed(s) = 40401 evaluations (budget 50000)'
        >>> grid_plan(5, 21, 101, 50_000).describe().split(" (")[0]
        'Halton sample of 495 points in 5 dimensions x 101 speed(s) = 49995 evaluations'
        """
        what = (
            f"grid {self.per_axis}^{self.dim} = {self.points} points"
            if self.kind == "grid"
            else f"Halton sample of {self.points} points in {self.dim} dimensions"
        )
        return (
            f"{what} x {self.speeds} speed(s) = {self.evaluations} evaluations "
            f"(budget {self.budget})"
        )


def grid_plan(dim: int, per_axis: int, speeds: int, budget: int | None = None) -> GridPlan:
    """The grid a proof runs within ``budget`` evaluations (points x speeds).

    The requested ``per_axis ** dim`` grid when it fits; else, up to :data:`SAMPLE_ABOVE`
    variables, the finest grid that fits (at least 2 per axis), and above, a Halton sample of
    ``budget // speeds`` points.

    >>> p = grid_plan(3, 21, 1, 1000)
    >>> p.kind, p.per_axis, p.points
    ('grid', 10, 1000)
    >>> grid_plan(4, 21, 101, 50_000).kind
    'halton'

    Parameters
    ----------
    dim : int
        Number of variables.
    per_axis : int
        Requested points per axis.
    speeds : int
        Speeds per evaluation.
    budget : int, optional
        Evaluations allowed (default :data:`DEFAULT_BUDGET`).

    Returns
    -------
    GridPlan
    """
    budget = DEFAULT_BUDGET if budget is None else int(budget)
    if budget < 1:
        raise ValueError(f"budget {budget} is not a positive number of evaluations")
    max_points = max(1, budget // max(speeds, 1))
    if per_axis**dim <= max_points:
        return GridPlan("grid", dim, per_axis**dim, per_axis, per_axis, speeds, budget)
    if dim <= SAMPLE_ABOVE:
        n = max(2, math.floor(max_points ** (1.0 / dim) + 1e-9))
        return GridPlan("grid", dim, n**dim, n, per_axis, speeds, budget)
    return GridPlan("halton", dim, max_points, None, per_axis, speeds, budget)


def plan_chunks(plan: GridPlan, chunk: int = EVAL_CHUNK):
    """Yield the points of ``plan`` as ``dim x m`` arrays of at most ``chunk`` columns.

    Grid points come from flat indices (``numpy.unravel_index``, row-major like
    ``meshgrid(indexing="ij")``), Halton points from their indices (:func:`halton_points`):
    memory is bounded by the chunk, not by the grid.

    Parameters
    ----------
    plan : GridPlan
        The plan.
    chunk : int
        Columns per array.

    Yields
    ------
    numpy.ndarray
        Scaled points as columns (dim, m <= chunk).
    """
    if plan.kind == "halton":
        for a in range(0, plan.points, chunk):
            yield halton_points(plan.dim, min(chunk, plan.points - a), skip=a + 1).T
        return
    shape = (plan.per_axis,) * plan.dim
    step = 1.0 / (plan.per_axis - 1) if plan.per_axis > 1 else 0.0
    for a in range(0, plan.points, chunk):
        idx = np.unravel_index(np.arange(a, min(a + chunk, plan.points)), shape)
        yield np.vstack(idx).astype(float) * step
