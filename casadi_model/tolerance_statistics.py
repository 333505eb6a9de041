"""Statistics of a tolerance study's samples: column statistics, the Wilson interval of a
proportion, Sobol indices (SALib) and their sums per scatter entry. Used by
:mod:`casadi_model.tolerance`.
"""

from __future__ import annotations

import numpy as np

#: the normal quantile of a two-sided 95 % interval
Z95 = 1.959963984540054
PERCENTILES = (1, 5, 50, 95, 99)


def column_statistics(values: np.ndarray) -> dict | None:
    """``{mean, sd, p01, p05, p50, p95, p99, min, max}`` over the non-NaN values (None if none).

    Percentiles are numpy's default (linear); ``sd`` is the sample standard deviation.

    >>> column_statistics(np.array([1.0, 2.0, 3.0, np.nan]))["p50"]
    2.0

    Parameters
    ----------
    values : numpy.ndarray
        One output column.

    Returns
    -------
    dict or None
    """
    v = np.asarray(values, dtype=float)
    v = v[~np.isnan(v)]
    if v.size == 0:
        return None
    q = np.percentile(v, PERCENTILES)
    out = {"mean": float(v.mean()), "sd": float(v.std(ddof=1)) if v.size > 1 else 0.0}
    out.update({f"p{p:02d}": float(x) for p, x in zip(PERCENTILES, q)})
    out.update({"min": float(v.min()), "max": float(v.max())})
    return out


def wilson_interval(successes: int, trials: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion.

    >>> [round(x, 4) for x in wilson_interval(5, 100)]
    [0.0215, 0.1118]

    Parameters
    ----------
    successes, trials : int
        Counts of the binomial proportion.
    z : float
        The normal quantile (1.96: 95 %).

    Returns
    -------
    tuple of float
        ``(lower, upper)``.
    """
    if trials == 0:
        return (float("nan"), float("nan"))
    p = successes / trials
    denom = 1 + z**2 / trials
    centre = (p + z**2 / (2 * trials)) / denom
    half = z * np.sqrt(p * (1 - p) / trials + z**2 / (4 * trials**2)) / denom
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == trials else min(1.0, centre + half)
    return (float(low), float(high))


def sobol_of(problem: dict, Y: np.ndarray, seed: int) -> dict | None:
    """First-order and total Sobol indices (95 % CI) of one output, per factor (SALib).

    ``Y`` holds the outputs of the second-order Saltelli design (``2 D + 2`` rows per base
    point: A, AB_1..D, BA_1..D, B). First-order and total indices use A, AB and B only, so the
    BA rows are dropped and SALib analyses the ``D + 2`` layout (second-order indices, the
    costly part of SALib's bootstrap, are not reported). None when an evaluation is NaN (an
    unphysical sample) or the output does not vary.

    Parameters
    ----------
    problem : dict
        SALib's problem (``num_vars``, ``names``, ``bounds``).
    Y : numpy.ndarray
        The output at every row of the design.
    seed : int
        Seed of SALib's bootstrap.

    Returns
    -------
    dict or None
        ``factor -> {S1, S1_conf, ST, ST_conf}``; None when the output is not finite
        everywhere or has no variance.
    """
    from SALib.analyze import sobol as salib_sobol

    Y = np.asarray(Y, dtype=float)
    if not np.isfinite(Y).all() or np.ptp(Y) == 0.0:
        return None
    d = problem["num_vars"]
    rows = Y.reshape(-1, 2 * d + 2)
    first_layout = np.concatenate([rows[:, : d + 1], rows[:, -1:]], axis=1).ravel()
    r = salib_sobol.analyze(
        problem,
        first_layout,
        calc_second_order=False,
        conf_level=0.95,
        num_resamples=100,
        seed=seed,
    )
    return {
        name: {
            "S1": float(r["S1"][k]),
            "S1_conf": float(r["S1_conf"][k]),
            "ST": float(r["ST"][k]),
            "ST_conf": float(r["ST_conf"][k]),
        }
        for k, name in enumerate(problem["names"])
    }


def indices_by_entry(indices: dict, spec) -> dict:
    """Sobol indices of one output summed over the factors of each scatter entry (the four
    springs of ``suspension.kxx`` scattered independently, say): ``entry -> {S1, ST}``, largest
    ST first. For independent factors the summed S1 is a lower bound of the entry's own
    first-order index and the summed ST an upper bound of its total index.

    Parameters
    ----------
    indices : dict
        :func:`sobol_of` of one output.
    spec : ScatterSpec
        The scatter (its entries and their factors).

    Returns
    -------
    dict

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> spec = SimpleNamespace(factors=("a1", "a2", "b"), entries=("a", "a", "b"))
    >>> indices_by_entry({"a1": {"S1": 0.2, "ST": 0.3}, "a2": {"S1": 0.1, "ST": 0.2},
    ...                   "b": {"S1": 0.4, "ST": 0.45}}, spec)["a"]
    {'S1': 0.30000000000000004, 'ST': 0.5}
    """
    entries = spec.entries or spec.factors
    out: dict = {}
    for factor, entry in zip(spec.factors, entries):
        if factor in indices:
            acc = out.setdefault(entry, {"S1": 0.0, "ST": 0.0})
            acc["S1"] += float(indices[factor]["S1"])
            acc["ST"] += float(indices[factor]["ST"])
    return dict(sorted(out.items(), key=lambda kv: -kv[1]["ST"]))
