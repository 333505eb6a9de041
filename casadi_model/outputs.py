"""Output folders: which ones a run may replace, its scratch beside them, and stale scratch.

A run never deletes what it did not write. It replaces an existing ``--out`` folder only when
that folder is a *results folder*: one holding a ``summary.json`` whose top level is a mapping
with a string ``kind`` (every folder :meth:`casadi_model.results.StudyResult.save` writes has
one). Anything else is refused in one line unless the user says ``--force``; a folder that
holds the study file or its pump file is refused even then, and so is a ``--out`` that names an
existing file (it is never moved aside).

Scratch beside an output carries the writing process's id in its name: folders
``.tmp-<name>-<purpose>-<pid>-<random>``, files ``.tmp-<name>-<pid>-<random>``, and the earlier
folder during the swap ``.old-<name>-<pid>``. A process killed outright (SIGKILL, power loss)
leaves them behind; the next run beside the same output removes those whose process no longer
exists (:func:`remove_stale_scratch`), and puts a ``.old-`` folder back when its swap never
finished. Tables spooled in the temporary folder (``casadi-model-<table>-<pid>-<random>``) are
removed the same way (:func:`remove_stale_spools`).

Examples
--------
>>> import tempfile
>>> with tempfile.TemporaryDirectory() as d:
...     out = Path(d) / "out"
...     out.mkdir()
...     _ = (out / "mine.txt").write_text("a user's file")
...     try:
...         check_output(out)
...     except StudyError as exc:
...         print(exc.reason.split(";")[0])
holds files casadi-model did not write (no summary.json with a kind)
"""

from __future__ import annotations

import json
import os
import re
import shutil
import stat
import tempfile
from collections.abc import Iterable
from pathlib import Path

from .errors import StudyError

#: the largest summary.json read to decide whether a folder is a results folder (bytes)
MAX_SUMMARY_BYTES = 64 * 2**20


def scratch_prefix(target, purpose: str | None = None) -> str:
    """The name prefix of this process's scratch beside ``target`` (a folder with a
    ``purpose``, a file without).

    Parameters
    ----------
    target : str or os.PathLike
        The output folder or file.
    purpose : str, optional
        A lowercase word naming the scratch folder's use (``"run"``); none for a file's.

    Returns
    -------
    str
        ``.tmp-<name>-[<purpose>-]<pid>-``.

    Examples
    --------
    >>> scratch_prefix(Path("results/modal"), "run") == f".tmp-modal-run-{os.getpid()}-"
    True
    """
    middle = f"{purpose}-" if purpose else ""
    return f".tmp-{Path(target).name}-{middle}{os.getpid()}-"


def old_name(target) -> str:
    """The name the earlier folder takes while a new one is swapped in.

    Parameters
    ----------
    target : str or os.PathLike
        The output folder.

    Returns
    -------
    str
        ``.old-<name>-<pid>``.

    Examples
    --------
    >>> old_name(Path("results/modal")) == f".old-modal-{os.getpid()}"
    True
    """
    return f".old-{Path(target).name}-{os.getpid()}"


def _scratch_pattern(name: str) -> re.Pattern:
    """Scratch (and ``.old-``) names of any process beside an output called ``name``."""
    n = re.escape(name)
    return re.compile(
        rf"^(?:\.tmp-{n}-(?:[a-z]+-)?(?P<pid>\d+)-[A-Za-z0-9_]{{8}}|\.old-{n}-(?P<old>\d+))$"
    )


def spool_prefix(name: str) -> str:
    """The name prefix of a table this process spools into the temporary folder (a study
    computes its large tables there before it saves them: see
    :func:`casadi_model.results.spool_table`).

    Parameters
    ----------
    name : str
        The table's name.

    Returns
    -------
    str
        ``casadi-model-<name>-<pid>-``.

    Examples
    --------
    >>> spool_prefix("samples") == f"casadi-model-samples-{os.getpid()}-"
    True
    """
    return f"casadi-model-{name}-{os.getpid()}-"


_SPOOL = re.compile(r"^casadi-model-[A-Za-z0-9_]+-(?P<pid>\d+)-[A-Za-z0-9_]{8}$")


def remove_stale_spools(folder=None) -> list[str]:
    """Remove the spooled tables of dead processes from the temporary folder; their names.

    Parameters
    ----------
    folder : path-like, optional
        Where to look (default :func:`tempfile.gettempdir`).

    Returns
    -------
    list of str
        The names of the folders removed.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     (Path(d) / "casadi-model-samples-999999999-abcdefgh").mkdir()
    ...     remove_stale_spools(d)
    ['casadi-model-samples-999999999-abcdefgh']
    """
    folder = Path(folder if folder is not None else tempfile.gettempdir())
    done = []
    try:
        entries = sorted(folder.iterdir())
    except OSError:
        return done
    for entry in entries:
        m = _SPOOL.match(entry.name)
        if m and entry.is_dir() and not entry.is_symlink():
            if not process_exists(int(m.group("pid"))):
                shutil.rmtree(entry, ignore_errors=True)
                done.append(entry.name)
    return done


def process_exists(pid: int) -> bool:
    """True if a process with this id exists on this machine (or cannot be told apart).

    Parameters
    ----------
    pid : int
        A process id.

    Returns
    -------
    bool
        ``False`` only when the system says no such process exists.

    Examples
    --------
    >>> process_exists(os.getpid())
    True
    """
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, ValueError):
        return True  # someone else's process (or an id no process can have: keep it)
    return True


def remove_stale_scratch(target) -> list[str]:
    """Remove the scratch of dead processes beside ``target``; the names removed.

    Only names of the form this package gives its scratch, for this ``target``, whose process
    id no longer exists are touched. A ``.old-<name>-<pid>`` folder whose swap never finished
    (``target`` missing) is put back as ``target`` instead of being removed.

    Parameters
    ----------
    target : path-like
        The output folder (or file) whose neighbours are looked at.

    Returns
    -------
    list of str
        The entries removed or restored.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     (Path(d) / ".tmp-out-run-999999999-abcdefgh").mkdir()
    ...     (Path(d) / "keep").mkdir()
    ...     removed = remove_stale_scratch(Path(d) / "out")
    ...     removed, sorted(p.name for p in Path(d).iterdir())
    (['.tmp-out-run-999999999-abcdefgh'], ['keep'])
    """
    target = Path(target)
    pattern = _scratch_pattern(target.name)
    done = []
    try:
        entries = list(target.parent.iterdir())
    except OSError:
        return done
    for entry in sorted(entries):
        m = pattern.match(entry.name)
        if not m or process_exists(int(m.group("pid") or m.group("old"))):
            continue
        try:
            if m.group("old") and entry.is_dir() and not target.exists():
                os.replace(entry, target)  # a swap killed half-way: the earlier folder back
            elif entry.is_dir() and not entry.is_symlink():
                shutil.rmtree(entry)
            else:
                entry.unlink()
        except OSError:
            continue
        done.append(entry.name)
    return done


def is_results_folder(folder) -> bool:
    """True if ``folder`` is one this package wrote: a ``summary.json`` holding a mapping with
    a string ``kind``.

    Parameters
    ----------
    folder : str or os.PathLike
        The folder looked at.

    Returns
    -------
    bool
        ``False`` also for a missing, unreadable or oversized (> :data:`MAX_SUMMARY_BYTES`)
        ``summary.json``.

    Examples
    --------
    >>> is_results_folder(Path("results/baseline_modal")), is_results_folder(Path("studies"))
    (True, False)
    """
    summary = Path(folder) / "summary.json"
    try:
        if not summary.is_file() or summary.stat().st_size > MAX_SUMMARY_BYTES:
            return False
        data = json.loads(summary.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return isinstance(data, dict) and isinstance(data.get("kind"), str)


def file_type(path) -> str:
    """What an existing non-folder path is, in words (for messages).

    Parameters
    ----------
    path : str or os.PathLike
        An existing path.

    Returns
    -------
    str
        ``"a file"``, ``"a character device"``, ``"a named pipe"`` ... or ``"not a regular file"``.

    Examples
    --------
    >>> file_type(Path("/dev/null"))
    'a character device'
    """
    mode = Path(path).stat().st_mode
    for test, words in (
        (stat.S_ISREG, "a file"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISFIFO, "a named pipe"),
        (stat.S_ISSOCK, "a socket"),
        (stat.S_ISDIR, "a folder"),
    ):
        if test(mode):
            return words
    return "not a regular file"


def _refuse(out: Path, message: str) -> StudyError:
    return StudyError(out, "--out", "a results folder", None, message=message)


def _holds(folder: Path, paths: Iterable) -> Path | None:
    """The first of ``paths`` that lies inside ``folder`` (None if none does)."""
    root = folder.resolve()
    for p in paths:
        if p is not None and Path(p).resolve().is_relative_to(root):
            return Path(p)
    return None


def check_replaceable(out, protect: Iterable = (), force: bool = False) -> None:
    """Raise the one-line :class:`StudyError` unless ``out`` may be replaced by a new result.

    Parameters
    ----------
    out : path-like
        The results folder to be written (it need not exist).
    protect : iterable of path-like
        Files that must never be inside it (the study file, its pump file).
    force : bool
        Replace a folder that is not a results folder (never a protected one, never a file).

    Raises
    ------
    StudyError
        ``--out`` names a file, a folder holding a protected file, or (without ``force``) a
        folder that is not a results folder.
    """
    out = Path(out)
    if not out.exists() and not out.is_symlink():
        return
    if not out.is_dir():
        what = file_type(out) if out.exists() else "a broken symbolic link"
        raise _refuse(
            out,
            f"is {what}, not a results folder: refusing to replace it; "
            "remove it or choose another --out",
        )
    held = _holds(out, protect)
    if held is not None:
        raise _refuse(
            out,
            f"holds the study's own file {str(held)!r}: refusing to replace it (even with "
            "--force); give the results a folder of their own",
        )
    if force or is_results_folder(out) or not any(out.iterdir()):
        return
    raise _refuse(
        out,
        "holds files casadi-model did not write (no summary.json with a kind); "
        "refusing to replace it: choose another --out, or --force to replace it",
    )


def check_output(out, protect: Iterable = (), force: bool = False) -> None:
    """Before any work: ``out`` may be replaced, its parent can be written, and the stale
    scratch of dead runs beside it is removed.

    The parent folder is created if missing; writability is proven by creating (and
    removing) a scratch folder in it, so an unwritable ``--out`` fails before the compute.

    Parameters
    ----------
    out : path-like
        The results folder.
    protect : iterable of path-like
        Files that must never be inside ``out`` (see :func:`check_replaceable`).
    force : bool
        See :func:`check_replaceable`.

    Raises
    ------
    StudyError
        The output may not be replaced, or cannot be written.
    """
    out = Path(out)
    check_replaceable(out, protect, force)
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        probe = tempfile.mkdtemp(prefix=scratch_prefix(out, "probe"), dir=out.parent)
        os.rmdir(probe)
    except OSError as exc:
        raise StudyError(
            out,
            "--out",
            "a writable output folder",
            None,
            message=f"cannot write the output folder: {exc.strerror or exc}",
        ) from None
    remove_stale_scratch(out)
    remove_stale_spools()
