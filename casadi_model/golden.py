"""The golden record: compare what a regenerated results folder *means* with the committed one.

The committed ``results/<study>/`` folders are the golden record. Another CPU, BLAS kernel or
thread count changes the last bits of every number, the iterations of a solver and the bytes
of a figure; the record holds anyway, because each value is compared by what it is:

* **physical quantities** (frequencies, amplitudes, energies, optima, ...): within the
  :class:`Tolerance` of the study's kind, ``|new - old| <= rtol * |old| + floor * scale``,
  where ``scale`` is the largest magnitude of the same quantity (its CSV column, or every JSON
  value under the same key name), so round-off around a structural zero is no difference.
  The tolerance reflects how the kind computes: direct linear algebra (:data:`DIRECT`),
  integration in time whose error is relative to the trajectory, not to each sample
  (:data:`INTEGRATED`), or an optimiser's convergence (:data:`OPTIMISED`);
* **round-off quantities** (residuals, KKT errors, cross-check and discretisation errors):
  below the absolute floor :data:`ROUNDOFF_FLOOR` both agree whatever their digits ("agrees to
  round-off" is what they say); above it they are compared like physical quantities;
* **solver diagnostics** (iterations, which of tied entries is the "worst", solver messages,
  ``*.log`` text): recorded, not compared; **timings** are not in committed files at all
  (``timing.json`` beside them is git-ignored and skipped here);
* **figures** by the data they plot: a PNG must exist and be a readable image; its data is the
  folder's CSV and JSON files, compared as above;
* **prose** (``notes.md``, text cells of a CSV): the words exactly, the numbers parsed and
  compared like the rest (one unit of the last printed digit is allowed, and a number is
  round-off or a diagnostic by the words around it, as keys are by their names);
* **HTML pages** (``report.html``) by their data: each figure's JSON within tolerance, the
  text beside the figures as prose (:func:`compare_html`).

A file type is compared by the :class:`FileRule` registered for its suffix (:func:`register`;
others fall back to byte equality), so a new kind of results file brings its own comparator.

``make reproduce`` (``casadi-model run --adopt``) writes each study into a scratch folder and
calls :func:`adopt` (also ``casadi-model golden adopt NEW TARGET``): when every data file agrees
with the record, the record keeps its bytes (figures and logs included), so a rerun on another
machine leaves ``git status`` clean; otherwise the files that differ, and the figures and logs
that follow the data, are taken. ``make golden`` adopts everything.

Examples
--------
>>> compare_json({"a": [1.0, 2.0], "iterations": 9}, {"a": [1.0, 2.0 + 1e-9],
...               "iterations": 13}, "summary.json", DIRECT)
[]
>>> [str(d) for d in compare_json({"a": [1.0, 2.1]}, {"a": [1.0, 2.0]}, "summary.json", DIRECT)]
['summary.json: a[1]: new 2.1, record 2, difference 0.1 (allowed 2e-07)']
"""

from __future__ import annotations

import json
import math
import re
import shutil
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .lazy import lazy_module
from .results import TIMING_FILE, VIEW_FILES, atomic_directory, is_timing_key

pd = lazy_module("pandas")

PHYSICAL, ROUNDOFF, DIAGNOSTIC, TIMING = "physical", "roundoff", "diagnostic", "timing"
#: the absolute floor below which a round-off quantity (a relative error, a residual in scaled
#: or SI units of order one) only says "round-off": its digits are noise
ROUNDOFF_FLOOR = 1e-6
#: the absolute zero of a quantity in SI units: below it a number is round-off of a structural
#: zero whatever its column (the smallest physical scales here are ~1e-12: nanometres, nano-
#: radians, Sobol indices; the round-off of order-one quantities is ~1e-16)
ZERO = 1e-15


@dataclass(frozen=True)
class Tolerance:
    """How closely a physical quantity must reproduce: ``rtol * |old| + floor * scale``.

    Attributes
    ----------
    rtol : float
        Relative to the recorded value.
    floor : float
        Relative to the quantity's scale (largest magnitude of its column or key).
    """

    rtol: float
    floor: float

    def allowed(self, old: float, scale: float = 0.0) -> float:
        """The largest difference that still agrees (at least :data:`ZERO`).

        Examples
        --------
        >>> float(DIRECT.allowed(2.0)), float(INTEGRATED.allowed(1e-6, scale=1e-3))
        (2.00000001e-07, 1.00101e-10)
        """
        return self.rtol * abs(old) + self.floor * abs(scale) + ZERO


#: direct linear algebra (eigen-analysis, linear solves, sums over samples): another kernel
#: changes the last bits, ill-conditioned combinations a few more
DIRECT = Tolerance(1e-7, 1e-13)
#: integration in time (CVODES at reltol 1e-10 or tighter): the error is relative to the
#: trajectory's scale, so a sample near a zero crossing is compared against the column's scale
INTEGRATED = Tolerance(1e-7, 1e-7)
#: out of an optimiser (IPOPT, least squares): converged to its tolerance along another path
OPTIMISED = Tolerance(1e-4, 1e-10)
#: the tolerance of each study kind (others: :data:`DIRECT`); a new kind adds its entry
KIND_TOLERANCE: dict[str, Tolerance] = {
    "optimise": OPTIMISED,
    "calibrate": OPTIMISED,
    "spring_design": OPTIMISED,
    "pareto": OPTIMISED,
    "solution_space": OPTIMISED,
    "update": OPTIMISED,
    "transient": INTEGRATED,
    "time_history": INTEGRATED,
}

#: what a value is, by its key path (``a.b.c``) or CSV column name; first match wins
RULES: list[tuple[re.Pattern, str]] = [
    (re.compile(r"(^|[._])(iterations|iter_count|nit|nfev|njev)$"), DIAGNOSTIC),
    (re.compile(r"(^|[._])worst_(column|entry|speed_rad_s)$"), DIAGNOSTIC),
    (re.compile(r"(^|\.)message$"), DIAGNOSTIC),
    # each start of a multistart is the solver's path (a start that stops elsewhere on another
    # CPU); the best, the count converged and their spread are compared
    (re.compile(r"^multistart\.|(^|\.)multistart\.worst_objective$"), DIAGNOSTIC),
    # the cross-check solver's own verdict (SLSQP may stop with "Positive directional
    # derivative" on one CPU and succeed on another); its objective and agreement are compared
    (re.compile(r"(^|\.)scipy\.(success|status)$"), DIAGNOSTIC),
    (
        re.compile(
            r"residual|kkt|stationarity|infeasib|inf_pr|inf_du|rel_diff|_diff_scaled|"
            r"spread_scaled|minus_best|crosscheck|cross_check|discreti[sz]ation_error|"
            r"max_error|error_relative|energy_balance\.relative|agreement_rel|gradient|check_rel"
        ),
        ROUNDOFF,
    ),
]
#: words around a number in prose that make it a diagnostic or round-off (as RULES for keys)
PROSE_RULES: list[tuple[re.Pattern, str]] = [
    (re.compile(r"\biterations?\b|\bevaluations\b"), DIAGNOSTIC),
    (
        re.compile(
            r"residual|stationarity|infeasib|\bdiffer|\bdifference|\berror|cross-?check|"
            r"\bkkt\b|agree|gradient|satisf|\bequal|\brelative\b"
        ),
        ROUNDOFF,
    ),
]


def tolerance_for(kind: str | None) -> Tolerance:
    """The tolerance of a study kind.

    Examples
    --------
    >>> tolerance_for("modal") is DIRECT, tolerance_for("optimise") is OPTIMISED
    (True, True)
    """
    return KIND_TOLERANCE.get(kind, DIRECT)


def classify(name: str) -> str:
    """What the value under a key path or column name is: physical, round-off, diagnostic or
    timing.

    Examples
    --------
    >>> [classify(k) for k in ("optimum.objective", "optimum.kkt_residual", "fit.iterations",
    ...                        "crosscheck_sample.worst_column", "optimum.solve_time_s")]
    ['physical', 'roundoff', 'diagnostic', 'diagnostic', 'timing']
    """
    if is_timing_key(name.rsplit(".", 1)[-1]):
        return TIMING
    for pattern, what in RULES:
        if pattern.search(name):
            return what
    return PHYSICAL


@dataclass(frozen=True)
class Difference:
    """One disagreement: which file, where in it, and by how much."""

    file: str
    where: str
    detail: str

    def __str__(self) -> str:
        return f"{self.file}: {self.where}: {self.detail}"


def agree(new: float, old: float, tol: Tolerance, what: str = PHYSICAL, scale: float = 0.0):
    """Whether two numbers agree, and if not the reason (``(True, "")`` or ``(False, why)``).

    NaN agrees with NaN, infinities with themselves; a round-off pair below
    :data:`ROUNDOFF_FLOOR` always agrees.

    Examples
    --------
    >>> agree(1.0 + 1e-9, 1.0, DIRECT)[0], agree(5e-16, 9e-16, DIRECT, ROUNDOFF)[0]
    (True, True)
    >>> agree(1.1, 1.0, DIRECT)
    (False, 'new 1.1, record 1, difference 0.1 (allowed 1e-07)')
    """
    if what in (DIAGNOSTIC, TIMING):
        return True, ""
    if math.isnan(new) or math.isnan(old):
        return math.isnan(new) and math.isnan(old), f"new {new:.10g}, record {old:.10g}"
    if math.isinf(new) or math.isinf(old):
        return new == old, f"new {new:.10g}, record {old:.10g}"
    if what == ROUNDOFF and max(abs(new), abs(old)) <= ROUNDOFF_FLOOR:
        return True, ""
    allowed = tol.allowed(old, scale)
    diff = abs(new - old)
    if diff <= allowed:
        return True, ""
    return (
        False,
        f"new {new:.10g}, record {old:.10g}, difference {diff:.3g} (allowed {allowed:.3g})",
    )


# ---------------------------------------------------------------------------------- JSON


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _leaf_name(path: str) -> str:
    return re.sub(r"\[\d+\]", "", path).rsplit(".", 1)[-1]


def key_scales(doc) -> dict[str, float]:
    """The scale of every key name: the largest finite magnitude of the numbers under that
    name anywhere in the document (list items count under their list's key).

    Examples
    --------
    >>> key_scales({"a": {"x_m": 1e-9}, "b": {"x_m": [2e-3, -5e-3]}, "n": "text"})
    {'x_m': 0.005}
    """
    out: dict[str, float] = {}

    def walk(value, name):
        if isinstance(value, dict):
            for key, sub in value.items():
                walk(sub, str(key))
        elif isinstance(value, list):
            for sub in value:
                walk(sub, name)
        elif _is_number(value) and math.isfinite(value):
            out[name] = max(out.get(name, 0.0), abs(float(value)))

    walk(doc, "")
    return out


def compare_json(new, old, file: str, tol: Tolerance) -> list[Difference]:
    """Differences between two parsed JSON documents, each value compared by what it is
    (:func:`classify` of its key path).

    Parameters
    ----------
    new, old : object
        Regenerated and recorded documents.
    file : str
        File name used in the messages.
    tol : Tolerance
        Of physical quantities.

    Returns
    -------
    list of Difference
    """
    scales = key_scales(old)
    out: list[Difference] = []

    def walk(a, b, path):
        where = path or "(document)"
        what = classify(path) if path else PHYSICAL
        if what in (DIAGNOSTIC, TIMING):
            return
        if _is_number(a) and _is_number(b):
            ok, why = agree(float(a), float(b), tol, what, scales.get(_leaf_name(path), 0.0))
            if not ok:
                out.append(Difference(file, where, why))
        elif isinstance(a, dict) and isinstance(b, dict):
            keys_a, keys_b = set(a), set(b)  # a timing key in a record file is a difference
            if keys_a != keys_b:
                out.append(
                    Difference(
                        file,
                        where,
                        f"keys differ: new only {sorted(keys_a - keys_b)}, "
                        f"record only {sorted(keys_b - keys_a)}",
                    )
                )
            for key in a:
                if key in keys_b:
                    walk(a[key], b[key], f"{path}.{key}" if path else str(key))
        elif isinstance(a, list) and isinstance(b, list):
            if len(a) != len(b):
                out.append(Difference(file, where, f"length {len(a)} vs record {len(b)}"))
                return
            for i, (x, y) in enumerate(zip(a, b)):
                walk(x, y, f"{path}[{i}]")
        elif isinstance(a, str) and isinstance(b, str):
            out.extend(Difference(file, where, d) for d in compare_prose(a, b, tol))
        elif a != b:
            out.append(Difference(file, where, f"new {a!r}, record {b!r}"))

    walk(new, old, "")
    return out


# ---------------------------------------------------------------------------------- prose

_TOKEN = re.compile(
    r"(?<![\w.])(?P<num>[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?)(?![\w])|(?P<word>\S)"
)


def prose_tokens(text: str) -> list[tuple[str, str]]:
    """``text`` as ``("num", "1.5e-3")`` and ``("word", "...")`` tokens (whitespace dropped;
    a word is a run of characters that are not part of a standalone number).

    Examples
    --------
    >>> prose_tokens("f1 = 148.4 rad/s, spring2 sags 1e-3 m")
    [('word', 'f1'), ('word', '='), ('num', '148.4'), ('word', 'rad/s,'), \
('word', 'spring2'), ('word', 'sags'), ('num', '1e-3'), ('word', 'm')]
    """
    out: list[tuple[str, str]] = []
    glue = False
    for m in _TOKEN.finditer(text):
        if m.group("num") is not None:
            out.append(("num", m.group("num")))
            glue = False
            continue
        ch = m.group("word")
        joined = glue and m.start() > 0 and not text[m.start() - 1].isspace()
        if joined and out and out[-1][0] == "word":
            out[-1] = ("word", out[-1][1] + ch)
        else:
            out.append(("word", ch))
        glue = True
    return out


def last_digit_unit(number: str) -> float:
    """One unit of the last printed digit of a number as written.

    Examples
    --------
    >>> last_digit_unit("0.1934"), last_digit_unit("6.15e-16"), last_digit_unit("361")
    (0.0001, 1e-18, 1.0)
    """
    mantissa, _, exponent = number.lower().lstrip("+-").partition("e")
    decimals = len(mantissa.partition(".")[2])
    return 10.0 ** (int(exponent or 0) - decimals)


def _prose_context(tokens, i: int) -> tuple[str, str]:
    """The words before a number in its clause (up to six tokens back, not past ``;``, ``:``,
    ``.`` or a bracket) and the two after it (not past punctuation), lower case."""
    before: list[str] = []
    for kind, text in reversed(tokens[max(0, i - 6) : i]):
        if text[-1] in ";:.()":
            break
        if kind == "word":
            before.insert(0, text)
    after: list[str] = []
    for kind, text in tokens[i + 1 : i + 3]:
        if kind == "word":
            after.append(text)
        if text[-1] in ",;:.()":
            break
    return " ".join(before).lower(), " ".join(after).lower()


def _prose_class(tokens, i: int) -> str:
    """What the number ``tokens[i]`` is: a diagnostic when the words right after it name one
    (``13 IPOPT iterations``), round-off when its clause names a residual or an error."""
    before, after = _prose_context(tokens, i)
    for pattern, what in PROSE_RULES:
        if pattern.search(after if what == DIAGNOSTIC else f"{before} {after}"):
            return what
    return PHYSICAL


def compare_prose(
    new: str, old: str, tol: Tolerance, limit: int = 5, scale: float = 0.0
) -> list[str]:
    """Differences between two texts: the words exactly, the numbers as numbers.

    A number agrees within ``tol`` (``scale`` the magnitude its floor applies to) or one unit
    of its last printed digit; by the words around it (:data:`PROSE_RULES`) it may be a
    diagnostic (not compared) or round-off.

    Examples
    --------
    >>> compare_prose("f1 0.19343 J after 13 iterations", "f1 0.19342 J after 9 iterations",
    ...               DIRECT)
    []
    >>> compare_prose("stationarity 7.8e-16", "stationarity 5.6e-16", DIRECT)
    []
    >>> compare_prose("mass 8.2 kg", "mass 8.4 kg", DIRECT)
    ["token 2: new '8.2', record '8.4'"]
    """
    a, b = prose_tokens(new), prose_tokens(old)
    if [k for k, _ in a] != [k for k, _ in b]:
        first = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
        near = " ".join(t for _, t in a[max(0, first - 3) : first + 3])
        return [f"text differs from token {first + 1} on (new: ...{near}...)"]
    out = []
    for i, ((kind, x), (_, y)) in enumerate(zip(a, b)):
        if kind == "word":
            ok = x == y
        else:
            what = _prose_class(b, i)
            unit = max(last_digit_unit(x), last_digit_unit(y)) * (1 + 1e-9)
            ok = agree(float(x), float(y), tol, what, scale)[0] or abs(float(x) - float(y)) <= unit
        if not ok:
            out.append(f"token {i + 1}: new {x!r}, record {y!r}")
            if len(out) >= limit:
                break
    return out


# ---------------------------------------------------------------------------------- tables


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


def compare_frames(
    new: pd.DataFrame, old: pd.DataFrame, tol: Tolerance, name: str, limit: int = 5
) -> list[Difference]:
    """Differences between two tables: columns, row count, then cell by cell (numeric columns
    by :func:`agree` with the column's class and scale, text cells as prose; at most ``limit``
    listed per column)."""
    if list(new.columns) != list(old.columns):
        return [Difference(name, "columns", f"new {list(new.columns)}, record {list(old.columns)}")]
    if len(new) != len(old):
        return [Difference(name, "rows", f"new {len(new)} rows, record {len(old)} rows")]
    out = []
    for col in new.columns:
        what = classify(f"{Path(name).stem}.{col}")
        if what in (DIAGNOSTIC, TIMING):
            continue
        av, bv = _as_numbers(new[col]), _as_numbers(old[col])
        bad: list[tuple[int, str]] = []
        if av is not None and bv is not None:
            finite = np.abs(bv[np.isfinite(bv)])
            scale = float(finite.max()) if finite.size else 0.0
            with np.errstate(invalid="ignore"):
                close = (av == bv) | (np.abs(av - bv) <= tol.allowed(bv, scale))
            for row in np.flatnonzero(~close):
                ok, why = agree(float(av[row]), float(bv[row]), tol, what, scale)
                if not ok:
                    bad.append((int(row), why))
        else:
            a_text, b_text = new[col].astype(str).to_numpy(), old[col].astype(str).to_numpy()
            for row in np.flatnonzero(a_text != b_text):
                if compare_prose(a_text[row], b_text[row], tol):
                    bad.append((int(row), f"new {a_text[row]!r}, record {b_text[row]!r}"))
        out += [Difference(name, f"column {col}, row {row}", why) for row, why in bad[:limit]]
        if len(bad) > limit:
            out.append(Difference(name, f"column {col}", f"... {len(bad) - limit} more rows"))
    return out


def read_record_csv(path: Path) -> pd.DataFrame:
    """A results CSV as the comparator reads it (only blank and ``nan`` cells are missing)."""
    return pd.read_csv(path, keep_default_na=False, na_values=["nan", "NaN"])


# ---------------------------------------------------------------------------------- files


@dataclass(frozen=True)
class FileRule:
    """How one type of results file is compared.

    Attributes
    ----------
    compare : callable
        ``compare(new_path, old_path, tol, name) -> list of Difference``.
    follows_data : bool
        The file shows what the data files say (a figure, a solver log): it is kept while
        the folder's data agree with the record and taken new once they do not.
    """

    compare: Callable[[Path, Path, Tolerance, str], list[Difference]]
    follows_data: bool = False


FILE_RULES: dict[str, FileRule] = {}


def register(suffix: str, follows_data: bool = False):
    """Register the comparator of files ending in ``suffix`` (decorator).

    Examples
    --------
    >>> @register(".txt")
    ... def _text(new, old, tol, name):
    ...     return [] if new.read_text() == old.read_text() else [Difference(name, "", "differs")]
    >>> FILE_RULES[".txt"].follows_data
    False
    >>> del FILE_RULES[".txt"]
    """

    def wrap(fn):
        FILE_RULES[suffix] = FileRule(fn, follows_data)
        return fn

    return wrap


@register(".csv")
def compare_csv(new_path: Path, old_path: Path, tol: Tolerance, name: str | None = None):
    """Differences between two CSV files (:func:`compare_frames`)."""
    new, old = read_record_csv(new_path), read_record_csv(old_path)
    return compare_frames(new, old, tol, name or Path(new_path).name)


@register(".parquet")
def compare_parquet(new_path: Path, old_path: Path, tol: Tolerance, name: str | None = None):
    """Differences between two Parquet tables, cell by cell (their bytes are no record)."""
    return compare_frames(
        pd.read_parquet(new_path), pd.read_parquet(old_path), tol, name or Path(new_path).name
    )


@register(".json")
def compare_json_files(new_path: Path, old_path: Path, tol: Tolerance, name: str):
    """Differences between two JSON files (:func:`compare_json`)."""
    new = json.loads(Path(new_path).read_text(encoding="utf-8"))
    old = json.loads(Path(old_path).read_text(encoding="utf-8"))
    return compare_json(new, old, name, tol)


@register(".md")
def compare_notes(new_path: Path, old_path: Path, tol: Tolerance, name: str):
    """Differences between two notes (:func:`compare_prose`)."""
    diffs = compare_prose(
        Path(new_path).read_text(encoding="utf-8"), Path(old_path).read_text(encoding="utf-8"), tol
    )
    return [Difference(name, "(text)", d) for d in diffs]


@register(".yaml")
def compare_yaml(new_path: Path, old_path: Path, tol: Tolerance, name: str):
    """Differences between two YAML files written by the package (an updated pump file):
    their data as :func:`compare_json` compares it (comments are not data)."""
    from .yaml12 import load_yaml_text

    new = load_yaml_text(Path(new_path).read_text(encoding="utf-8"))
    old = load_yaml_text(Path(old_path).read_text(encoding="utf-8"))
    return compare_json(new, old, name, tol)


@register(".uff")
def compare_number_text(new_path: Path, old_path: Path, tol: Tolerance, name: str):
    """A text file of numbers (UFF 58 FRFs): words exactly, numbers as numbers, the floor
    applied to the largest magnitude in the recorded file."""
    new = Path(new_path).read_text(encoding="utf-8", errors="replace")
    old = Path(old_path).read_text(encoding="utf-8", errors="replace")
    numbers = [abs(float(t)) for k, t in prose_tokens(old) if k == "num"]
    scale = max((v for v in numbers if math.isfinite(v)), default=0.0)
    return [Difference(name, "(text)", d) for d in compare_prose(new, old, tol, scale=scale)]


#: the precision figure data is written to in an HTML page (7 significant digits)
HTML_RTOL = 1e-6


def compare_html(new: str, old: str, tol, name: str) -> list[Difference]:
    """Differences between two HTML reports (``report.html``, a study's page) by their data:
    the same figures (study and name, in order), each figure's JSON within tolerance (at
    least :data:`HTML_RTOL`, the precision it is written to), and the text once the figures
    and the embedded plotly.js are set aside, compared as prose.

    Parameters
    ----------
    new, old : str
        The two pages.
    tol : Tolerance or float
        Of physical quantities (a float: that relative tolerance).
    name : str
        File name used in the messages.

    Examples
    --------
    >>> page = ('<p>x</p><script type="application/json" id="spec-0" data-study="s" '
    ...         'data-name="f">{"data":[{"y":[1.0,2.0]}]}</script>')
    >>> compare_html(page, page.replace("2.0", "2.0000001"), DIRECT, "report.html")
    []
    >>> [str(d) for d in compare_html(page, page.replace("2.0", "2.5"), DIRECT, "r.html")]
    ['r.html: s/f.data[0].y[1]: new 2.0, record 2.5 (rtol 1e-06)']
    """
    from .report.html import page_text, read_figures

    if not isinstance(tol, Tolerance):
        tol = Tolerance(float(tol), 1e-6 * float(tol))
    new_figs, old_figs = read_figures(new), read_figures(old)
    if list(new_figs) != list(old_figs):
        only_new = ["/".join(k) for k in new_figs if k not in old_figs]
        only_old = ["/".join(k) for k in old_figs if k not in new_figs]
        detail = f"figures differ: new only {only_new}, record only {only_old}"
        return [Difference(name, "(figures)", detail if only_new or only_old else "order differs")]
    spec_tol = Tolerance(max(tol.rtol, HTML_RTOL), max(tol.floor, 1e-6 * HTML_RTOL))
    out = []
    for key, spec in new_figs.items():
        out += _compare_spec(spec, old_figs[key], name, spec_tol, "/".join(key))
    out += [
        Difference(name, "(text)", d) for d in compare_prose(page_text(new), page_text(old), tol)
    ]
    return out


def _as_array(values) -> np.ndarray | None:
    """A list of numbers (``None`` as nan, nested lists as rows) as floats, or None."""
    try:
        return np.array(values, dtype=float)
    except (TypeError, ValueError):
        return None


def _compare_spec(new, old, file: str, tol: Tolerance, path: str) -> list[Difference]:
    """:func:`compare_json` for a figure spec, with its long lists of numbers (``None`` a
    gap) compared at once: same gaps, numbers within tolerance on the list's scale."""
    if isinstance(new, dict) and isinstance(old, dict) and set(new) == set(old):
        out = []
        for key in new:
            if not is_timing_key(key):
                out += _compare_spec(new[key], old[key], file, tol, f"{path}.{key}")
        return out
    if isinstance(new, list) and isinstance(old, list) and len(new) == len(old):
        a, b = (_as_array(new), _as_array(old)) if new else (None, None)
        if a is not None and b is not None and a.shape == b.shape:
            gaps = np.isnan(a) != np.isnan(b)
            scale = float(np.nanmax(np.abs(b))) if np.isfinite(b).any() else 0.0
            with np.errstate(invalid="ignore"):
                far = np.abs(a - b) > tol.allowed(b, scale)
                bad = np.flatnonzero((gaps | far).reshape(len(new), -1).any(1))
            return [
                Difference(
                    file, f"{path}[{i}]", f"new {new[i]}, record {old[i]} (rtol {tol.rtol:g})"
                )
                for i in bad[:5]
            ]
        out = []
        for i, (x, y) in enumerate(zip(new, old)):
            out += _compare_spec(x, y, file, tol, f"{path}[{i}]")
        return out
    return [
        Difference(file, path if d.where == "(document)" else f"{path}.{d.where}", d.detail)
        for d in compare_json(new, old, file, tol)
    ]


@register(".html")
def compare_html_files(new_path: Path, old_path: Path, tol: Tolerance, name: str):
    """Differences between two HTML pages (:func:`compare_html`)."""
    return compare_html(
        Path(new_path).read_text(encoding="utf-8"),
        Path(old_path).read_text(encoding="utf-8"),
        tol,
        name,
    )


@register(".log", follows_data=True)
def compare_log(new_path: Path, old_path: Path, tol: Tolerance, name: str):
    """A solver log is a diagnostic: recorded, never a difference."""
    return []


def readable_image(path: Path) -> bool:
    """True if ``path`` is an image file that decodes (PNG signature and a full decode).

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = (Path(d) / "x.png").write_bytes(b"not an image")
    ...     readable_image(Path(d) / "x.png")
    False
    """
    from PIL import Image

    try:
        with Image.open(path) as image:
            image.load()
            return image.width > 0 and image.height > 0
    except Exception:  # noqa: BLE001 -- any decoding failure means unreadable
        return False


@register(".png", follows_data=True)
def compare_png(new_path: Path, old_path: Path, tol: Tolerance, name: str):
    """A figure is compared by its folder's data; the PNG only has to be a readable image."""
    return [] if readable_image(new_path) else [Difference(name, "(image)", "not a readable PNG")]


def compare_bytes(new_path: Path, old_path: Path, tol: Tolerance, name: str):
    """Files of no registered type: byte equality."""
    same = Path(new_path).read_bytes() == Path(old_path).read_bytes()
    return [] if same else [Difference(name, "(bytes)", "file content differs")]


def rule_for(name: str) -> FileRule:
    """The :class:`FileRule` of a file name (byte equality when none is registered)."""
    return FILE_RULES.get(Path(name).suffix, FileRule(compare_bytes))


def compare_file(new_path: Path, old_path: Path, tol: Tolerance, name: str) -> list[Difference]:
    """Differences between two versions of one results file, by its type's rule."""
    return rule_for(name).compare(Path(new_path), Path(old_path), tol, name)


def list_files(folder: Path) -> list[str]:
    """Relative paths of a results folder's record files, sorted (hidden entries, the
    git-ignored ``timing.json`` and the generated views
    :data:`~casadi_model.results.VIEW_FILES` skipped)."""
    folder = Path(folder)
    return sorted(
        str(p.relative_to(folder))
        for p in folder.rglob("*")
        if p.is_file()
        and p.name != TIMING_FILE
        and p.name not in VIEW_FILES
        and not any(part.startswith(".") for part in p.relative_to(folder).parts)
    )


def study_kind(folder: Path) -> str | None:
    """The ``kind`` recorded in a results folder's ``summary.json`` (None if absent)."""
    try:
        return json.loads((Path(folder) / "summary.json").read_text(encoding="utf-8")).get("kind")
    except (OSError, ValueError, AttributeError):
        return None


def compare_folders(
    new: Path, old: Path, tol: Tolerance | None = None
) -> dict[str, list[Difference]]:
    """Per-file differences between a regenerated folder and the recorded one.

    Parameters
    ----------
    new, old : path-like
        Regenerated and recorded folders.
    tol : Tolerance, optional
        Default: that of the kind in the summary (:func:`tolerance_for`).

    Returns
    -------
    dict of str to list of Difference
        Every file of either folder; an empty list means the file agrees. A file present
        in only one folder has one difference saying so.
    """
    new, old = Path(new), Path(old)
    if tol is None:
        tol = tolerance_for(study_kind(new) or study_kind(old))
    files_new, files_old = set(list_files(new)), set(list_files(old))
    out = {}
    for name in sorted(files_new | files_old):
        if name not in files_old:
            out[name] = [Difference(name, "(file)", "not in the recorded folder")]
        elif name not in files_new:
            out[name] = [Difference(name, "(file)", "in the recorded folder only")]
        else:
            out[name] = compare_file(new / name, old / name, tol, name)
    return out


def files_to_take(diffs: dict[str, list[Difference]]) -> list[str]:
    """The regenerated files :func:`adopt` takes: those that differ, and once any data file
    differs, every file that follows the data (figures, logs).

    Examples
    --------
    >>> d = {"a.csv": [Difference("a.csv", "x", "y")], "a.png": [], "b.csv": []}
    >>> files_to_take(d)
    ['a.csv', 'a.png']
    >>> files_to_take({"a.csv": [], "a.png": []})
    []
    """
    data_changed = any(d and not rule_for(name).follows_data for name, d in diffs.items())
    return [
        name for name, d in diffs.items() if d or (data_changed and rule_for(name).follows_data)
    ]


def adopt(new: Path, target: Path, force: bool = False) -> list[str]:
    """Make ``target`` the regenerated results, keeping the record's bytes where they agree.

    The merged folder is assembled beside ``target`` and swapped in by
    :func:`~casadi_model.results.atomic_directory`, so an interruption leaves the earlier
    ``target`` intact. ``new`` is removed; its ``timing.json`` (not part of the record)
    always replaces the earlier one.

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
    had_target = target.is_dir()
    if had_target and not force:
        diffs = compare_folders(new, target)
        changed = [name for name in files_to_take(diffs) if (new / name).exists()]
        removed = [name for name in diffs if not (new / name).exists()]
    else:
        changed, removed = list_files(new), []
    if had_target and not changed and not removed:
        if (new / TIMING_FILE).is_file():
            shutil.copy2(new / TIMING_FILE, target / TIMING_FILE)
        shutil.rmtree(new)
        (target / "summary.json").touch()  # up to date for make
        return []
    with atomic_directory(target) as merged:
        names = list_files(new) + ([TIMING_FILE] if (new / TIMING_FILE).is_file() else [])
        for name in names:
            keep = had_target and name not in changed and name != TIMING_FILE
            (merged / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(target / name if keep else new / name, merged / name)
    (target / "summary.json").touch()
    shutil.rmtree(new, ignore_errors=True)
    return changed
