"""The fast CSV writer (casadi_model.tabular) writes pandas' text byte for byte, the chunked
table streams the same file as the whole frame, and Parquet round-trips."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from casadi_model.results import ChunkedTable, write_chunked, write_csv
from casadi_model.tabular import as_text, csv_bytes, float_text, int_text

ROOT = Path(__file__).parents[1]


def pandas_text(frame: pd.DataFrame) -> bytes:
    buf = io.StringIO()
    frame.to_csv(buf, index=False, float_format="%.10g", lineterminator="\n")
    return buf.getvalue().encode()


def awkward_floats(n: int = 50_000, seed: int = 3) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.concatenate(
        [
            rng.standard_normal(n) * 10.0 ** rng.integers(-40, 40, n),
            np.round(rng.uniform(-1e5, 1e5, n), 3),
            rng.integers(-(10**12), 10**12, 1000).astype(float),
            10.0 ** np.arange(-12, 16),
            -(10.0 ** np.arange(-6, 12)),
            [
                0.0,
                -0.0,
                np.inf,
                -np.inf,
                np.nan,
                5e-324,
                2.2250738585072014e-308,
                1.7e308,
                0.5,
                0.05,
                9.9999999995,
                9.99999999949,
                99999.999995,
                12345678905.0,
                12345678915.0,
                1.0000000005,
                0.00010000000005,
                1e-5,
                0.0001,
                123456789.0,
                1234567890.0,
            ],
        ]
    )


def test_float_text_is_percent_10g():
    x = awkward_floats()
    text = float_text(x)
    ours = [as_text(row) for row in text]
    ref = ["" if np.isnan(v) else "%.10g" % v for v in x]  # noqa: UP031 (the reference)
    bad = [(v, a, b) for v, a, b in zip(x, ours, ref) if a != b]
    assert not bad, bad[:5]


def test_ints_and_bools():
    x = np.array([0, 1, -1, 9, 10, -1234567890123, 2**62])
    assert [as_text(r) for r in int_text(x)] == [str(v) for v in x]
    frame = pd.DataFrame({"flag": [True, False, True], "n": [1, 22, 333]})
    assert csv_bytes(frame) == pandas_text(frame)


def test_mixed_frame_equals_pandas():
    rng = np.random.default_rng(5)
    n = 20_000
    frame = pd.DataFrame(
        {
            "variant": rng.choice(["baseline", "condition1", "c2"], n),
            "omega_rad_s": np.linspace(0, 471.24, n),
            "x_m": rng.standard_normal(n) * 1e-4,
            "e_J": np.where(rng.random(n) < 0.01, np.inf, rng.random(n)),
            "nan": np.where(rng.random(n) < 0.5, np.nan, 1.5),
            "k": rng.integers(0, 2, n),
        }
    )
    assert csv_bytes(frame) == pandas_text(frame)
    frame["variant"] = frame["variant"].astype(object)
    assert csv_bytes(frame) == pandas_text(frame)


def test_text_needing_quotes_falls_back_to_pandas():
    frame = pd.DataFrame({"note": ["plain", "a, b", 'say "x"'], "v": [1.0, 2.5, 3.0]})
    assert csv_bytes(frame) == pandas_text(frame)
    frame = pd.DataFrame({"note": ["a", None], "v": [1.0, 2.0]})
    assert csv_bytes(frame) == pandas_text(frame)


@pytest.mark.parametrize(
    "path", sorted(str(p.relative_to(ROOT)) for p in (ROOT / "results").glob("*/*.csv"))
)
def test_committed_tables_rewrite_identically(path):
    frame = pd.read_csv(ROOT / path)
    assert csv_bytes(frame) == pandas_text(frame)


@pytest.mark.parametrize("study", ["sweep_baseline", "sweep_conditions"])
def test_committed_sweep_files_byte_identical(study):
    path = ROOT / "results" / study / "sweep.csv"
    assert csv_bytes(pd.read_csv(path)) == path.read_bytes()


def _chunked(frame: pd.DataFrame, size: int, fmt: str = "csv") -> ChunkedTable:
    return ChunkedTable(lambda: (frame.iloc[s : s + size] for s in range(0, len(frame), size)), fmt)


def test_streaming_writes_the_same_file_as_the_whole_frame(tmp_path):
    rng = np.random.default_rng(8)
    n = 30_011
    frame = pd.DataFrame(
        {
            "variant": "v",
            "w": np.sort(rng.uniform(0, 400, n)),
            "a": rng.lognormal(-10, 4, n),
            "r": rng.integers(0, 2, n),
        }
    )
    write_csv(tmp_path / "whole.csv", frame)
    write_chunked(tmp_path / "chunks.csv", _chunked(frame, 7_000))
    whole = (tmp_path / "whole.csv").read_bytes()
    assert whole == (tmp_path / "chunks.csv").read_bytes() == pandas_text(frame)
    back = pd.read_csv(tmp_path / "chunks.csv")
    np.testing.assert_allclose(back["a"], frame["a"], rtol=5e-10)


def test_csv_and_parquet_round_trip(tmp_path):
    rng = np.random.default_rng(9)
    n = 20_000
    frame = pd.DataFrame(
        {
            "variant": np.repeat(["a", "b"], n // 2),
            "w": np.linspace(0, 1, n),
            "x": rng.standard_normal(n),
            "e": np.where(np.arange(n) == 7, np.inf, rng.random(n)),
            "r": (np.arange(n) == 7).astype(int),
        }
    )
    write_chunked(tmp_path / "t.parquet", _chunked(frame, 3_000, "parquet"))
    back = pd.read_parquet(tmp_path / "t.parquet")
    pd.testing.assert_frame_equal(back, frame, check_dtype=False)  # bit-exact values
    write_chunked(tmp_path / "t.csv", _chunked(frame, 3_000))
    csv = pd.read_csv(tmp_path / "t.csv")
    assert (
        list(csv.columns) == list(frame.columns)
        and csv["variant"].tolist() == frame["variant"].tolist()
    )
    for col in ("w", "x", "e"):
        np.testing.assert_allclose(csv[col], frame[col], rtol=5e-10)
