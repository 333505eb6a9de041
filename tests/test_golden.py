"""Reproducibility: the committed ``results/`` is the golden record.

Every ``studies/*.yaml`` is regenerated in-process (``load_study`` -> ``run_study`` ->
``StudyResult.save``) into a temporary folder, once, and compared with ``results/<study>/`` by
:mod:`casadi_model.golden`:

* CSV files: same columns and rows; numeric columns within ``rtol`` 1e-7 for direct
  computations, 1e-4 for studies whose numbers come out of an optimiser (kinds ``optimise`` and
  ``calibrate``); text columns equal;
* ``summary.json``: every number within the same tolerance, timing fields (``*_time_s`` ...)
  excluded, optimality residuals and multipliers to 1e-6 absolute, everything else equal;
* figures byte-identical, ``notes.md`` equal apart from durations in ms, logs equal apart from
  their timing lines;
* near a structural zero, a difference below ``rtol * 1e-6 *`` the largest magnitude of its
  column (or JSON list) counts as round-off.

A failure names the file, the column and row (or the key) and the difference. A study whose
results folder is not committed yet is skipped with that message; a results folder without a
study file fails. ``make golden`` rewrites the record after an intended change.
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import pandas as pd
import pytest

from casadi_model import golden
from casadi_model.loader import load_study
from casadi_model.report import GENERATED
from casadi_model.studies import run_study

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "results"
STUDY_FILES = sorted((ROOT / "studies").glob("*.yaml"))


def test_every_results_folder_has_a_study_file():
    folders = sorted(p.name for p in RESULTS.iterdir() if p.is_dir() and not p.name.startswith("."))
    orphans = [name for name in folders if not (ROOT / "studies" / f"{name}.yaml").is_file()]
    assert not orphans, (
        f"results/ has folders without a study file: {orphans} "
        "(renamed or deleted study? remove the folder or restore studies/<name>.yaml)"
    )


def test_results_top_level_holds_only_study_folders_and_generated_files():
    stray = sorted(
        p.name
        for p in RESULTS.iterdir()
        if p.is_file() and not p.name.startswith(".") and p.name not in GENERATED
    )
    assert not stray, f"unexpected files at the top of results/: {stray}"


@pytest.mark.parametrize("study_file", STUDY_FILES, ids=[p.stem for p in STUDY_FILES])
def test_study_matches_the_golden_record(study_file, tmp_path, monkeypatch):
    name = study_file.stem
    record = RESULTS / name
    if not (record / "summary.json").is_file():
        pytest.skip(f"results/{name}/ is not committed yet: run `make {name}` and commit it")
    monkeypatch.chdir(ROOT)  # as `make` runs it: paths relative to the project root
    study = load_study(Path("studies") / study_file.name)
    out = tmp_path / name
    out.mkdir()
    run_study(study).save(out)
    rtol = golden.rtol_for(study.kind)
    diffs = [str(d) for ds in golden.compare_folders(out, record, rtol).values() for d in ds]
    assert not diffs, (
        f"{name} (kind {study.kind}, rtol {rtol:g}): regenerated results differ from the record "
        f"results/{name}/ ({len(diffs)} differences; `make golden` rewrites the record after an "
        "intended change):\n" + "\n".join(diffs[:40])
    )


# ---------------------------------------------------------------- the comparator itself


def _folder(path: Path, summary: dict, table: pd.DataFrame, extra: dict | None = None) -> Path:
    path.mkdir(parents=True)
    (path / "summary.json").write_text(json.dumps(summary))
    table.to_csv(path / "curve.csv", index=False, float_format="%.10g")
    for name, text in (extra or {}).items():
        (path / name).write_text(text)
    return path


def test_comparator_names_file_column_row_and_difference(tmp_path):
    table = pd.DataFrame(
        {"omega_rad_s": [1.0, 2.0, 3.0], "x_m": [1e-3, 2e-3, 3e-3], "dof": ["x", "y", "z"]}
    )
    old = _folder(tmp_path / "old", {"kind": "sweep", "a": [1.0, 2.0]}, table)
    changed = table.copy()
    changed.loc[2, "x_m"] = 3.0001e-3
    changed.loc[1, "dof"] = "thy"
    new = _folder(tmp_path / "new", {"kind": "sweep", "a": [1.0, 2.0]}, changed)
    diffs = [str(d) for ds in golden.compare_folders(new, old).values() for d in ds]
    assert len(diffs) == 2, diffs
    assert diffs[0].startswith(
        "curve.csv: column x_m, row 2: new 0.0030001, record 0.003, difference 1e-07"
    )
    assert diffs[1] == "curve.csv: column dof, row 1: new 'thy', record 'y'"


def test_comparator_tolerances_and_timing_fields(tmp_path):
    table = pd.DataFrame({"x_m": [1.0, 0.0]})
    old = _folder(
        tmp_path / "old",
        {
            "kind": "optimise",
            "optimum": {"objective": 0.245, "solve_time_s": 0.01, "kkt_residual": 1e-10},
        },
        table,
    )
    new = _folder(
        tmp_path / "new",
        {
            "kind": "optimise",
            "optimum": {
                "objective": 0.245 * (1 + 5e-5),
                "solve_time_s": 3.0,
                "kkt_residual": 4e-10,
            },
        },
        pd.DataFrame({"x_m": [1.0 + 5e-5, 1e-12]}),
    )
    assert all(not d for d in golden.compare_folders(new, old).values())  # loose: optimiser
    tight = [
        str(d) for ds in golden.compare_folders(new, old, golden.TIGHT_RTOL).values() for d in ds
    ]
    assert any("optimum.objective" in d for d in tight) and any("x_m, row 0" in d for d in tight)
    assert not any("solve_time_s" in d or "kkt_residual" in d for d in tight)


def test_comparator_files_present_in_one_folder_only(tmp_path):
    table = pd.DataFrame({"x_m": [1.0]})
    old = _folder(tmp_path / "old", {"kind": "modal"}, table, {"notes.md": "a\n"})
    new = _folder(tmp_path / "new", {"kind": "modal"}, table, {"extra.md": "b\n"})
    diffs = golden.compare_folders(new, old)
    assert [str(d) for d in diffs["notes.md"]] == ["notes.md: (file): in the recorded folder only"]
    assert [str(d) for d in diffs["extra.md"]] == ["extra.md: (file): not in the recorded folder"]


def test_adopt_keeps_agreeing_files_and_takes_changed_ones(tmp_path):
    table = pd.DataFrame({"x_m": [1.0, 2.0]})
    target = _folder(
        tmp_path / "results" / "s",
        {"kind": "modal", "build_time_s": 1.0},
        table,
        {"notes.md": "same\n", "old_only.md": "gone\n"},
    )
    os.utime(target / "notes.md", (1_000_000, 1_000_000))
    new = _folder(
        tmp_path / "results" / ".tmp-run-s",
        {"kind": "modal", "build_time_s": 7.0},
        pd.DataFrame({"x_m": [1.0, 2.5]}),
        {"notes.md": "same\n"},
    )
    before_summary = (target / "summary.json").read_text()
    changed = golden.adopt(new, target)
    assert changed == ["curve.csv"]
    assert (target / "summary.json").read_text() == before_summary  # only timing differed
    assert (target / "notes.md").stat().st_mtime == 1_000_000  # kept as it was
    assert pd.read_csv(target / "curve.csv").x_m.tolist() == [1.0, 2.5]
    assert not (target / "old_only.md").exists() and not new.exists()
    assert sorted(p.name for p in target.parent.iterdir()) == ["s"]  # no scratch left


def test_adopt_with_nothing_changed_only_touches_the_summary(tmp_path):
    table = pd.DataFrame({"x_m": [1.0]})
    target = _folder(tmp_path / "s", {"kind": "modal"}, table)
    os.utime(target / "summary.json", (1_000_000, 1_000_000))
    new = _folder(tmp_path / ".tmp-run-s", {"kind": "modal"}, table)
    assert golden.adopt(new, target) == []
    assert (target / "summary.json").stat().st_mtime > time.time() - 600
    assert not new.exists()


def test_adopt_force_takes_everything(tmp_path):
    table = pd.DataFrame({"x_m": [1.0]})
    target = _folder(tmp_path / "s", {"kind": "modal", "solve_time_s": 1.0}, table)
    new = _folder(tmp_path / ".tmp-run-s", {"kind": "modal", "solve_time_s": 2.0}, table)
    golden.adopt(new, target, force=True)
    assert json.loads((target / "summary.json").read_text())["solve_time_s"] == 2.0


def test_comparator_numeric_column_with_blank_cells(tmp_path):
    """A numeric column with empty cells (pandas reads it as text) is still compared within
    tolerance, and a blank against a number is a difference."""
    (tmp_path / "old.csv").write_text("q,R_m\na,\nb,0.005267987159\n")
    (tmp_path / "same.csv").write_text("q,R_m\na,\nb,0.005267987160\n")
    (tmp_path / "diff.csv").write_text("q,R_m\na,0.1\nb,0.005267987159\n")
    assert golden.compare_csv(tmp_path / "same.csv", tmp_path / "old.csv", 1e-7) == []
    diffs = [str(d) for d in golden.compare_csv(tmp_path / "diff.csv", tmp_path / "old.csv", 1e-7)]
    assert len(diffs) == 1 and diffs[0].startswith(
        "diff.csv: column R_m, row 0: new 0.1, record nan"
    )
