"""Command line of casadi-model: run, check, schema and report.

Exit status: 0 success; 2 bad input (study/pump file, non-physical pump, unwritable output);
3 a solver failed (its results folder is still written, with ``success: false`` and the log).
Errors are one line on stderr, never a traceback.

Examples
--------
>>> main(["check", "studies/baseline_modal.yaml"])  # doctest: +SKIP
studies/baseline_modal.yaml: ok (kind modal, 5 springs)
0
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .errors import CasadiModelError


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="casadi-model", description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a study into its results folder")
    run.add_argument("study", type=Path)
    run.add_argument("--out", type=Path, default=None,
                     help="output folder (default results/<study file stem>/)")
    check = sub.add_parser("check", help="validate study files without running them")
    check.add_argument("studies", type=Path, nargs="+")
    schema = sub.add_parser("schema", help="print the JSON Schema of study (or pump) files")
    schema.add_argument("--pump", action="store_true", help="the pump-file schema instead")
    schema.add_argument("--out", type=Path, default=None, help="write to a file")
    report = sub.add_parser("report", help="build results/report.md and results/metadata.json")
    report.add_argument("--results", type=Path, default=Path("results"),
                        help="results folder to read and write (default results/)")
    report.add_argument("--studies", type=Path, default=None,
                        help="study files folder (default <results>/../studies)")
    return ap


def cmd_run(study_path: Path, out: Path | None) -> int:
    """Run one study into ``out`` (default ``results/<stem>``) atomically; its exit status."""
    from .loader import load_study
    from .results import atomic_directory
    from .studies import run_study

    study = load_study(study_path)
    out = out if out is not None else Path("results") / study.name
    result = run_study(study)
    with atomic_directory(out) as tmp:
        result.save(tmp)
    if result.exit_status:
        status = result.summary.get("optimum", {}).get("status", "failed")
        print(f"{study_path}: solver failed ({status}); results and log in {out}",
              file=sys.stderr)
    else:
        print(f"{study_path}: wrote {out}")
    return result.exit_status


def cmd_check(paths) -> int:
    """Validate study files (and the pumps they name) without running them."""
    from .loader import load_study
    from .studies import check_study

    for path in paths:
        study = load_study(path)
        check_study(study)
        print(f"{path}: ok (kind {study.kind}, {len(study.pump.springs)} springs)")
    return 0


def cmd_schema(pump: bool, out: Path | None) -> int:
    """Print (or write) the JSON Schema of study files, or of pump files."""
    from .schema import pump_file_schema
    from .studies import study_file_schema

    text = json.dumps(pump_file_schema() if pump else study_file_schema(), indent=2) + "\n"
    if out is None:
        sys.stdout.write(text)
    else:
        out.write_text(text, encoding="utf-8")
    return 0


def main(argv=None) -> int:
    """Entry point of the ``casadi-model`` console script."""
    args = _parser().parse_args(argv)
    try:
        if args.command == "run":
            return cmd_run(args.study, args.out)
        if args.command == "check":
            return cmd_check(args.studies)
        if args.command == "report":
            from .report import write_report

            for path in write_report(args.results, args.studies):
                print(f"wrote {path}")
            return 0
        return cmd_schema(args.pump, args.out)
    except CasadiModelError as exc:
        print(f"casadi-model: {exc}", file=sys.stderr)
        return exc.exit_status
    except KeyboardInterrupt:
        print("casadi-model: interrupted; earlier results left untouched", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
