"""All benchmarks (``make bench``): writes ``results/benchmarks.csv``.

Rows ``benchmark, value, unit, note``:

* ``make_reproduce_warm``: wall time of ``make reproduce`` with everything up to date (median
  of three, after one warming run);
* ``make_reproduce_cold_fresh_clone``: ``make fresh-clone`` (clone HEAD, create the venv,
  install, run every study, build the report), unless ``--no-cold``;
* ``cli_run.<study>``: wall time of ``casadi-model run`` of each ``studies/*.yaml`` in a fresh
  process (imports included) into a scratch folder;
* the rows of ``benchmarks/bench_responses.py`` and ``benchmarks/bench_optimise.py`` when
  present, each providing ``run() -> list[dict]`` with the same keys. The sweep rows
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
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
COLUMNS = ["benchmark", "value", "unit", "note"]
SUITES = ("bench_responses", "bench_optimise")
ENV = {**os.environ, "CASADI_MODEL_QUIET": "1"}


def wall_time(cmd, cwd=ROOT) -> float:
    """Seconds a command takes (it must succeed)."""
    start = time.perf_counter()
    proc = subprocess.run(cmd, cwd=cwd, env=ENV, capture_output=True, text=True)
    elapsed = time.perf_counter() - start
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed ({proc.returncode}):\n"
                           f"{proc.stdout[-2000:]}{proc.stderr[-2000:]}")
    return elapsed


def row(benchmark: str, value: float, unit: str, note: str = "") -> dict:
    """One benchmarks.csv row.

    Examples
    --------
    >>> row("x", 1.5, "s")
    {'benchmark': 'x', 'value': 1.5, 'unit': 's', 'note': ''}
    """
    return {"benchmark": benchmark, "value": float(value), "unit": unit, "note": note}


def bench_make_warm(repeat: int = 3) -> list[dict]:
    """``make reproduce`` with nothing to do: the warm rebuild."""
    wall_time(["make", "--no-print-directory", "reproduce"])
    times = [wall_time(["make", "--no-print-directory", "reproduce"]) for _ in range(repeat)]
    return [row("make_reproduce_warm", statistics.median(times), "s",
                f"median of {repeat}, everything up to date; {os.cpu_count()} cores")]


def bench_make_cold() -> list[dict]:
    """``make fresh-clone``: cold ``make reproduce`` in a fresh clone of HEAD, venv included."""
    proc = subprocess.run(["make", "--no-print-directory", "fresh-clone"], cwd=ROOT, env=ENV,
                          capture_output=True, text=True)
    m = re.search(r"make reproduce took (\d+) ms", proc.stdout)
    if proc.returncode != 0 or not m:
        raise RuntimeError(f"make fresh-clone failed:\n{proc.stdout[-3000:]}{proc.stderr[-2000:]}")
    clean = "git status clean" in proc.stdout
    return [row("make_reproduce_cold_fresh_clone", int(m.group(1)) / 1000.0, "s",
                f"fresh clone of HEAD, venv creation and install included; git status "
                f"{'clean' if clean else 'NOT clean'} afterwards; {os.cpu_count()} cores")]


def bench_studies() -> list[dict]:
    """``casadi-model run`` of each study in a fresh process."""
    cli = ROOT / ".venv" / "bin" / "casadi-model"
    cmd = [str(cli)] if cli.exists() else [sys.executable, "-m", "casadi_model"]
    rows = []
    with tempfile.TemporaryDirectory() as scratch:
        for study in sorted((ROOT / "studies").glob("*.yaml")):
            out = Path(scratch) / study.stem
            t = wall_time([*cmd, "run", str(study.relative_to(ROOT)), "--out", str(out)])
            rows.append(row(f"cli_run.{study.stem}", t, "s",
                            "fresh process, imports included"))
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
        return [row(f"{name}.missing_run", float("nan"), "-",
                    f"benchmarks/{name}.py defines no run() -> list[dict]; not collected")]
    rows = []
    for r in module.run():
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
    """Issue 9 (optimisation): each figure beside its reference and its goal, one table.

    ``cli_run.opt_*`` (end to end, goal <= 1 s), ``optimise.<case>`` (IPOPT's speed-up over
    SLSQP with finite differences on a numpy port, the exact-gradient SLSQP and CasADi
    sqpmethod beside it) and ``optimise.verification_grid.*`` (goal <= 1 s).
    """
    print("\noptimisation (issue 9: figure, reference and goal measured in this run)")
    for r in rows:
        b, v = r["benchmark"], r["value"]
        if b.startswith("cli_run.opt_"):
            note = f"end to end, fresh process; goal <= 1 s: {'met' if v <= 1.0 else 'NOT met'}"
        elif b.startswith("optimise."):
            note = r["note"]
        else:
            continue
        print(f"  {b:<58} {v:>9.4g} {r['unit']:<2} {note}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--no-cold", action="store_true", help="skip the fresh-clone cold timing")
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "benchmarks.csv")
    args = ap.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    rows = bench_make_warm()
    if not args.no_cold:
        rows += bench_make_cold()
    rows += bench_studies()
    for name in SUITES:
        rows += suite_rows(name)
    frame = pd.DataFrame(rows, columns=COLUMNS)
    write_csv_atomic(frame, args.out)
    for r in rows:
        print(f"{r['benchmark']:<60} {r['value']:>12.6g} {r['unit']:<6} {r['note']}")
    print_optimise_table(rows)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
