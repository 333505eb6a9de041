"""The command line: run (one study or a batch), check, schema, report, golden, deps; exit
statuses; atomic output; a failed run beside the results, not over them; the umask."""

import json
import subprocess
import sys
from pathlib import Path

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
    proc = subprocess.run(
        [sys.executable, "-m", "casadi_model", "check", str(bad)], capture_output=True, text=True
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    assert str(bad) in proc.stderr
    ok = subprocess.run(
        [sys.executable, "-m", "casadi_model", "check", str(study_path("baseline_modal"))],
        capture_output=True,
        text=True,
    )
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


# ---------------------------------------------------------------- batches, failed runs, umask

# Each limit alone is met somewhere in the box, together they are not: IPOPT decides (exit 3).
# (A limit the bounds alone rule out is refused before solving, exit 2: tests/test_optimise.py.)
INFEASIBLE = (
    "kind: optimise\ntitle: t\npump: {pump}\nobjective: paper_total_J\n"
    "constraints: {{max_sag_m: 1.0e-3, resonance: {{band_rad_s: [200, 400], "
    "side: below}}}}\n"
    "verification: {{grid_per_axis: 3, multistart: 1, scipy: false}}\n"
    "variables:\n  - {{target: suspension, parameter: kzz, lower: 3700, upper: 18700}}\n"
)
FEASIBLE = INFEASIBLE.replace("max_sag_m: 1.0e-3", "max_sag_m: 5.0e-3")


def _optimise_study(tmp_path, text: str) -> Path:
    path = tmp_path / "opt.yaml"
    path.write_text(text.format(pump=study_path("pumps/baseline")), encoding="utf-8")
    return path


def test_failed_optimisation_keeps_the_earlier_result(tmp_path, capsys):
    out = tmp_path / "opt"
    path = _optimise_study(tmp_path, FEASIBLE)
    assert main(["run", str(path), "--out", str(out)]) == 0
    good = {p.name: p.read_bytes() for p in out.iterdir()}
    path = _optimise_study(tmp_path, INFEASIBLE)
    capsys.readouterr()
    assert main(["run", str(path), "--out", str(out)]) == 3
    err = capsys.readouterr().err
    failed = tmp_path / "opt.failed"
    assert f"failed run and log in {failed}" in err and f"earlier results in {out} kept" in err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == good  # untouched
    summary = json.loads((failed / "summary.json").read_text())
    assert summary["success"] is False and "EXIT" in (failed / "ipopt.log").read_text()
    path = _optimise_study(tmp_path, FEASIBLE)
    assert main(["run", str(path), "--out", str(out)]) == 0
    assert not failed.exists()  # a later success removes the stale failed run


def test_batch_runs_every_study_and_exits_with_the_worst(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    bad = tmp_path / "bad.yaml"
    bad.write_text("kind: modal\ntitle: x\npump: missing.yaml\n")
    modal = tmp_path / "modal.yaml"
    modal.write_text(
        study_path("baseline_modal")
        .read_text()
        .replace("pumps/baseline.yaml", str(study_path("pumps/baseline")))
    )
    infeasible = _optimise_study(tmp_path, INFEASIBLE)
    status = main(["run", str(bad), str(infeasible), str(modal)])
    captured = capsys.readouterr()
    assert status == 3  # the largest of 2 (bad input), 3 (solver failed) and 0
    assert (tmp_path / "results" / "modal" / "summary.json").is_file()  # ran after the failures
    assert (tmp_path / "results" / "opt.failed" / "summary.json").is_file()
    assert (
        not (tmp_path / "results" / "opt").exists() and not (tmp_path / "results" / "bad").exists()
    )
    assert "wrote results/modal" in captured.out
    assert len(captured.err.strip().splitlines()) == 2  # one line per failed study
    assert main(["run", str(modal), str(modal), "--out", "x"]) == 2
    assert "--out takes one study" in capsys.readouterr().err


def test_adopt_keeps_agreeing_files(tmp_path):
    out = tmp_path / "r"
    assert main(["run", str(study_path("baseline_modal")), "--out", str(out)]) == 0
    (out / "modes.csv").write_text((out / "modes.csv").read_text() + "")
    before = {p.name: p.stat().st_mtime_ns for p in out.iterdir()}
    assert main(["run", str(study_path("baseline_modal")), "--out", str(out), "--adopt"]) == 0
    assert (out / "modes.csv").stat().st_mtime_ns == before["modes.csv"]  # kept as it was
    assert not list(tmp_path.glob(".tmp-*"))


@pytest.mark.parametrize("umask", [0o022, 0o002])
def test_results_take_the_umask(tmp_path, umask):
    import os

    old = os.umask(umask)
    try:
        out = tmp_path / "r"
        assert main(["run", str(study_path("baseline_modal")), "--out", str(out)]) == 0
        assert main(["run", str(study_path("baseline_modal")), "--out", str(out), "--adopt"]) == 0
    finally:
        os.umask(old)
    assert out.stat().st_mode & 0o777 == 0o777 & ~umask
    assert {p.stat().st_mode & 0o777 for p in out.iterdir()} == {0o666 & ~umask}


def test_deps_names_each_study_pump(capsys):
    assert main(["deps", str(study_path("baseline_modal")), str(study_path("opt_position"))]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("results/baseline_modal/summary.json: ")
    assert lines[0].endswith("studies/pumps/baseline.yaml")
    assert lines[1].endswith("studies/pumps/opt_position.yaml")


def test_report_and_golden_are_subcommands(tmp_path, capsys):
    assert main(["report", "--studies-for", "fig7", "--studies", str(study_path("x").parent)]) == 0
    assert "sweep_baseline" in capsys.readouterr().out.split()
    assert main(["report", "--studies-for", "fig99", "--studies", str(study_path("x").parent)]) == 1
    a, b = tmp_path / "a", tmp_path / "b"
    for folder in (a, b):
        assert main(["run", str(study_path("baseline_modal")), "--out", str(folder)]) == 0
    capsys.readouterr()
    assert main(["golden", "compare", str(a), str(b)]) == 0
    assert main(["golden", "adopt", str(a), str(b)]) == 0
    assert "agrees with the record" in capsys.readouterr().out and not a.exists()
