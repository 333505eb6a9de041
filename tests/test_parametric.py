"""The parametric (Table 2) study: energies and MAC-labelled frequencies against the paper."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from casadi_model.cli import main
from casadi_model.loader import load_study
from casadi_model.paper import CONDITION_RIGIDITY, PUBLISHED
from casadi_model.studies import run_study
from casadi_model.variants import apply_variant

ROOT = Path(__file__).parents[1]
PUMP = ROOT / "studies" / "pumps" / "baseline.yaml"


@pytest.fixture(scope="module")
def table2(tmp_path_factory):
    out = tmp_path_factory.mktemp("t2") / "table2"
    assert main(["run", str(ROOT / "studies" / "table2.yaml"), "--out", str(out)]) == 0
    return out


def test_every_table2_number_passes(table2):
    comp = pd.read_csv(table2 / "paper_comparison.csv")
    assert list(comp.columns) == [
        "quantity",
        "paper",
        "ours",
        "rel_error",
        "tolerance",
        "status",
        "note",
    ]
    assert len(comp) == 24 and (comp.status == "pass").all()
    keys = [q.split(":")[0] for q in comp.quantity]
    assert all(k in PUBLISHED for k in keys)
    assert {
        f"table2.{c}.{q}"
        for c in ("condition1", "baseline", "condition2")
        for q in ("KE", "PE", *(f"f{i}" for i in range(1, 7)))
    } == set(keys)
    energy = comp[comp.quantity.str.contains(r"\.(?:KE|PE):", regex=True)]
    assert (energy.tolerance == 0.003).all()
    freq = comp[~comp.index.isin(energy.index)]
    assert (abs(freq.ours - freq.paper) <= 0.005 + 1e-9).all()


def test_condition1_f5_f6_swap_is_stated(table2):
    comp = pd.read_csv(table2 / "paper_comparison.csv")
    comp = comp.assign(key=comp.quantity.str.split(":").str[0]).set_index("key")
    for f in ("f5", "f6"):
        assert "swapped relative to mode shape" in comp.loc[f"table2.condition1.{f}", "note"]
        assert "MAC" in comp.loc[f"table2.condition1.{f}", "note"]
    assert (
        not comp.note.str.contains("swapped")
        .drop(["table2.condition1.f5", "table2.condition1.f6"])
        .any()
    )


def test_physical_measures_reverse_the_ranking(table2):
    v = pd.read_csv(table2 / "variants.csv").set_index("variant")
    order = ["condition1", "baseline", "condition2"]
    assert v.loc[order, "paper_total_J"].is_monotonic_decreasing
    assert v.loc[order, "cycle_mean_total_J"].is_monotonic_increasing
    assert v.loc[order, "transmitted_force_N"].is_monotonic_increasing
    notes = (table2 / "notes.md").read_text()
    assert "rises with stiffness" in notes and "energy_ranking.png" in notes
    assert (table2 / "energy_ranking.png").exists()


def test_conditions_change_springs_1_to_4_only():
    study = load_study(ROOT / "studies" / "table2.yaml")
    for v in study.settings["variants"]:
        if "rigidity" in v:
            assert v["target"] == "suspension"
            assert v["rigidity"] == CONDITION_RIGIDITY[v["name"]]
            pump = apply_variant(study.pump, v, study.source, "v")
            shock = pump.springs[pump.select("shockloop")[0]].rigidity
            assert (shock.kxx, shock.kyy, shock.kzz) == (19538, 19538, 7490)
            assert pump.springs[0].rigidity.kzz == CONDITION_RIGIDITY[v["name"]]["kzz"]
    assert run_study(study).summary["paper_comparison"]["miss"] == 0


def test_bare_variant_is_the_pump_and_bad_target_fails(tmp_path, capsys):
    study = tmp_path / "p.yaml"
    study.write_text(
        f"kind: parametric\ntitle: t\npump: {PUMP}\n"
        "variants: [{name: mine}, {name: stiff, target: suspension, "
        "rigidity: {kzz: 18700}}]\n"
    )
    assert main(["run", str(study), "--out", str(tmp_path / "o")]) == 0
    v = pd.read_csv(tmp_path / "o" / "variants.csv").set_index("variant")
    # without reproduces: the reference's modes by number (ascending), no paper comparison
    assert [v.loc["mine", f"mode{n}_mac"] for n in range(1, 7)] == pytest.approx([1.0] * 6)
    assert v.loc["mine", [f"mode{n}_rad_s" for n in range(1, 7)]].is_monotonic_increasing
    assert v.loc["mine", "mode1_rpm"] == pytest.approx(v.loc["mine", "mode1_rad_s"] * 30 / np.pi)
    assert not (tmp_path / "o" / "paper_comparison.csv").exists()
    study.write_text(
        f"kind: parametric\ntitle: t\npump: {PUMP}\nvariants: [{{name: a, rigidity: {{kzz: 1}}}}]\n"
    )
    assert main(["run", str(study), "--out", str(tmp_path / "o2")]) == 2
    assert "variants[0].target" in capsys.readouterr().err
