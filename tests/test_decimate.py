"""Decimation for plotting keeps every bin's extremes, so the drawn curve keeps its peaks."""

from __future__ import annotations

import numpy as np

from casadi_model.decimate import Decimator, extreme_rows


def _bins(x, start, stop, bins):
    return np.clip(np.floor((x - start) / ((stop - start) / bins)), 0, bins - 1).astype(int)


def test_every_bin_keeps_its_min_max_first_and_last():
    rng = np.random.default_rng(4)
    x = np.sort(rng.uniform(0.0, 10.0, 200_000))
    y = rng.standard_normal(x.size).cumsum()
    z = np.where(rng.random(x.size) < 1e-4, np.inf, rng.lognormal(0, 3, x.size))
    keep = extreme_rows(x, {"y": y, "z": z}, 0.0, 10.0, bins=700)
    assert np.all(np.diff(keep) > 0) and keep.size < x.size / 20
    b, bk = _bins(x, 0.0, 10.0, 700), _bins(x[keep], 0.0, 10.0, 700)
    for col in (y, z):
        for j in np.unique(b):
            full, kept = col[b == j], col[keep][bk == j]
            assert kept.max() == full.max() and kept.min() == full.min()
            if np.isfinite(full).any():
                assert kept[np.isfinite(kept)].max() == full[np.isfinite(full)].max()
    assert keep[0] == 0 and keep[-1] == x.size - 1
    assert y[keep].max() == y.max() and x[keep][np.argmax(y[keep])] == x[np.argmax(y)]


def test_streamed_decimation_equals_the_whole():
    rng = np.random.default_rng(6)
    x = np.sort(rng.uniform(0.0, 5.0, 300_000))
    y = np.sin(3 * x) + 0.1 * rng.standard_normal(x.size)
    d = Decimator(0.0, 5.0, ["y"], bins=500, limit=20_000)
    for s in range(0, x.size, 17_000):
        d.add(
            x[s : s + 17_000], {"y": y[s : s + 17_000], "i": np.arange(s, min(s + 17_000, x.size))}
        )
    xs, cols = d.result()
    whole = extreme_rows(x, {"y": y}, 0.0, 5.0, bins=500)
    np.testing.assert_array_equal(cols["i"], whole)
    np.testing.assert_array_equal(xs, x[whole])


def test_small_streams_are_kept_whole():
    d = Decimator(0.0, 1.0, ["y"], bins=10, limit=100)
    x = np.linspace(0, 1, 100)
    d.add(x, {"y": x**2})
    xs, _ = d.result()
    np.testing.assert_array_equal(xs, x)
