"""Command line of casadi-model: run, check, schema, report, golden and deps.

Exit status: 0 success; 2 bad input (study/pump file, non-physical pump, unwritable output);
3 a solver failed (the failed run is written to ``<out>.failed/``, the earlier results in
``<out>`` are kept). ``run`` with several studies runs them all, one line each, and exits
with the largest status of any. Errors are one line on stderr, never a traceback.

Examples
--------
>>> main(["check", "studies/baseline_modal.yaml"])  # doctest: +SKIP
studies/baseline_modal.yaml: ok (kind modal, 5 springs)
0
"""

from __future__ import annotations

import argparse
import json
import shutil
import signal
import sys
import threading
import traceback
from pathlib import Path

from .errors import CasadiModelError, SolverError, StudyError, one_line


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="casadi-model", description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    _add_run(sub)
    check = sub.add_parser("check", help="validate study files without running them")
    check.add_argument("studies", type=Path, nargs="+")
    check.add_argument(
        "--deep",
        action="store_true",
        help="also the checks that solve (whether the bounds let each constraint be met)",
    )
    schema = sub.add_parser("schema", help="print the JSON Schema of study (or pump) files")
    schema.add_argument("--pump", action="store_true", help="the pump-file schema instead")
    schema.add_argument("--out", type=Path, default=None, help="write to a file")
    _add_report(sub)
    _add_golden(sub)
    deps = sub.add_parser("deps", help="print make rules: each study's results on its pump file")
    deps.add_argument("studies", type=Path, nargs="+")
    deps.add_argument("--results", type=Path, default=Path("results"))
    return ap


def _add_run(sub) -> None:
    """The ``run`` command and its options."""
    run = sub.add_parser("run", help="run studies, each into its results folder")
    run.add_argument("studies", type=Path, nargs="+", metavar="study")
    run.add_argument(
        "--out",
        type=Path,
        default=None,
        help="output folder, with one study only (default results/<study stem>/)",
    )
    run.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="Dask scheduler (tcp://HOST:8786) for batch kinds (tolerance)",
    )
    run.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="local worker processes for batch kinds (tolerance)",
    )
    run.add_argument(
        "--jobs",
        "-j",
        type=int,
        default=1,
        metavar="N",
        help="run the studies in N processes, each taking the next study when "
        "free (default 1: one after another)",
    )
    run.add_argument(
        "--budget",
        type=float,
        default=None,
        metavar="SECONDS",
        help="the time a study may take (default 300 s; its memory: half this machine's); "
        "a study estimated above it is refused before it starts",
    )
    run.add_argument(
        "--force",
        action="store_true",
        help="replace an existing --out folder even if casadi-model did not write it (never "
        "one holding the study file, never a file)",
    )
    run.add_argument(
        "--adopt",
        action="store_true",
        help="keep every earlier results file that agrees with the new one within "
        "the golden tolerances (what make uses; see casadi_model.golden)",
    )


def _add_report(sub) -> None:
    """The ``report`` command and its options."""
    report = sub.add_parser("report", help="build results/report.md, report.html and metadata.json")
    report.add_argument(
        "--results",
        type=Path,
        default=Path("results"),
        help="results folder to read and write (default results/)",
    )
    report.add_argument(
        "--studies",
        type=Path,
        default=None,
        help="study files folder (default <results>/../studies)",
    )
    report.add_argument(
        "--html",
        action="store_true",
        help="only the HTML report: results/report.html and every results/<study>/index.html",
    )
    report.add_argument(
        "--studies-for",
        metavar="ARTEFACT",
        default=None,
        help="only print the studies whose reproduces: names figN / tableN (exit 1 if none)",
    )


def _add_golden(sub) -> None:
    """The ``golden`` command: ``adopt`` and ``compare``."""
    golden = sub.add_parser("golden", help="compare with or adopt into the golden record")
    gsub = golden.add_subparsers(dest="golden_command", required=True)
    adopt = gsub.add_parser("adopt", help="replace TARGET by NEW, keeping files that agree")
    adopt.add_argument("new", type=Path)
    adopt.add_argument("target", type=Path)
    adopt.add_argument("--force", action="store_true", help="take every file from NEW")
    compare = gsub.add_parser("compare", help="list the differences of NEW against RECORD")
    compare.add_argument("new", type=Path)
    compare.add_argument("record", type=Path)


def failed_folder(out: Path) -> Path:
    """Where a failed run of ``out`` goes: ``<out>.failed`` beside it.

    Examples
    --------
    >>> failed_folder(Path("results/opt_sag")).as_posix()
    'results/opt_sag.failed'
    """
    return out.with_name(out.name + ".failed")


def save_result(result, out: Path, adopt: bool = False, force: bool = False) -> Path:
    """Write a StudyResult atomically; a failed one (exit 3) to ``<out>.failed`` instead.

    A successful run removes a stale ``<out>.failed`` (only if it is a results folder). With
    ``adopt`` the files that agree with the earlier ``out`` within the golden tolerances are
    kept as they were.

    Parameters
    ----------
    result : StudyResult
    out : Path
        The results folder.
    adopt : bool
        Keep agreeing files (:func:`casadi_model.golden.adopt`).
    force : bool
        Replace ``out`` even if it is not a results folder (``--force``).

    Returns
    -------
    Path
        The folder written.
    """
    from .outputs import is_results_folder
    from .results import atomic_directory, scratch_directory

    target = failed_folder(out) if result.exit_status else out
    if adopt and not result.exit_status:
        from .golden import adopt as adopt_folder

        scratch = scratch_directory(out, "run")
        try:
            result.save(scratch)
            adopt_folder(scratch, out)
        finally:
            shutil.rmtree(scratch, ignore_errors=True)
    else:
        with atomic_directory(target, force=force and not result.exit_status) as tmp:
            result.save(tmp)
    if not result.exit_status and is_results_folder(failed_folder(out)):
        shutil.rmtree(failed_folder(out))
    return target


def failed_result(study, exc: SolverError):
    """The folder of a run whose solver failed before the kind could build a result: the
    summary (``success: false``, ``status``, the one-line ``error``) and the solver's log.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> r = failed_result(SimpleNamespace(name="s", kind="transient", title="t"),
    ...                   SolverError("CVODES failed", status="CV_TOO_MUCH_ACC", log="..."))
    >>> r.exit_status, r.summary["status"], sorted(r.texts)
    (3, 'CV_TOO_MUCH_ACC', ['solver.log'])
    """
    from .results import StudyResult

    summary = {
        "study": study.name,
        "kind": study.kind,
        "title": study.title,
        "success": False,
        "status": exc.status or "failed",
        "error": one_line(str(exc)),
    }
    texts = {"solver.log": exc.log + "\n"} if exc.log else {}
    return StudyResult(summary=summary, texts=texts, exit_status=3)


def run_one(
    study_path: Path,
    out: Path | None,
    adopt: bool = False,
    execution: dict | None = None,
    force: bool = False,
) -> int:
    """Run one study into ``out`` (default ``results/<stem>``); print one line; its status.

    ``execution`` (``{"scheduler": ..., "workers": ..., "budget": ...}`` from the command
    line): scheduler and workers apply to the kinds that run in batches (a note says they are
    ignored by the others), the budget (seconds) to every kind. Before
    any work the output is checked (:func:`casadi_model.outputs.check_output`: replaceable,
    writable, stale scratch of dead runs removed).
    """
    from .loader import load_study
    from .outputs import check_output
    from .studies import kind_schema, run_study

    study = load_study(study_path)
    execution = execution or {}
    batch = "execution" in kind_schema(study.kind)[0]
    if batch and any(execution.get(k) is not None for k in ("scheduler", "workers")):
        from .engine import with_execution

        study = with_execution(study, execution.get("scheduler"), execution.get("workers"))
    for option in ("workers", "scheduler"):
        if execution.get(option) is not None and not batch:
            say(
                f"casadi-model: {study_path}: --{option}: note: kind {study.kind} does not "
                "run in batches (only tolerance does): ignored"
            )
    if execution.get("budget") is not None:
        from .workload import with_budget

        study = with_budget(study, execution["budget"])
    out = out if out is not None else Path("results") / study.name
    check_output(out, protect=(study_path, pump_file_of(study_path)), force=force)
    try:
        result = run_study(study)
    except SolverError as exc:  # the failed run goes beside the results, as optimise's does
        result = failed_result(study, exc)
    written = save_result(result, out, adopt, force)
    if result.exit_status:
        status = result.summary.get("optimum", {}).get("status") or result.summary.get(
            "status", "failed"
        )
        kept = f"; earlier results in {out} kept" if out.is_dir() else ""
        say(f"{study_path}: solver failed ({status}); failed run and log in {written}{kept}")
    else:
        say(f"{study_path}: wrote {out}", sys.stdout)
    for warning in result.warnings:
        say(f"casadi-model: {study_path}: {one_line(warning)}")
    return result.exit_status


def cmd_run(
    paths: list[Path],
    out: Path | None,
    adopt: bool = False,
    execution: dict | None = None,
    jobs: int = 1,
    force: bool = False,
) -> int:
    """Run every study (a failure in one does not stop the others); the largest status.

    With ``jobs`` > 1 the studies run in that many processes (:func:`run_in_processes`)."""
    if out is not None and len(paths) > 1:
        raise StudyError(
            None,
            "--out",
            "one study with --out",
            None,
            message=f"--out takes one study, got {len(paths)}: each of several "
            "studies goes to results/<study stem>/",
        )
    if jobs > 1 and len(paths) > 1:
        return run_in_processes(paths, adopt, execution, jobs)
    worst = 0
    for path in paths:
        worst = max(
            worst,
            run_guarded(path, out, adopt, execution, raise_internal=len(paths) == 1, force=force),
        )
    return worst


def say(line: str, stream=None) -> None:
    """Write one line in one ``write`` (stderr by default): the lines of studies run in
    parallel workers never interleave mid-line (``print`` writes the text and its newline
    apart, and stderr writes through)."""
    stream = sys.stderr if stream is None else stream
    stream.write(line + "\n")
    stream.flush()


def run_guarded(
    path: Path,
    out: Path | None,
    adopt: bool = False,
    execution: dict | None = None,
    raise_internal: bool = False,
    force: bool = False,
) -> int:
    """:func:`run_one`, its errors a one-line message and their exit status (an internal error
    a traceback and 1, unless ``raise_internal``), so that one study cannot stop a batch."""
    try:
        return run_one(path, out, adopt, execution, force)
    except CasadiModelError as exc:
        say(f"casadi-model: {one_line(str(exc))}")
        return exc.exit_status
    except Exception:
        if raise_internal:
            raise
        traceback.print_exc()
        say(f"casadi-model: {path}: internal error (traceback above)")
        return 1
    finally:
        sys.stdout.flush()
        sys.stderr.flush()


def previous_output_bytes(study_path: Path) -> int:
    """Bytes in ``results/<stem>/`` from an earlier run (0 if none): the cost estimate by
    which :func:`run_in_processes` orders a batch.

    Examples
    --------
    >>> previous_output_bytes(Path("studies/no_such_study.yaml"))
    0
    """
    folder = Path("results") / Path(study_path).stem
    if not folder.is_dir():
        return 0
    return sum(f.stat().st_size for f in folder.iterdir() if f.is_file())


def run_in_processes(paths: list[Path], adopt: bool, execution: dict | None, jobs: int) -> int:
    """Run a batch in ``jobs`` forked worker processes, each taking the next study when it is
    free, the studies that wrote most last time first (so that a long one does not start
    last while the other workers are idle); the largest status. The parent imports what every study uses first, so the
    workers inherit it instead of each importing it again (where ``fork`` is unavailable
    the studies run one after another in this process)."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    if "fork" not in multiprocessing.get_all_start_methods():
        return max(run_guarded(p, None, adopt, execution) for p in paths)
    import matplotlib.figure  # noqa: F401  (inherited by the workers)
    import pandas  # noqa: F401

    from . import loader, results  # noqa: F401

    context = multiprocessing.get_context("fork")
    ordered = sorted(paths, key=previous_output_bytes, reverse=True)
    pool = ProcessPoolExecutor(max_workers=min(jobs, len(paths)), mp_context=context)
    try:
        futures = [pool.submit(run_guarded, p, None, adopt, execution) for p in ordered]
        return max(f.result() for f in futures)
    except BaseException:  # interrupted or terminated: stop the workers (each cleans up)
        stop_workers(pool)
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def stop_workers(pool) -> None:
    """Cancel the queued studies of a process pool and send SIGTERM to its workers, which
    remove their scratch and exit (:func:`main` handles SIGTERM like SIGINT)."""
    pool.shutdown(wait=False, cancel_futures=True)
    for process in list(getattr(pool, "_processes", {}).values()):  # no public handle
        if process.is_alive():
            process.terminate()


def cmd_check(paths, deep: bool = False) -> int:
    """Validate study files (and the pumps they name) without running them; ``deep`` adds
    the checks that solve (:func:`~casadi_model.studies.check_study`)."""
    from .loader import load_study
    from .studies import check_study, spring_warnings

    for path in paths:
        study = load_study(path)
        detail = check_study(study, deep)
        extra = f"; {detail}" if isinstance(detail, str) and detail else ""
        print(f"{path}: ok (kind {study.kind}, {len(study.pump.springs)} springs{extra})")
        for warning in spring_warnings(study):
            print(f"casadi-model: {path}: {warning}", file=sys.stderr)
    return 0


def cmd_schema(pump: bool, out: Path | None) -> int:
    """Print (or write) the JSON Schema of study files, or of pump files."""
    from .results import atomic_write_text
    from .schema import pump_file_schema
    from .studies import study_file_schema

    text = json.dumps(pump_file_schema() if pump else study_file_schema(), indent=2) + "\n"
    if out is None:
        sys.stdout.write(text)
    else:
        atomic_write_text(out, text)
    return 0


def cmd_report(
    results: Path, studies: Path | None, artefact: str | None, html_only: bool = False
) -> int:
    """Write the report (Markdown and HTML) and metadata, only the HTML (``--html``), or
    (``--studies-for``) name the studies of an artefact."""
    from .report import studies_for, write_report
    from .report.html import write_html

    if artefact is not None:
        names = studies_for(artefact, studies if studies is not None else Path("studies"))
        print(" ".join(names))
        return 0 if names else 1
    page = Path(results) / "report.html"
    before = page.read_text(encoding="utf-8") if page.is_file() else None
    written = write_html(results, studies) if html_only else write_report(results, studies)
    keep_agreeing_page(page, before)
    for path in written:
        print(f"wrote {path}")
    return 0


def keep_agreeing_page(page: Path, before: str | None) -> None:
    """Put the earlier ``report.html`` back when the rebuilt one agrees with it by its data
    (:func:`casadi_model.golden.compare_html`): figure data computed again on another CPU
    differs in its last digits, and the committed page should not churn."""
    if before is None or not page.is_file():
        return
    from .golden import DIRECT, compare_html
    from .results import atomic_write_text

    if not compare_html(page.read_text(encoding="utf-8"), before, DIRECT, page.name):
        atomic_write_text(page, before)


def cmd_golden(args) -> int:
    """``golden adopt NEW TARGET [--force]`` or ``golden compare NEW RECORD``."""
    from .golden import adopt, compare_folders

    if args.golden_command == "adopt":
        changed = adopt(args.new, args.target, args.force)
        what = ", ".join(changed) if changed else "nothing (agrees with the record)"
        print(f"{args.target}: updated {what}")
        return 0
    diffs = [d for ds in compare_folders(args.new, args.record).values() for d in ds]
    for d in diffs:
        print(d)
    return 1 if diffs else 0


def pump_file_of(study_path: Path) -> Path | None:
    """The pump file a study file names in ``pump:`` (None for an inline pump or bad file).

    Parameters
    ----------
    study_path : Path

    Examples
    --------
    >>> pump_file_of(Path("studies/baseline_modal.yaml")).as_posix()
    'studies/pumps/baseline.yaml'
    """
    from .loader import read_yaml

    try:
        data = read_yaml(study_path)
    except StudyError:
        return None
    pump = data.get("pump") if isinstance(data, dict) else None
    if not isinstance(pump, str):
        return None
    return Path(study_path).parent / pump


def pressure_curve_of(pump_path) -> Path | None:
    """The cylinder-pressure CSV a pump file names (``excitation.gas.pressure``), if any.

    Examples
    --------
    >>> pressure_curve_of(Path("studies/pumps/gas_baseline.yaml")).as_posix()
    'studies/pumps/gas/r600a_lbp.csv'
    """
    from .loader import read_yaml

    try:
        data = read_yaml(pump_path)
    except StudyError:
        return None
    gas = ((data.get("excitation") or {}) if isinstance(data, dict) else {}).get("gas")
    if not isinstance(gas, dict) or not isinstance(gas.get("pressure"), str):
        return None
    return Path(pump_path).parent / gas["pressure"]


def cmd_deps(paths, results: Path) -> int:
    """Print one make rule per study: ``results/<stem>/summary.json: <its pump file>`` (and
    the pressure curve the pump file names)."""
    for path in paths:
        pump = pump_file_of(path)
        if pump is not None:
            target = (results / path.stem / "summary.json").as_posix()
            curve = pressure_curve_of(pump)
            extra = f" {curve.as_posix()}" if curve is not None else ""
            print(f"{target}: {pump.as_posix()}{extra}")
    return 0


def dispatch(args) -> int:
    """Run the parsed command."""
    if args.command == "run":
        if args.workers is not None and args.workers < 1:
            raise StudyError(None, "--workers", "a number of worker processes >= 1", args.workers)
        if args.budget is not None and not args.budget > 0:
            raise StudyError(None, "--budget", "a time budget > 0 in seconds", args.budget)
        if args.jobs < 1:
            raise StudyError(None, "--jobs", "a number of processes >= 1", args.jobs)
        return cmd_run(
            args.studies,
            args.out,
            args.adopt,
            {"scheduler": args.scheduler, "workers": args.workers, "budget": args.budget},
            args.jobs,
            args.force,
        )
    if args.command == "check":
        return cmd_check(args.studies, args.deep)
    if args.command == "report":
        return cmd_report(args.results, args.studies, args.studies_for, args.html)
    if args.command == "golden":
        return cmd_golden(args)
    if args.command == "deps":
        return cmd_deps(args.studies, args.results)
    return cmd_schema(args.pump, args.out)


def main(argv=None) -> int:
    """Entry point of the ``casadi-model`` console script.

    The command line is the one place that chooses a matplotlib backend: the non-interactive
    Agg (figures go to files), set through ``MPLBACKEND`` before matplotlib is imported, unless
    the user set one. The package itself never selects a backend.
    """
    import os

    os.environ.setdefault("MPLBACKEND", "Agg")
    args = _parser().parse_args(argv)
    main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _terminated) if main_thread else None
    try:
        return dispatch(args)
    except CasadiModelError as exc:
        print(f"casadi-model: {one_line(str(exc))}", file=sys.stderr)
        return exc.exit_status
    except KeyboardInterrupt as exc:  # SIGINT, or SIGTERM (Terminated)
        if main_thread:  # a second signal (some libraries re-raise the one they caught) must
            previous = signal.SIG_IGN  # not turn this clean exit into a kill
            signal.signal(signal.SIGINT, signal.SIG_IGN)
        if isinstance(exc, Terminated):
            say("casadi-model: terminated (SIGTERM); earlier results left untouched")
            return 128 + signal.SIGTERM
        say("casadi-model: interrupted; earlier results left untouched")
        return 130
    finally:
        if main_thread:
            signal.signal(signal.SIGTERM, previous)


class Terminated(KeyboardInterrupt):
    """SIGTERM arrived (``kill``, ``timeout``): unwinds like Ctrl-C, so that every scratch
    folder is removed on the way out, and ends in exit status 143."""


def _terminated(signum, frame):
    raise Terminated()


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
