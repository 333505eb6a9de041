"""The golden record: compare a regenerated results folder with the committed one.

The committed ``results/<study>/`` folders are the golden record. A regenerated folder
*agrees* with it when

* both hold the same file names;
* every CSV has the same columns and rows, text columns equal and numeric columns within
  tolerance;
* every number of ``summary.json`` is within tolerance (timing fields excluded), and every
  other JSON value is equal;
* ``*.log`` files are equal once lines that mention a time are dropped (IPOPT prints its
  wall-clock times); ``*.md`` notes are equal once durations in milliseconds (``7.7 ms``) are
  masked; HTML pages (``report.html``) are compared by their data: each figure's JSON
  within tolerance, the text beside them equal (:func:`compare_html`); every other file
  (figures) is byte-identical.

Tolerances: ``|new - old| <= rtol * max(|old|, 1e-6 * scale)`` where ``scale`` is the largest
magnitude of the CSV column or JSON list the number belongs to (so round-off around a
structural zero is not a difference), with ``rtol`` = :data:`TIGHT_RTOL` (1e-7) for direct
computations and :data:`LOOSE_RTOL` (1e-4) for studies whose numbers come out of an optimiser
(kinds in :data:`OPTIMISER_KINDS`). Optimality residuals and multipliers
(:data:`RESIDUAL_KEY`), which are round-off sized by construction, are compared with the
absolute tolerance :data:`RESIDUAL_ATOL`.

``make reproduce`` (``casadi-model run --adopt``) writes each study into a scratch folder and
then calls :func:`adopt` (also ``casadi-model golden adopt NEW TARGET``): files
that agree with the record are kept as they are, so a rerun with no code change leaves
``git status`` clean even though timing fields change; ``make golden`` adopts everything.

Examples
--------
>>> compare_json({"a": [1.0, 2.0], "solve_time_s": 0.1}, {"a": [1.0, 2.0 + 1e-9],
...               "solve_time_s": 9.0}, "summary.json", TIGHT_RTOL)
[]
>>> [str(d) for d in compare_json({"a": [1.0, 2.1]}, {"a": [1.0, 2.0]}, "summary.json", 1e-7)]
['summary.json: a[1]: new 2.1, record 2, difference 0.1 (rel 0.05 > rtol 1e-07)']
"""

from __future__ import annotations

import json
import math
import re
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .lazy import lazy_module
from .results import VIEW_FILES, atomic_directory

pd = lazy_module("pandas")

TIGHT_RTOL = 1e-7
LOOSE_RTOL = 1e-4
RESIDUAL_ATOL = 1e-6
SCALE_FLOOR = 1e-6
OPTIMISER_KINDS = frozenset({"optimise", "calibrate", "pareto", "solution_space"})
#: summary keys that are wall-clock measurements, never compared
TIMING_KEY = re.compile(r"(^|_)(time|elapsed|wall|duration|timing)(_s)?$|_time_s$|_seconds$")
#: summary keys that are optimality residuals or multipliers (absolute tolerance)
RESIDUAL_KEY = re.compile(r"residual|kkt|multiplier|gradient|inf_pr|inf_du")
_LOG_TIME_LINE = re.compile(r"time|seconds|sec\b|\bwall\b", re.IGNORECASE)
_DURATION_MS = re.compile(r"\b\d+(?:\.\d+)?(?:e[-+]?\d+)?\s*(?:ms|µs|us)\b")


@dataclass(frozen=True)
class Difference:
    """One disagreement: which file, where in it, and by how much."""

    file: str
    where: str
    detail: str

    def __str__(self) -> str:
        return f"{self.file}: {self.where}: {self.detail}"


def rtol_for(kind: str | None) -> float:
    """The relative tolerance of a study kind.

    Examples
    --------
    >>> rtol_for("modal"), rtol_for("optimise")
    (1e-07, 0.0001)
    """
    return LOOSE_RTOL if kind in OPTIMISER_KINDS else TIGHT_RTOL


def is_timing_key(key: str) -> bool:
    """True for keys that hold wall-clock times (excluded from comparisons).

    Examples
    --------
    >>> [is_timing_key(k) for k in ("solve_time_s", "build_time_s", "t_end_s", "omega_rad_s")]
    [True, True, False, False]
    """
    return bool(TIMING_KEY.search(str(key)))


def numbers_agree(new: float, old: float, rtol: float, scale: float = 0.0) -> bool:
    """``|new - old| <= rtol * max(|old|, SCALE_FLOOR * scale)``; NaN equals NaN.

    Examples
    --------
    >>> numbers_agree(1.0 + 1e-9, 1.0, 1e-7), numbers_agree(1e-20, 0.0, 1e-7, scale=1.0)
    (True, True)
    >>> numbers_agree(1.1, 1.0, 1e-7)
    False
    """
    if math.isnan(new) or math.isnan(old):
        return math.isnan(new) and math.isnan(old)
    if math.isinf(new) or math.isinf(old):
        return new == old
    return abs(new - old) <= rtol * max(abs(old), SCALE_FLOOR * abs(scale))


def _describe(new: float, old: float, rtol: float) -> str:
    diff = abs(new - old)
    rel = diff / abs(old) if old else math.inf
    return (
        f"new {new:.10g}, record {old:.10g}, difference {diff:.3g} "
        f"(rel {rel:.3g} > rtol {rtol:.3g})"
    )


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _scale(values) -> float:
    finite = [abs(v) for v in values if _is_number(v) and math.isfinite(v)]
    return max(finite, default=0.0)


def compare_json(
    new, old, file: str, rtol: float, path: str = "", scale: float = 0.0, residual: bool = False
) -> list[Difference]:
    """Differences between two parsed JSON documents (timing keys skipped).

    Parameters
    ----------
    new, old : object
        Regenerated and recorded values.
    file : str
        File name used in the messages.
    rtol : float
        Relative tolerance of numbers.
    path : str
        Key path of ``new`` inside the document.
    scale : float
        Magnitude of the list the numbers belong to (see module docstring).
    residual : bool
        Compare numbers with the absolute tolerance :data:`RESIDUAL_ATOL`.

    Returns
    -------
    list of Difference
    """
    where = path or "(document)"
    if _is_number(new) and _is_number(old):
        if residual:
            ok = abs(new - old) <= RESIDUAL_ATOL or (math.isnan(new) and math.isnan(old))
            detail = (
                f"new {new:.6g}, record {old:.6g}, difference {abs(new - old):.3g} "
                f"> atol {RESIDUAL_ATOL:g}"
            )
        else:
            ok = numbers_agree(float(new), float(old), rtol, scale)
            detail = _describe(float(new), float(old), rtol)
        return [] if ok else [Difference(file, where, detail)]
    if isinstance(new, dict) and isinstance(old, dict):
        out = []
        if set(new) != set(old):
            only_new = sorted(set(new) - set(old))
            only_old = sorted(set(old) - set(new))
            out.append(
                Difference(file, where, f"keys differ: new only {only_new}, record only {only_old}")
            )
        for key in new:
            if key in old and not is_timing_key(key):
                sub = f"{path}.{key}" if path else str(key)
                out += compare_json(
                    new[key],
                    old[key],
                    file,
                    rtol,
                    sub,
                    0.0,
                    residual or bool(RESIDUAL_KEY.search(str(key))),
                )
        return out
    if isinstance(new, list) and isinstance(old, list):
        if len(new) != len(old):
            return [Difference(file, where, f"length {len(new)} vs record {len(old)}")]
        flat = _scale(old)
        out = []
        for i, (a, b) in enumerate(zip(new, old)):
            out += compare_json(a, b, file, rtol, f"{where}[{i}]", max(flat, scale), residual)
        return out
    if new != old:
        return [Difference(file, where, f"new {new!r}, record {old!r}")]
    return []


def _as_numbers(column: pd.Series) -> np.ndarray | None:
    """A CSV column as floats (blank cells NaN), or None if it holds text or booleans.

    Examples
    --------
    >>> _as_numbers(pd.Series(["", "0.5", "inf"])).tolist(), _as_numbers(pd.Series(["x", "1"]))
    ([nan, 0.5, inf], None)
    """
    if pd.api.types.is_bool_dtype(column):
        return None
    if pd.api.types.is_numeric_dtype(column):
        return column.to_numpy(dtype=float)
    text = column.astype(str).str.strip()
    values = pd.to_numeric(text.where(text != "", "nan"), errors="coerce")
    if values.isna().sum() != ((text == "") | text.str.lower().eq("nan")).sum():
        return None
    return values.to_numpy(dtype=float)


def compare_csv(
    new_path: Path, old_path: Path, rtol: float, name: str | None = None, limit: int = 5
) -> list[Difference]:
    """Differences between two CSV files: columns, row count, then cell by cell.

    Numeric columns are compared within ``rtol`` (see module docstring), other columns
    exactly. At most ``limit`` differences are listed per column.
    """
    name = name or new_path.name
    new = pd.read_csv(new_path, keep_default_na=False, na_values=["nan", "NaN"])
    old = pd.read_csv(old_path, keep_default_na=False, na_values=["nan", "NaN"])
    return compare_frames(new, old, rtol, name, limit)


def compare_parquet(
    new_path: Path, old_path: Path, rtol: float, name: str | None = None, limit: int = 5
) -> list[Difference]:
    """Differences between two Parquet tables, compared as :func:`compare_frames` does
    (numbers within ``rtol``: the bytes of a Parquet file are not a stable record)."""
    return compare_frames(
        pd.read_parquet(new_path), pd.read_parquet(old_path), rtol, name or new_path.name, limit
    )


def compare_frames(
    new: pd.DataFrame, old: pd.DataFrame, rtol: float, name: str, limit: int = 5
) -> list[Difference]:
    """Differences between two tables: columns, row count, then cell by cell (numeric
    columns within ``rtol``, others exactly; at most ``limit`` listed per column)."""
    if list(new.columns) != list(old.columns):
        return [Difference(name, "columns", f"new {list(new.columns)}, record {list(old.columns)}")]
    if len(new) != len(old):
        return [Difference(name, "rows", f"new {len(new)} rows, record {len(old)} rows")]
    out = []
    for col in new.columns:
        a, b = new[col], old[col]
        av, bv = _as_numbers(a), _as_numbers(b)
        if av is not None and bv is not None:
            finite = np.abs(bv[np.isfinite(bv)])
            scale = float(finite.max()) if finite.size else 0.0
            both_nan = np.isnan(av) & np.isnan(bv)
            with np.errstate(invalid="ignore"):
                ok = (
                    both_nan
                    | (av == bv)
                    | (np.abs(av - bv) <= rtol * np.maximum(np.abs(bv), SCALE_FLOOR * scale))
                )
            bad = np.flatnonzero(~ok)
            for row in bad[:limit]:
                out.append(
                    Difference(
                        name,
                        f"column {col}, row {row}",
                        _describe(float(av[row]), float(bv[row]), rtol),
                    )
                )
        else:
            bad = np.flatnonzero(a.astype(str).to_numpy() != b.astype(str).to_numpy())
            for row in bad[:limit]:
                out.append(
                    Difference(
                        name,
                        f"column {col}, row {row}",
                        f"new {a.iloc[row]!r}, record {b.iloc[row]!r}",
                    )
                )
        if len(bad) > limit:
            out.append(Difference(name, f"column {col}", f"... {len(bad) - limit} more rows"))
    return out


def mask_durations(text: str) -> str:
    """Replace wall-clock durations in milliseconds by ``<ms>`` (they differ on every run).

    Examples
    --------
    >>> mask_durations("Solve_Succeeded, 7.7 ms; build 23.3 ms; window 0.5 s")
    'Solve_Succeeded, <ms>; build <ms>; window 0.5 s'
    """
    return _DURATION_MS.sub("<ms>", text)


def _log_lines(path: Path) -> list[str]:
    text = path.read_text(encoding="utf-8", errors="replace")
    return [line for line in text.splitlines() if not _LOG_TIME_LINE.search(line)]


#: the precision figure data is written to in an HTML page (7 significant digits)
HTML_RTOL = 1e-6


def compare_html(new: str, old: str, rtol: float, name: str) -> list[Difference]:
    """Differences between two HTML reports (``report.html``, a study's page) by their data:
    the same figures (study and name, in order), each figure's JSON within tolerance (at
    least :data:`HTML_RTOL`, the precision it is written to), and the same text once the
    figures, the embedded plotly.js and durations in milliseconds are set aside.

    Examples
    --------
    >>> page = ('<p>x</p><script type="application/json" id="spec-0" data-study="s" '
    ...         'data-name="f">{"data":[{"y":[1.0,2.0]}]}</script>')
    >>> compare_html(page, page.replace("2.0", "2.0000001"), TIGHT_RTOL, "report.html")
    []
    >>> [str(d) for d in compare_html(page, page.replace("2.0", "2.5"), TIGHT_RTOL, "r.html")]
    ['r.html: s/f.data[0].y[1]: new 2.0, record 2.5 (rtol 1e-06)']
    """
    from .report.html import page_text, read_figures

    new_figs, old_figs = read_figures(new), read_figures(old)
    if list(new_figs) != list(old_figs):
        only_new = ["/".join(k) for k in new_figs if k not in old_figs]
        only_old = ["/".join(k) for k in old_figs if k not in new_figs]
        detail = f"figures differ: new only {only_new}, record only {only_old}"
        return [Difference(name, "(figures)", detail if only_new or only_old else "order differs")]
    out = []
    for key, spec in new_figs.items():
        out += _compare_spec(spec, old_figs[key], name, max(rtol, HTML_RTOL), "/".join(key))
    if mask_durations(page_text(new)) != mask_durations(page_text(old)):
        out.append(Difference(name, "(text)", "text differs (beyond figures and durations in ms)"))
    return out


def _as_array(values) -> np.ndarray | None:
    """A list of numbers (``None`` as nan, nested lists as rows) as floats, or None."""
    try:
        return np.array(values, dtype=float)
    except (TypeError, ValueError):
        return None


def _compare_spec(new, old, file: str, rtol: float, path: str) -> list[Difference]:
    """:func:`compare_json` for a figure spec, with its long lists of numbers (``None`` a
    gap) compared at once: same gaps, numbers within tolerance on the list's scale."""
    if isinstance(new, dict) and isinstance(old, dict) and set(new) == set(old):
        out = []
        for key in new:
            if not is_timing_key(key):
                out += _compare_spec(new[key], old[key], file, rtol, f"{path}.{key}")
        return out
    if isinstance(new, list) and isinstance(old, list) and len(new) == len(old):
        a, b = (_as_array(new), _as_array(old)) if new else (None, None)
        if a is not None and b is not None and a.shape == b.shape:
            gaps = np.isnan(a) != np.isnan(b)
            scale = float(np.nanmax(np.abs(b))) if np.isfinite(b).any() else 0.0
            tol = rtol * np.maximum(np.abs(b), SCALE_FLOOR * scale)
            with np.errstate(invalid="ignore"):
                bad = np.flatnonzero((gaps | (np.abs(a - b) > tol)).reshape(len(new), -1).any(1))
            return [
                Difference(file, f"{path}[{i}]", f"new {new[i]}, record {old[i]} (rtol {rtol:g})")
                for i in bad[:5]
            ]
        out = []
        for i, (x, y) in enumerate(zip(new, old)):
            out += _compare_spec(x, y, file, rtol, f"{path}[{i}]")
        return out
    return compare_json(new, old, file, rtol, path)


def compare_file(new_path: Path, old_path: Path, rtol: float, name: str) -> list[Difference]:
    """Differences between two versions of one results file (by its type, see module doc)."""
    if new_path.suffix == ".csv":
        return compare_csv(new_path, old_path, rtol, name)
    if new_path.suffix == ".parquet":
        return compare_parquet(new_path, old_path, rtol, name)
    if new_path.suffix == ".json":
        new = json.loads(new_path.read_text(encoding="utf-8"))
        old = json.loads(old_path.read_text(encoding="utf-8"))
        return compare_json(new, old, name, rtol)
    if new_path.suffix == ".log":
        if _log_lines(new_path) != _log_lines(old_path):
            return [Difference(name, "(text)", "log differs beyond its timing lines")]
        return []
    if new_path.suffix == ".html":
        return compare_html(
            new_path.read_text(encoding="utf-8"), old_path.read_text(encoding="utf-8"), rtol, name
        )
    if new_path.suffix == ".md":
        if mask_durations(new_path.read_text(encoding="utf-8")) != mask_durations(
            old_path.read_text(encoding="utf-8")
        ):
            return [Difference(name, "(text)", "text differs (beyond durations in ms)")]
        return []
    if new_path.read_bytes() != old_path.read_bytes():
        return [Difference(name, "(bytes)", "file content differs")]
    return []


def list_files(folder: Path) -> list[str]:
    """Relative paths of the files in a results folder, sorted (hidden entries and the
    generated views :data:`~casadi_model.results.VIEW_FILES` skipped)."""
    folder = Path(folder)
    return sorted(
        str(p.relative_to(folder))
        for p in folder.rglob("*")
        if p.is_file()
        and not any(part.startswith(".") for part in p.relative_to(folder).parts)
        and p.name not in VIEW_FILES
    )


def study_kind(folder: Path) -> str | None:
    """The ``kind`` recorded in a results folder's ``summary.json`` (None if absent)."""
    try:
        return json.loads((Path(folder) / "summary.json").read_text(encoding="utf-8")).get("kind")
    except (OSError, ValueError, AttributeError):
        return None


def compare_folders(new: Path, old: Path, rtol: float | None = None) -> dict[str, list[Difference]]:
    """Per-file differences between a regenerated folder and the recorded one.

    Returns
    -------
    dict of str to list of Difference
        Every file of either folder; an empty list means the file agrees. A file present
        in only one folder has one difference saying so.
    """
    new, old = Path(new), Path(old)
    if rtol is None:
        rtol = rtol_for(study_kind(new) or study_kind(old))
    files_new, files_old = set(list_files(new)), set(list_files(old))
    out = {}
    for name in sorted(files_new | files_old):
        if name not in files_old:
            out[name] = [Difference(name, "(file)", "not in the recorded folder")]
        elif name not in files_new:
            out[name] = [Difference(name, "(file)", "in the recorded folder only")]
        else:
            out[name] = compare_file(new / name, old / name, rtol, name)
    return out


def adopt(new: Path, target: Path, force: bool = False) -> list[str]:
    """Make ``target`` the regenerated results, keeping each file that agrees with the record.

    The merged folder is assembled beside ``target`` and swapped in by
    :func:`~casadi_model.results.atomic_directory`,
    so an interruption leaves the earlier ``target`` intact. ``new`` is removed.

    Parameters
    ----------
    new : path-like
        Freshly written results folder.
    target : path-like
        The recorded folder (``results/<study>``); need not exist.
    force : bool
        Take every file from ``new`` (``make golden``).

    Returns
    -------
    list of str
        The files taken from ``new`` (empty when the record was kept whole).
    """
    new, target = Path(new), Path(target)
    if target.is_dir() and not force:
        diffs = compare_folders(new, target)
        changed = [name for name, d in diffs.items() if d and (new / name).exists()]
        removed = [name for name in diffs if not (new / name).exists()]
    else:
        changed, removed = list_files(new), []
    if target.is_dir() and not changed and not removed:
        shutil.rmtree(new)
        (target / "summary.json").touch()  # up to date for make
        return []
    had_target = target.is_dir()
    with atomic_directory(target) as merged:
        for name in list_files(new):
            src = new / name if name in changed or not had_target else target / name
            (merged / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, merged / name)
    (target / "summary.json").touch()
    shutil.rmtree(new, ignore_errors=True)
    return changed
