"""The command line: run, check, schema; exit statuses; atomic output."""

import json
import subprocess
import sys

import pytest

from casadi_model.cli import main
from tests.conftest import study_path


def test_run_writes_the_modal_outputs(tmp_path, capsys):
    out = tmp_path / "modal"
    assert main(["run", str(study_path("baseline_modal")), "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert len(summary["natural_frequencies_rad_s"]) == 6
    assert summary["natural_frequencies_rad_s"] == sorted(summary["natural_frequencies_rad_s"])
    assert len(summary["stiffness_matrix"]) == 6 and len(summary["mass_matrix"][0]) == 6
    header = (out / "modes.csv").read_text().splitlines()[0].split(",")
    assert header[:5] == ["mode", "omega_rad_s", "omega_rpm", "f_Hz", "dominant_dof"]
    comp = (out / "paper_comparison.csv").read_text().splitlines()[0]
    assert comp == "quantity,paper,ours,rel_error,tolerance,status,note"
    assert (out / "frequencies.png").stat().st_size > 1000
    assert not list(tmp_path.glob(".tmp-*"))


def test_check_and_bad_file_exit_2_without_traceback(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("kind: modal\ntitle: x\npump: {mass: {m: -1}}\n")
    proc = subprocess.run([sys.executable, "-m", "casadi_model", "check", str(bad)],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    assert str(bad) in proc.stderr
    ok = subprocess.run([sys.executable, "-m", "casadi_model", "check",
                         str(study_path("baseline_modal"))], capture_output=True, text=True)
    assert ok.returncode == 0 and "ok (kind modal" in ok.stdout


def test_failed_run_leaves_earlier_results_untouched(tmp_path):
    out = tmp_path / "r"
    assert main(["run", str(study_path("baseline_modal")), "--out", str(out)]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    bad = tmp_path / "bad.yaml"
    bad.write_text("kind: modal\ntitle: x\npump: missing.yaml\n")
    assert main(["run", str(bad), "--out", str(out)]) == 2
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_schema_is_valid_json_schema(capsys):
    jsonschema = pytest.importorskip("jsonschema")
    assert main(["schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    jsonschema.Draft202012Validator.check_schema(schema)
    assert main(["schema", "--pump"]) == 0
    jsonschema.Draft202012Validator.check_schema(json.loads(capsys.readouterr().out))
