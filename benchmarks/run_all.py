"""All benchmarks (``make bench``): writes ``results/benchmarks.csv`` and prints one table.

Rows ``benchmark, value, unit, note`` (the format of ``benchmarks/_rows.py``), each with the
columns ``reference, reference_value, speedup, goal, met`` of the headline pairs written there
(``_rows.PAIRS``): every figure beside its reference measured in the same run, and its goal.
The printed table holds the headline rows; the CSV holds every row.

* ``startup.check`` / ``startup.run_response``: ``casadi-model check`` of a modal study and
  ``casadi-model run`` of ``response_baseline`` in a fresh process (best of 5), beside
  ``startup.ref_import_numpy_casadi`` (a fresh interpreter importing numpy and casadi: the
  floor of any command that touches the model);
* ``golden.batch``: every study (``casadi-model run -jN``, N the cores) and the report into a
  scratch folder: the work of ``make golden``; beside ``golden.ref_one_process`` (the same
  batch in one process) and ``golden.ref_process_per_study`` (the sum of ``cli_run.*``);

* ``make_reproduce_warm``: wall time of ``make reproduce`` with everything up to date (median
  of three, after one warming run);
* ``make_reproduce_cold_fresh_clone``: ``make fresh-clone`` (clone HEAD, create the venv,
  install, run every study, build the report), unless ``--no-cold``;
* ``cli_run.<study>``: wall time of ``casadi-model run`` of each ``studies/*.yaml`` in a fresh
  process (imports included) into a scratch folder;
* the rows of every ``benchmarks/bench_*.py`` (found by name, sorted: a new suite needs no
  edit here), each providing ``run() -> list[dict]`` with the same keys. The sweep rows
  (``sweep_kernel.*``, ``csv_writer.*``, ``sweep_figure.*``, ``sweep_study_*``) put each
  figure beside its reference measured in the same run (``*.ref_*``: numpy batched solve,
  previous modal superposition, mapped CasADi Function, ``DataFrame.to_csv``, raw figure) and
  name the goal in the note; ``sweep_study_*.peak_rss`` is the peak memory of a 1e6- and a
  1e7-speed sweep study.

Timings are machine dependent and are not part of the golden record (``results/benchmarks.csv``
is excluded from the results digest in ``metadata.json``). The file is written atomically.

Run from the project root::

    .venv/bin/python benchmarks/run_all.py [--no-cold] [--out results/benchmarks.csv]
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
from _rows import ROW_COLUMNS as COLUMNS
from _rows import TABLE_COLUMNS, annotated, format_table, row, table

ENV = {**os.environ, "CASADI_MODEL_QUIET": "1"}


def wall_time(cmd, cwd=ROOT) -> float:
    """Seconds a command takes (it must succeed)."""
    start = time.perf_counter()
    proc = subprocess.run(cmd, cwd=cwd, env=ENV, capture_output=True, text=True)
    elapsed = time.perf_counter() - start
    if proc.returncode != 0:
        raise RuntimeError(
            f"{' '.join(map(str, cmd))} failed ({proc.returncode}):\n"
            f"{proc.stdout[-2000:]}{proc.stderr[-2000:]}"
        )
    return elapsed


def bench_make_warm(repeat: int = 3) -> list[dict]:
    """``make reproduce`` with nothing to do: the warm rebuild."""
    wall_time(["make", "--no-print-directory", "reproduce"])
    times = [wall_time(["make", "--no-print-directory", "reproduce"]) for _ in range(repeat)]
    return [
        row(
            "make_reproduce_warm",
            statistics.median(times),
            "s",
            f"median of {repeat}, everything up to date; {os.cpu_count()} cores",
        )
    ]


def bench_make_cold() -> list[dict]:
    """``make fresh-clone``: cold ``make reproduce`` in a fresh clone of HEAD, venv included."""
    proc = subprocess.run(
        ["make", "--no-print-directory", "fresh-clone"],
        cwd=ROOT,
        env=ENV,
        capture_output=True,
        text=True,
    )
    m = re.search(r"make reproduce took (\d+) ms", proc.stdout)
    if not m:  # reproduce itself failed (an unclean git status afterwards is only noted)
        raise RuntimeError(f"make fresh-clone failed:\n{proc.stdout[-3000:]}{proc.stderr[-2000:]}")
    clean = "git status clean" in proc.stdout
    return [
        row(
            "make_reproduce_cold_fresh_clone",
            int(m.group(1)) / 1000.0,
            "s",
            f"fresh clone of HEAD, venv creation and install included; git status "
            f"{'clean' if clean else 'NOT clean'} afterwards; {os.cpu_count()} cores",
        )
    ]


def bench_studies() -> list[dict]:
    """``casadi-model run`` of each study in a fresh process."""
    cli = ROOT / ".venv" / "bin" / "casadi-model"
    cmd = [str(cli)] if cli.exists() else [sys.executable, "-m", "casadi_model"]
    rows = []
    with tempfile.TemporaryDirectory() as scratch:
        for study in sorted((ROOT / "studies").glob("*.yaml")):
            out = Path(scratch) / study.stem
            t = wall_time([*cmd, "run", str(study.relative_to(ROOT)), "--out", str(out)])
            rows.append(row(f"cli_run.{study.stem}", t, "s", "fresh process, imports included"))
    return rows


def suites() -> list[str]:
    """The suite names: every ``benchmarks/bench_*.py``, sorted."""
    return sorted(p.stem for p in (ROOT / "benchmarks").glob("bench_*.py"))


def cli_command() -> list[str]:
    cli = ROOT / ".venv" / "bin" / "casadi-model"
    return [str(cli)] if cli.exists() else [sys.executable, "-m", "casadi_model"]


def best_wall_time(cmd, repeat: int = 5, cwd=ROOT) -> float:
    """The least of ``repeat`` wall times (the least disturbed by other load)."""
    return min(wall_time(cmd, cwd) for _ in range(repeat))


def bench_startup(repeat: int = 5) -> list[dict]:
    """Start-up: ``check`` and a ``response`` run in a fresh process, and the import floor."""
    cmd = cli_command()
    note = f"fresh process, best of {repeat}; {os.cpu_count()} cores"
    floor = best_wall_time([sys.executable, "-c", "import numpy, casadi"], repeat)
    check = best_wall_time([*cmd, "check", "studies/baseline_modal.yaml"], repeat)
    with tempfile.TemporaryDirectory() as scratch:
        run = best_wall_time(
            [
                *cmd,
                "run",
                "studies/response_baseline.yaml",
                "--out",
                str(Path(scratch) / "response"),
            ],
            repeat,
        )
    return [
        row("startup.check", check, "s", "casadi-model check studies/baseline_modal.yaml; " + note),
        row(
            "startup.run_response",
            run,
            "s",
            "casadi-model run studies/response_baseline.yaml; " + note,
        ),
        row(
            "startup.ref_import_numpy_casadi",
            floor,
            "s",
            "reference: python -c 'import numpy, casadi'; " + note,
        ),
    ]


def bench_golden(per_study: list[dict]) -> list[dict]:
    """Every study and the report into a scratch folder: ``-jN`` and in one process."""
    cmd = cli_command()
    jobs = os.cpu_count() or 1
    rows = []
    for name, flags in (("golden.batch", [f"-j{jobs}"]), ("golden.ref_one_process", [])):
        with tempfile.TemporaryDirectory() as scratch:
            shutil.copytree(ROOT / "studies", Path(scratch) / "studies")
            studies = sorted(
                str(p.relative_to(scratch)) for p in (Path(scratch) / "studies").glob("*.yaml")
            )
            start = time.perf_counter()
            wall_time([*cmd, "run", *flags, *studies], cwd=scratch)
            wall_time([*cmd, "report", "--results", "results"], cwd=scratch)
            rows.append(
                row(
                    name,
                    time.perf_counter() - start,
                    "s",
                    f"casadi-model run {' '.join(flags + ['studies/*.yaml'])} + report "
                    f"into a scratch folder ({len(studies)} studies; what make golden "
                    f"runs); {jobs} cores",
                )
            )
    total = sum(r["value"] for r in per_study)
    rows.append(
        row(
            "golden.ref_process_per_study",
            total,
            "s",
            f"reference: the sum of the {len(per_study)} cli_run.* rows (one fresh "
            "process per study, no report)",
        )
    )
    return rows


def suite_rows(name: str) -> list[dict]:
    """The rows of ``benchmarks/<name>.py``'s ``run()`` (a note row if it has none)."""
    path = ROOT / "benchmarks" / f"{name}.py"
    if not path.is_file():
        return []
    spec = importlib.util.spec_from_file_location(f"benchmarks_{name}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    if not hasattr(module, "run"):
        return [
            row(
                f"{name}.missing_run",
                float("nan"),
                "-",
                f"benchmarks/{name}.py defines no run() -> list[dict]; not collected",
            )
        ]
    rows = []
    try:
        suite = module.run()
    except Exception as exc:  # one broken suite does not lose the others' rows
        return [
            row(
                f"{name}.failed",
                float("nan"),
                "-",
                f"benchmarks/{name}.py run() raised {type(exc).__name__}: {exc}",
            )
        ]
    for r in suite:
        missing = set(COLUMNS) - set(r)
        if missing:
            raise ValueError(f"benchmarks/{name}.py: row {r} lacks {sorted(missing)}")
        rows.append({k: r[k] for k in COLUMNS})
    return rows


def write_csv_atomic(frame: pd.DataFrame, path: Path) -> None:
    """Write a CSV through a temporary file in the same folder and :func:`os.replace`."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".tmp-{path.name}-", dir=path.parent)
    os.close(fd)
    try:
        frame.to_csv(tmp, index=False, float_format="%.6g", lineterminator="\n")
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def print_optimise_table(rows) -> None:
    """The optimisation figures: each figure beside its reference and its goal, one table.

    ``cli_run.opt_*`` (end to end, goal <= 1 s), ``optimise.<case>`` (IPOPT's speed-up over
    SLSQP with finite differences on a numpy port, the exact-gradient SLSQP and CasADi
    sqpmethod beside it) and ``optimise.verification_grid.*`` (goal <= 1 s).
    """
    print("\noptimisation (figure, reference and goal measured in this run)")
    for r in rows:
        b, v = r["benchmark"], r["value"]
        if b.startswith("cli_run.opt_"):
            note = f"end to end, fresh process; goal <= 1 s: {'met' if v <= 1.0 else 'NOT met'}"
        elif b.startswith("optimise."):
            note = r["note"]
        else:
            continue
        print(f"  {b:<58} {v:>9.4g} {r['unit']:<2} {note}")


def only_suites(names, out: Path) -> int:
    """``--only``: the rows of the named suites replace theirs in ``out`` (others kept)."""
    unknown = sorted(set(names) - set(suites()))
    if unknown:
        print(f"unknown suites {unknown}; the suites are {suites()}", file=sys.stderr)
        return 2
    new = [r for name in names for r in suite_rows(name)]
    fresh = {r["benchmark"] for r in new}
    old = pd.read_csv(out, dtype=str, keep_default_na=False) if out.is_file() else None
    kept = [] if old is None else [r for r in old.to_dict("records") if r["benchmark"] not in fresh]
    rows = [{k: r[k] for k in COLUMNS} for r in kept] + new
    for r in rows[: len(kept)]:
        r["value"] = float(r["value"]) if r["value"] else float("nan")
    fresh_rows = [  # the kept rows keep their columns as written; the new ones as main() does
        {k: f"{v:.6g}" if isinstance(v, float) else v for k, v in r.items()}
        for r in annotated(rows)[len(kept) :]
    ]
    frame = pd.DataFrame(kept + fresh_rows, columns=COLUMNS + TABLE_COLUMNS)
    write_csv_atomic(frame, out)
    print(format_table(table(new)))
    print(f"wrote {out} ({len(new)} rows of {', '.join(names)} replaced or added)")
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--no-cold", action="store_true", help="skip the fresh-clone cold timing")
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "benchmarks.csv")
    ap.add_argument(
        "--only",
        nargs="+",
        metavar="SUITE",
        help="run only these benchmarks/bench_*.py suites (e.g. bench_pareto) and replace "
        "their rows in the existing --out file, keeping every other row",
    )
    args = ap.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    if args.only:
        return only_suites(args.only, args.out)
    rows = bench_make_warm()
    if not args.no_cold:
        rows += bench_make_cold()
    rows += bench_startup()
    per_study = bench_studies()
    rows += per_study + bench_golden(per_study)
    for name in suites():
        rows += suite_rows(name)
    frame = pd.DataFrame(annotated(rows), columns=COLUMNS + TABLE_COLUMNS)
    write_csv_atomic(frame, args.out)
    print(format_table(table(rows)))
    print(f"wrote {args.out} ({len(rows)} rows; the table above holds the headline figures)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
