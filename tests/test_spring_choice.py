"""Springs you can order: the wire series and coil steps, and the branch and bound of the
committed opt_spring_geometry study checked against its own table."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from casadi_model.kinds.spring_design import WIRE_SERIES
from casadi_model.optimise.discrete import SERIES, coil_neighbours, coil_values, series_values

RESULTS = Path(__file__).resolve().parents[1] / "results" / "opt_spring_geometry"


def test_series_are_iso3_preferred_numbers():
    assert set(SERIES) == set(WIRE_SERIES)
    for name, n in (("ISO3-R20", 20), ("ISO3-R40", 40)):
        v = np.array(SERIES[name])
        assert v.size == n
        # rounded values of 10^(i/n): within 1.3 % of the exact geometric series (ISO 3)
        assert np.max(np.abs(v / 10 ** (np.arange(n) / n) - 1)) < 0.013
    assert series_values([0.001, 0.002, 0.0015], 0.0012, 0.002).tolist() == [0.0015, 0.002]
    with pytest.raises(ValueError, match="not one of"):
        series_values("R10", 0.001, 0.002)


def test_coil_grid_and_neighbours():
    assert coil_values(0.25, 3.0, 3.6).tolist() == [3.0, 3.25, 3.5]
    assert coil_neighbours(13.0, 1.0, 3, 15) == [13.0]
    assert coil_neighbours(15.0, 0.5, 3, 15) == [15.0]
    with pytest.raises(ValueError):
        coil_values(0.3, 1, 2)


def test_committed_discrete_design_is_the_best_orderable_node():
    summary = json.loads((RESULTS / "summary.json").read_text())
    d = summary["discrete"]
    table = pd.read_csv(RESULTS / "discrete.csv")
    rounded = table[(table.node == "rounded") & table.feasible.astype(bool)]
    assert d["best"]["objective"] == pytest.approx(rounded.objective.min(), rel=1e-9)
    assert d["best"]["objective"] >= d["continuous"] - 1e-9  # a relaxation bounds it below
    assert (table[table.node == "pruned"].bound >= d["best"]["objective"] * (1 - 1e-9)).all()
    relax = table[table.node == "relaxation"]
    assert set(np.round(relax.wire_diameter * 1e3, 6)) <= {round(x, 6) for x in SERIES["ISO3-R20"]}
    assert (rounded.active_coils * 2 % 1 == 0).all()  # half coils
    assert d["cost_of_rounding"] == pytest.approx(d["best"]["objective"] - d["continuous"])
