"""Every script in examples/ runs as written (matplotlib's Agg backend set here, by the test,
never by the package) and says what it made; each is linked from README.md."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from tests.conftest import ROOT

EXAMPLES = sorted((ROOT / "examples").glob("*.py"))


def test_there_are_at_least_four_examples_each_linked_from_readme():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert len(EXAMPLES) >= 4
    for path in EXAMPLES:
        assert f"(examples/{path.name})" in readme, f"README does not link {path.name}"


#: what each example's optional argument is: a figure file, an output folder, or none
ARGUMENT = {
    "compare_two_designs": "figure",
    "replot_results_folder": "figure",
    "optimise_to_dataframe": "folder",
    "own_pump_from_yaml": None,
    "update_from_tap_test": "figure",
}


def test_every_example_is_listed_here():
    assert {p.stem for p in EXAMPLES} == set(ARGUMENT)


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_example_runs(path, tmp_path):
    kind = ARGUMENT[path.stem]
    out = tmp_path / ("out.png" if kind == "figure" else "out")
    env = dict(os.environ, MPLBACKEND="Agg")
    proc = subprocess.run(
        [sys.executable, str(path), *([str(out)] if kind else [])],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip()
    if kind == "figure":
        assert out.stat().st_size > 10_000 and f"wrote {out}" in proc.stdout
    elif kind == "folder":
        assert (out / "summary.json").is_file() and (out / "variables.csv").is_file()
