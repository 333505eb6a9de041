"""``results/`` to ``results/report.md`` and ``results/metadata.json``.

The report reads results folders only (plus, where a summary does not record it, the
study file's ``reproduces:`` and ``description:``, and the baseline pump's ``provenance``
block). It lists

* every number of :data:`casadi_model.paper.PUBLISHED` with each row that a study's
  ``paper_comparison.csv`` has for it (``quantity`` starts with the published key and
  ``": "``), or "not yet reproduced" when no study has one;
* every paper figure 5-14: the paper's caption and claim, our PNG (relative link) from each
  study whose ``reproduces:`` names the figure, and that study's ``notes.md``;
* the inferred inputs with their provenance, and the beyond-the-paper studies.

``metadata.json`` records package versions, a digest of the results and of the sources, the
git commit the sources were based on, and a date. To keep a rerun with no change
byte-identical, the date (and the commit) are carried over from the previous
``metadata.json`` (the file in ``results/``, or after ``make clean-results`` the one committed
at git HEAD) while the results digest (and the sources digest) are unchanged: the date is the
day the results last changed, the commit the HEAD at which the sources last changed.

Examples
--------
>>> parse_figures("Figs. 7-9"), parse_figures("Figs. 5 and 6"), parse_figures("Table 2")
((7, 8, 9), (5, 6), ())
>>> parse_figures("Fig. 13; Figs. 10, 11")
(10, 11, 13)
>>> published_key("table2.baseline.f1: baseline f1 (rad/s)")
'table2.baseline.f1'
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import importlib.metadata
import importlib.util
import json
import math
import os
import platform
import re
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

from .conclusions import render_conclusions
from .lazy import lazy_module
from .paper import PUBLISHED
from .results import StudyResult, atomic_write_text
from .yaml12 import load_yaml_text

pd = lazy_module("pandas")

#: files at the top of results/ that the report writes or that are not results
GENERATED = ("report.md", "metadata.json", "benchmarks.csv")
#: packages whose versions metadata.json records (distribution names)
PACKAGES = (
    "casadi",
    "numpy",
    "scipy",
    "pandas",
    "matplotlib",
    "PyYAML",
    "jsonschema",
    "casadi-model",
)

#: Paper figures 5-14: caption and what the paper's text claims about each.
FIGURES = {
    5: (
        "Displacement in x, y and z (solid, dashed and dotted lines) as a function of time",
        "No motion in y; x oscillates at the excitation frequency 361 rad/s; z moves under "
        "gravity with an amplitude of twice the static displacement; x is the most important "
        "movement.",
    ),
    6: (
        "Rotations theta_x, theta_y and theta_z (solid, dashed and dotted lines) as a function "
        "of time",
        "The main rotation is about y, at the excitation frequency; it is small because the "
        "cylinder axis is only b = 0.01741 m from the centre of mass.",
    ),
    7: (
        "Displacement in the x direction as a function of frequency",
        "0 to 4500 rpm (0 to 471.24 rad/s); only the first three resonances (148.44, 70.14, "
        "78.07 rad/s) show, the 148.44 rad/s peak highest.",
    ),
    8: (
        "Rotation around the y axis (theta_y) as a function of frequency",
        "Same three resonances as Fig. 7, the 148.44 rad/s peak dominating.",
    ),
    9: (
        "Kinetic, potential and the sum of kinetic and elastic potential energies as a function "
        "of frequency (solid, dashed and dotted lines)",
        "The kinetic energy changes with frequency; the largest variation is at the first "
        "resonance 148.44 rad/s, smaller ones at 70.14 and 78.07 rad/s.",
    ),
    10: (
        "Displacement in the x direction as function of frequency for condition 1 (solid line) "
        "and 2 (dotted line)",
        "Resonance frequencies are higher for condition 2.",
    ),
    11: (
        "Rotation around the y axis (theta_y) as function of frequency for condition 1 (solid "
        "line) and 2 (dotted line)",
        "Resonance frequencies increase for condition 2 (stiffer springs).",
    ),
    12: (
        "Sum of the kinetic and the elastic potential energies as a function of frequency: "
        "condition 1 (solid line); baseline (dashed line); condition 2 (dotted line)",
        "Resonances move right as stiffness increases; away from resonance the total energy "
        "decreases with stiffness; peaks depend on the frequency refinement.",
    ),
    13: (
        "Total energy (sum of kinetic and elastic potential energies) variation with K_zz",
        "fmincon over five rigidities finds the minimum 0.245 J at the upper bound Kzz = "
        "18700 N/m; the energy does not depend on the other rigidities and varies "
        "quasi-linearly with Kzz.",
    ),
    14: (
        "Total energy (sum of kinetic and elastic potential energies) variation with r_x for the "
        "fifth spring",
        "With Kzz = 18700 N/m, a true minimum of 0.1934 J at rx5 = 0.00413 m; no variation "
        "with the y position.",
    ),
}

#: Report sections of the published numbers: (heading, key prefixes).
SECTIONS = (
    ("Printed total stiffness matrix K (upper triangle)", ("K[",)),
    ("Printed mass-inertia matrix M (upper triangle)", ("M[",)),
    ("Table 1 data and the derived spring rigidities", ("table1.", "rigidity.")),
    ("Table 2: energies and natural frequencies of the three conditions", ("table2.",)),
    ("Eqs. 15-16: mode-shape coefficients", ("eq15.", "eq16.")),
    ("The two optima (Figs. 13-14 text)", ("opt1.", "opt2.")),
)

_FIG_RE = re.compile(r"\bFig(?:ure)?s?\.?\s*((?:\d+\s*(?:-|–|to|,|and|&)?\s*)+)", re.IGNORECASE)


# ---------------------------------------------------------------------------- parsing


def parse_figures(text: str | None) -> tuple[int, ...]:
    """Paper figure numbers named in a ``reproduces:`` text (``"Figs. 7-9"`` -> 7, 8, 9).

    Parameters
    ----------
    text : str or None
        Free text such as ``"Figs. 5 and 6"``, ``"Table 2, Figs. 10-12"``.

    Returns
    -------
    tuple of int
        Sorted, without repeats.
    """
    found: set[int] = set()
    for match in _FIG_RE.finditer(text or ""):
        spec = match.group(1)
        for lo, hi in re.findall(r"(\d+)\s*(?:(?:-|–|to)\s*(\d+))?", spec):
            lo_i = int(lo)
            found.update(range(lo_i, int(hi) + 1) if hi else (lo_i,))
    return tuple(sorted(found))


def figure_numbers_in_name(name: str) -> tuple[int, ...]:
    """Figure numbers written into a file name (``fig07_x.png``, ``figure_13.png``).

    Examples
    --------
    >>> figure_numbers_in_name("fig07_x_amplitude.png"), figure_numbers_in_name("energy.png")
    ((7,), ())
    >>> figure_numbers_in_name("fig10-11_conditions.png")
    (10, 11)
    """
    out: set[int] = set()
    for lo, hi in re.findall(r"fig(?:ure)?s?[_\-]?0*(\d+)(?:[_\-]0*(\d+)(?!\d))?", name.lower()):
        out.update(range(int(lo), int(hi) + 1) if hi and int(hi) > int(lo) else (int(lo),))
    return tuple(sorted(out))


def published_key(quantity: str) -> str:
    """The :data:`PUBLISHED` key a comparison quantity starts with (text before ``": "``)."""
    return str(quantity).split(": ", 1)[0].strip()


def section_of(key: str) -> int | None:
    """Index in :data:`SECTIONS` of a published key (None if it fits none).

    Examples
    --------
    >>> section_of("K[x,x]"), section_of("eq16.thy.f2"), section_of("opt2.rx5_m")
    (0, 4, 5)
    """
    for i, (_, prefixes) in enumerate(SECTIONS):
        if key.startswith(prefixes):
            return i
    return None


def md_cell(value) -> str:
    """Text safe inside a markdown table cell.

    Examples
    --------
    >>> md_cell("a | b\\nc")
    'a \\\\| b c'
    """
    return " ".join(str(value).split()).replace("|", "\\|")


def fmt_number(value, digits: int = 7) -> str:
    """A number for a table (``-`` for missing).

    Examples
    --------
    >>> fmt_number(148.4373217), fmt_number(float("nan")), fmt_number(None)
    ('148.4373', '-', '-')
    """
    try:
        v = float(value)
    except (TypeError, ValueError):
        return "-" if value in (None, "") else md_cell(value)
    return "-" if math.isnan(v) else f"{v:.{digits}g}"


def quote(text: str) -> str:
    """Markdown blockquote of a text (keeps a study's headings inside the report's).

    Examples
    --------
    >>> quote("# Notes\\n\\ntext")
    '> # Notes\\n>\\n> text'
    """
    return "\n".join("> " + line if line.strip() else ">" for line in text.strip().splitlines())


# ---------------------------------------------------------------------------- study folders


@dataclass
class StudyFolder:
    """One ``results/<study>/`` folder as the report sees it: the :class:`StudyResult` read
    back by :meth:`StudyResult.load`, plus what the study file says where the summary does not
    (``reproduces:``, ``description:``, ``paper_figures:``).

    Attributes
    ----------
    name : str
    path : Path
    result : StudyResult
    reproduces, description : str or None
    paper_figures : dict
    """

    name: str
    path: Path
    result: StudyResult
    reproduces: str | None = None
    description: str | None = None
    paper_figures: dict = field(default_factory=dict)

    @property
    def summary(self) -> dict:
        return self.result.summary if isinstance(self.result.summary, dict) else {}

    @property
    def notes(self) -> str | None:
        return self.result.texts.get("notes.md")

    @property
    def comparison(self) -> pd.DataFrame | None:
        """``paper_comparison.csv`` (empty cells as empty strings), or None."""
        table = self.result.tables.get("paper_comparison")
        return None if table is None else table.astype(object).where(table.notna(), "")

    @property
    def images(self) -> list[str]:
        return list(self.result.figure_files)

    @property
    def kind(self) -> str:
        return str(self.summary.get("kind", "?"))

    @property
    def title(self) -> str:
        return str(self.summary.get("title", self.name))

    @property
    def figures(self) -> tuple[int, ...]:
        return parse_figures(self.reproduces)


def _read_json(path: Path) -> dict:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def _study_file_fields(studies_dir: Path | None, name: str) -> dict:
    if studies_dir is None or not (studies_dir / f"{name}.yaml").is_file():
        return {}
    try:
        data = load_yaml_text((studies_dir / f"{name}.yaml").read_text(encoding="utf-8"))
    except Exception:  # noqa: BLE001 - a broken study file still gets a report entry
        return {}
    return data if isinstance(data, dict) else {}


def load_folder(path: Path, studies_dir: Path | None = None) -> StudyFolder:
    """One results folder through :meth:`StudyResult.load`, with its study file's fields."""
    path = Path(path)
    result = StudyResult.load(path)
    summary = result.summary if isinstance(result.summary, dict) else {}
    spec = _study_file_fields(studies_dir, path.name)
    reproduces = summary.get("reproduces") if "reproduces" in summary else spec.get("reproduces")
    figure_map = summary.get("paper_figures") or spec.get("paper_figures") or {}
    return StudyFolder(
        name=path.name,
        path=path,
        result=result,
        reproduces=reproduces,
        description=summary.get("description") or spec.get("description"),
        paper_figures=figure_map if isinstance(figure_map, dict) else {},
    )


def load_folders(results_dir: Path, studies_dir: Path | None = None) -> list[StudyFolder]:
    """Every results folder of ``results_dir`` (scratch ``.*`` and ``*.failed`` skipped)."""
    return [
        load_folder(p, studies_dir)
        for p in sorted(Path(results_dir).iterdir())
        if p.is_dir()
        and not p.name.startswith(".")
        and not p.name.endswith(".failed")
        and (p / "summary.json").is_file()
    ]


# ---------------------------------------------------------------------------- gathering


def gather_rows(
    folders: list[StudyFolder],
) -> tuple[dict[str, list[tuple[str, dict]]], list[tuple[str, dict]]]:
    """Comparison rows by published key, and the rows that name no published key.

    Returns
    -------
    by_key : dict
        ``key -> [(study, row), ...]`` in study order.
    other : list
        ``[(study, row), ...]`` whose quantity does not start with a published key.
    """
    by_key: dict[str, list[tuple[str, dict]]] = {}
    other: list[tuple[str, dict]] = []
    for folder in folders:
        if folder.comparison is None:
            continue
        for row in folder.comparison.to_dict("records"):
            key = published_key(row.get("quantity", ""))
            if key in PUBLISHED:
                by_key.setdefault(key, []).append((folder.name, row))
            else:
                other.append((folder.name, row))
    return by_key, other


def key_status(rows: list[tuple[str, dict]]) -> str:
    """``pass`` if every row passes, ``miss`` if any misses, ``not yet reproduced`` if none.

    Examples
    --------
    >>> key_status([("a", {"status": "pass"}), ("b", {"status": "miss"})]), key_status([])
    ('miss', 'not yet reproduced')
    """
    if not rows:
        return "not yet reproduced"
    return "pass" if all(str(r.get("status")) == "pass" for _, r in rows) else "miss"


def images_for_figure(folder: StudyFolder, number: int) -> tuple[list[str], str]:
    """The study's PNGs that show paper figure ``number``, and how they were matched.

    Matching, in order: the study's ``paper_figures`` mapping (figure stem -> ``"Fig. N"``);
    figure number in the file name; a ``notes.md`` paragraph that names both the figure and the
    file; the study's only PNG; otherwise all its PNGs.
    """
    mapped = [
        im
        for im in folder.images
        if number in parse_figures(str(folder.paper_figures.get(Path(im).stem, "")))
    ]
    if mapped:
        return mapped, "the study's paper_figures"
    named = [im for im in folder.images if number in figure_numbers_in_name(im)]
    if named:
        return named, "file name"
    if folder.notes:
        found = []
        for para in re.split(r"\n\s*\n|\n(?=#)", folder.notes):
            if number in parse_figures(para):
                found += [im for im in folder.images if im in para and im not in found]
        if found:
            return found, "notes.md"
    if len(folder.images) <= 1:
        return list(folder.images), "only figure"
    return list(folder.images), "all figures of the study (none is labelled with this number)"


def notes_for_figure(folder: StudyFolder, number: int) -> str | None:
    """The ``notes.md`` paragraphs that mention figure ``number`` (whole notes if none do)."""
    if not folder.notes:
        return None
    paras = [p for p in re.split(r"\n\s*\n", folder.notes) if number in parse_figures(p)]
    return "\n\n".join(paras) if paras else folder.notes


# ---------------------------------------------------------------------------- rendering


def markdown_table(rows: list[dict], columns: list[str]) -> str:
    """Rows of cell texts as a Markdown pipe table (:meth:`pandas.DataFrame.to_markdown`).

    Parameters
    ----------
    rows : list of dict
        Cell texts by column, already formatted and made table-safe (:func:`md_cell`); they
        are not re-parsed as numbers.
    columns : list of str
        Column headers, in order.

    Examples
    --------
    >>> print(markdown_table([{"a": "1.50", "b": md_cell("x|y")}], ["a", "b"]))
    | a    | b    |
    |:-----|:-----|
    | 1.50 | x\\|y |
    """
    frame = pd.DataFrame(rows, columns=columns).fillna("").astype(str)
    return frame.to_markdown(index=False, disable_numparse=True)


PUBLISHED_COLUMNS = [
    "key",
    "quantity",
    "paper",
    "ours",
    "rel. error",
    "tolerance",
    "status",
    "study",
    "note",
]


def published_cells(key: str, study: str | None, row: dict | None) -> dict:
    """The cells of one published-numbers row (``not yet reproduced`` without a row)."""
    pub = PUBLISHED[key]
    if row is None:
        return {
            "key": f"`{key}`",
            "quantity": md_cell(pub.description),
            "paper": pub.text,
            "ours": "-",
            "rel. error": "-",
            "tolerance": "-",
            "status": "not yet reproduced",
            "study": "-",
            "note": "no study's paper_comparison.csv has this key yet",
        }
    return {
        "key": f"`{key}`",
        "quantity": md_cell(pub.description),
        "paper": pub.text,
        "ours": fmt_number(row.get("ours")),
        "rel. error": fmt_number(row.get("rel_error"), 3),
        "tolerance": fmt_number(row.get("tolerance"), 3),
        "status": md_cell(row.get("status", "")),
        "study": str(study),
        "note": md_cell(row.get("note", "")),
    }


def render_published(by_key: dict) -> str:
    """The paper | ours | rel. error | tolerance | status | note tables, by section."""
    parts = []
    for i, (title, _) in enumerate(SECTIONS):
        keys = [k for k in PUBLISHED if section_of(k) == i]
        rows = []
        for key in keys:
            found = by_key.get(key, [])
            rows += [published_cells(key, s, r) for s, r in found] or [
                published_cells(key, None, None)
            ]
        done = sum(1 for k in keys if by_key.get(k))
        parts.append(
            f"### {title}\n\n{done} of {len(keys)} numbers have a comparison row.\n\n"
            + markdown_table(rows, PUBLISHED_COLUMNS)
        )
    return "\n\n".join(parts)


def render_other(other: list) -> str:
    """Comparison rows that do not name a published key (checks beyond the printed numbers)."""
    if not other:
        return "None."
    rows = [
        {
            "study": study,
            "quantity": md_cell(r.get("quantity")),
            "paper": fmt_number(r.get("paper")),
            "ours": fmt_number(r.get("ours")),
            "rel. error": fmt_number(r.get("rel_error"), 3),
            "tolerance": fmt_number(r.get("tolerance"), 3),
            "status": md_cell(r.get("status")),
            "note": md_cell(r.get("note")),
        }
        for study, r in other
    ]
    return markdown_table(
        rows, ["study", "quantity", "paper", "ours", "rel. error", "tolerance", "status", "note"]
    )


def render_overview(folders: list[StudyFolder], by_key: dict) -> str:
    """Counts of reproduced / missed / pending numbers and figures, and the study index."""
    status = {k: key_status(by_key.get(k, [])) for k in PUBLISHED}
    counts = {
        s: sum(1 for v in status.values() if v == s) for s in ("pass", "miss", "not yet reproduced")
    }
    covered = sorted({n for f in folders for n in f.figures if n in FIGURES})
    missing_figs = [n for n in FIGURES if n not in covered]
    unexplained = [
        (s, r)
        for rows in by_key.values()
        for s, r in rows
        if str(r.get("status")) != "pass" and not str(r.get("note", "")).strip()
    ]
    lines = [
        f"- Published numbers: {len(PUBLISHED)}. Within tolerance in every study that computes "
        f"them: **{counts['pass']}**; missed in at least one study (each miss explained in its "
        f"note): **{counts['miss']}**; not yet reproduced by any study: "
        f"**{counts['not yet reproduced']}**.",
        f"- Paper figures 5-14 with a counterpart here: "
        f"{', '.join(map(str, covered)) or 'none'}; not yet: "
        f"{', '.join(map(str, missing_figs)) or 'none'}.",
    ]
    if unexplained:
        lines.append(
            "- Misses without an explanation (a defect of the study that wrote them): "
            + "; ".join(f"{s}: {md_cell(r.get('quantity'))}" for s, r in unexplained)
        )
    index = []
    for f in folders:
        comp = "-"
        if f.comparison is not None:
            st = f.comparison["status"].astype(str)
            comp = f"{len(st)} ({int((st == 'pass').sum())} / {int((st == 'miss').sum())})"
        index.append(
            {
                "study": f"[{f.name}]({f.name}/)",
                "kind": f.kind,
                "title": md_cell(f.title),
                "reproduces": md_cell(f.reproduces or "- (beyond the paper)"),
                "comparison rows (pass / miss)": comp,
            }
        )
    table = markdown_table(
        index, ["study", "kind", "title", "reproduces", "comparison rows (pass / miss)"]
    )
    return "\n".join(lines) + "\n\n" + table


def render_misses(by_key: dict) -> str:
    """Every miss with its explanation, so a reader sees what was not reproduced and why."""
    lines = []
    for key, rows in by_key.items():
        for study, r in rows:
            if str(r.get("status")) != "pass":
                lines.append(
                    f"- `{key}` ({study}): paper {PUBLISHED[key].text}, ours "
                    f"{fmt_number(r.get('ours'))}. {md_cell(r.get('note') or 'no note')}"
                )
    return "\n".join(lines) or "No published number is missed by any study that computes it."


def render_figures(folders: list[StudyFolder]) -> str:
    """One subsection per paper figure 5-14: caption, claim, our figure(s) and notes."""
    parts = []
    for number, (caption, claim) in FIGURES.items():
        block = [f"### Figure {number}: {caption}", "", f"*Paper's text:* {claim}", ""]
        studies = [f for f in folders if number in f.figures]
        if not studies:
            block.append(
                "**Not yet reproduced**: no results folder declares `reproduces:` "
                f"with Fig. {number}."
            )
        for f in studies:
            images, how = images_for_figure(f, number)
            block.append(
                f"Ours: study [`{f.name}`]({f.name}/) ({md_cell(f.title)}; "
                f"reproduces {md_cell(f.reproduces)})."
            )
            block.append("")
            if not images:
                block.append("The study wrote no PNG.")
            for im in images:
                csv = Path(im).with_suffix(".csv").name
                data = (
                    f" Numbers plotted: [{f.name}/{csv}]({f.name}/{csv})."
                    if (f.path / csv).is_file()
                    else ""
                )
                block.append(f"![Fig. {number} ({f.name}/{im})]({f.name}/{im})")
                block.append("")
                block.append(f"*{f.name}/{im}* (matched by {how}).{data}")
                block.append("")
            notes = notes_for_figure(f, number)
            block.append(quote(notes) if notes else "*(the study wrote no notes.md)*")
            block.append("")
        parts.append("\n".join(block).rstrip())
    return "\n\n".join(parts)


def render_inputs(folders: list[StudyFolder], pump_file: Path | None) -> str:
    """The inferred inputs (calibration summary) and the pump file's provenance block."""
    parts = []
    cal = next((f for f in folders if f.kind == "calibrate"), None)
    if cal is None:
        parts.append("No calibration results yet (no results folder of kind `calibrate`).")
    else:
        s = cal.summary
        err = s.get("layout_std_error", {})
        rows = []
        meaning = {
            "a_m": "height of springs 1-4 (m, z up from the CoM)",
            "h_m": "height of the shockloop (m)",
            "c_m": "x offset of the pattern (m)",
            "p_m": "half side of the spring rectangle in x (m)",
            "q_m": "half side of the spring rectangle in y (m)",
        }
        for k, v in s.get("layout", {}).items():
            rows.append(
                {
                    "input": k,
                    "value": fmt_number(v),
                    "1-sigma": fmt_number(err.get(k), 2),
                    "meaning": meaning.get(k, ""),
                }
            )
        extra = (
            ("Ixx", "Ixx (kg m^2): printed 0.10618 is a typo"),
            ("crank_radius_m", "crank radius R (m)"),
            ("F1_N", "first-harmonic piston force m_r R Omega^2 (N)"),
            ("crank_radius_interval_m", "R consistent with the published energies (m)"),
            ("reading", "how the published energies read (rounded or truncated)"),
        )
        for k, what in extra:
            if k in s:
                v = s[k]
                shown = (
                    ", ".join(fmt_number(x) for x in v) if isinstance(v, list) else fmt_number(v)
                )
                rows.append(
                    {
                        "input": k,
                        "value": shown,
                        "1-sigma": fmt_number(err.get(k), 2),
                        "meaning": what,
                    }
                )
        parts.append(
            f"From [`{cal.name}/summary.json`]({cal.name}/summary.json) "
            f"({md_cell(cal.title)}):\n\n"
            + markdown_table(rows, ["input", "value", "1-sigma", "meaning"])
        )
        if cal.notes:
            parts.append("Its notes:\n\n" + quote(cal.notes))
    if pump_file is not None and pump_file.is_file():
        data = load_yaml_text(pump_file.read_text(encoding="utf-8")) or {}
        prov = data.get("provenance", {}) if isinstance(data, dict) else {}
        lines = [f"- **{md_cell(k)}**: {md_cell(v)}" for k, v in prov.items()]
        parts.append(
            f"Provenance block of the baseline pump file "
            f"(`studies/pumps/{pump_file.name}`):\n\n" + ("\n".join(lines) or "(none)")
        )
    return "\n\n".join(parts)


def render_optimum(summary: dict) -> str:
    """A one-paragraph digest of an ``optimum`` summary block (empty when there is none).

    Examples
    --------
    >>> render_optimum({"optimum": {"variables": {"suspension.kzz": 18700.0}, "objective": 0.24453,
    ...     "status": "Solve_Succeeded", "success": True,
    ...     "active_bounds": [{"variable": "suspension.kzz", "bound": "upper"}]}})
    'Optimum: objective 0.24453 with suspension.kzz = 18700; status Solve_Succeeded, success True; active bounds: suspension.kzz at its upper bound.'
    >>> render_optimum({})
    ''
    """
    opt = summary.get("optimum")
    if not isinstance(opt, dict):
        return ""
    variables = ", ".join(f"{k} = {fmt_number(v)}" for k, v in opt.get("variables", {}).items())
    bounds = ", ".join(
        f"{b.get('variable')} at its {b.get('bound')} bound"
        for b in opt.get("active_bounds", [])
        if isinstance(b, dict)
    )
    no_effect = ", ".join(map(str, opt.get("no_effect", [])))
    return (
        f"Optimum: objective {fmt_number(opt.get('objective'))} with {variables or '-'}; "
        f"status {opt.get('status')}, success {opt.get('success')}"
        + (f"; active bounds: {bounds}" if bounds else "")
        + (f"; no effect: {no_effect}" if no_effect else "")
        + "."
    )


def render_beyond(folders: list[StudyFolder]) -> str:
    """Studies without a paper counterpart (no ``reproduces:``), with their conclusions."""
    beyond = [f for f in folders if not f.reproduces]
    if not beyond:
        return "None yet."
    parts = []
    for f in beyond:
        block = [f"### {md_cell(f.title)} (`{f.name}`, kind {f.kind})", ""]
        if f.description:
            block += [md_cell(f.description), ""]
        digest = render_optimum(f.summary)
        if digest:
            block += [digest, ""]
        block += [f"![{f.name}/{im}]({f.name}/{im})\n" for im in f.images]
        block.append(quote(f.notes) if f.notes else "*(the study wrote no notes.md)*")
        parts.append("\n".join(block))
    return "\n\n".join(parts)


def render_study_notes(folders: list[StudyFolder]) -> str:
    """The full ``notes.md`` of every reproduction study (folded), for what the sections above
    quote only in part (verification, grids, conventions)."""
    parts = []
    for f in folders:
        if f.reproduces and f.notes:
            parts.append(
                f"<details><summary>{md_cell(f.name)}: {md_cell(f.title)}</summary>\n\n"
                f"{quote(f.notes)}\n\n</details>"
            )
    return "\n\n".join(parts) or "None yet."


def build_report(results_dir, studies_dir=None) -> str:
    """The text of ``report.md`` for a results folder.

    Parameters
    ----------
    results_dir : path-like
        The ``results/`` folder.
    studies_dir : path-like, optional
        The ``studies/`` folder (for ``reproduces:`` where a summary lacks it, and the
        baseline pump's provenance); default ``results_dir/../studies``.

    Returns
    -------
    str
        Markdown.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     text = build_report(d)
    >>> "not yet reproduced" in text and "### Figure 14" in text
    True
    """
    results_dir = Path(results_dir)
    studies_dir = Path(studies_dir) if studies_dir is not None else results_dir.parent / "studies"
    folders = load_folders(results_dir, studies_dir) if results_dir.is_dir() else []
    by_key, other = gather_rows(folders)
    pump = studies_dir / "pumps" / "baseline.yaml"
    sections = [
        "# Reproduction report: dynamics of a single-cylinder hermetic reciprocating compressor",
        "Generated by `casadi-model report` from the results folders beside this file; do not "
        "edit by hand (`make reproduce` rebuilds it). It opens with what the studies conclude "
        "for a designer (every number from a results folder, each with its study link), then "
        "compares the paper with ours. Every comparison row comes from a study's "
        "`paper_comparison.csv`; `rel. error` and `tolerance` are relative unless the note says "
        "*absolute*. The default tolerance is half a unit of the paper's last printed digit. "
        'Citations "FINDINGS.md s.N" refer to section N of '
        "[docs/FINDINGS.md](../docs/FINDINGS.md), the lab notebook on what the paper does not "
        "say; every inferred value is re-derived by a study here.",
        "## Design conclusions\n\n"
        + (
            render_conclusions({f.name: f.result for f in folders})
            or "No optimisation results yet."
        ),
        "## Overview\n\n" + render_overview(folders, by_key),
        "## What is not reproduced, and why\n\n"
        + render_misses(by_key)
        + (
            "\n\nNumbers listed as *not yet reproduced* below have no study row yet (their "
            "studies have not landed)."
            if any(key not in by_key for key in PUBLISHED)
            else ""
        ),
        "## Every published number\n\n" + render_published(by_key),
        "## Other comparisons (checks that are not printed numbers)\n\n" + render_other(other),
        "## Figures 5-14\n\n" + render_figures(folders),
        "## Inferred inputs and their provenance\n\n" + render_inputs(folders, pump),
        "## Beyond the paper\n\n" + render_beyond(folders),
        "## Full notes of the reproduction studies\n\n" + render_study_notes(folders),
    ]
    return "\n\n".join(sections).rstrip() + "\n"


# ---------------------------------------------------------------------------- metadata


def digest_files(root: Path, paths) -> str:
    """sha256 over ``(relative path, content)`` of the given files, in sorted order.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = (Path(d) / "a.txt").write_text("x")
    ...     digest_files(Path(d), [Path(d) / "a.txt"])[:12]
    '6d85f3faa10a'
    """
    h = hashlib.sha256()
    for p in sorted(Path(x) for x in paths):
        h.update(str(p.relative_to(root)).replace(os.sep, "/").encode() + b"\0")
        h.update(hashlib.sha256(p.read_bytes()).digest())
    return h.hexdigest()


def result_files(results_dir: Path) -> list[Path]:
    """The files whose content the results digest covers (not the report's own outputs)."""
    results_dir = Path(results_dir)
    out = []
    for p in results_dir.rglob("*"):
        rel = p.relative_to(results_dir).parts
        if (
            p.is_file()
            and not any(part.startswith(".") for part in rel)
            and not (len(rel) == 1 and rel[0] in GENERATED)
        ):
            out.append(p)
    return out


def source_files(root: Path) -> list[Path]:
    """The files results depend on: the package, study and pump files, pyproject.toml."""
    root = Path(root)
    files = list((root / "casadi_model").rglob("*.py")) + list((root / "studies").rglob("*.yaml"))
    files += [root / "pyproject.toml"] if (root / "pyproject.toml").is_file() else []
    return [p for p in files if "__pycache__" not in p.parts]


def ipopt_version() -> str | None:
    """IPOPT version of the library bundled with casadi (from its file name)."""
    spec = importlib.util.find_spec("casadi")
    for where in (spec.submodule_search_locations or []) if spec else []:
        versions = [
            m.group(1)
            for p in Path(where).glob("libipopt*")
            if (
                m := re.search(r"libipopt\.(?:so|dylib)\.(\d+\.\d+\.\d+)", p.name)
                or re.search(r"libipopt[-.](\d+\.\d+\.\d+)", p.name)
            )
        ]
        if versions:
            return max(versions)
    return None


def versions() -> dict:
    """Python, IPOPT and the package versions."""
    out = {"python": platform.python_version(), "ipopt": ipopt_version()}
    for dist in PACKAGES:
        try:
            out[dist] = importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            out[dist] = None
    return out


def git_state(root: Path) -> tuple[str | None, bool | None]:
    """``(HEAD commit, sources differ from it)`` or ``(None, None)`` outside a git work tree."""
    try:
        head = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            [
                "git",
                "-C",
                str(root),
                "status",
                "--porcelain",
                "--",
                "casadi_model",
                "studies",
                "pyproject.toml",
            ],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return None, None
    return head, bool(dirty)


def build_metadata(
    results_dir, root=None, previous: dict | None = None, today: str | None = None
) -> dict:
    """The content of ``metadata.json`` (see the module docstring for the date policy).

    Parameters
    ----------
    results_dir : path-like
        The ``results/`` folder.
    root : path-like, optional
        Project root (default ``results_dir/..``).
    previous : dict, optional
        The earlier ``metadata.json``; its date and commit are kept while the digests agree.
    today : str, optional
        ISO date to record when the results changed (default: today, UTC).

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     first = build_metadata(d, today="2026-01-01")
    ...     again = build_metadata(d, previous=first, today="2026-02-02")
    >>> again["date"], again == first
    ('2026-01-01', True)
    """
    results_dir = Path(results_dir)
    root = Path(root) if root is not None else results_dir.parent
    previous = previous or {}
    results_digest = digest_files(results_dir, result_files(results_dir))
    sources_digest = digest_files(root, source_files(root))
    if previous.get("sources_sha256") == sources_digest and "git_commit" in previous:
        commit, dirty = previous["git_commit"], previous.get("git_sources_modified")
    else:
        commit, dirty = git_state(root)
    same = previous.get("results_sha256") == results_digest and previous.get("date")
    date = previous["date"] if same else (today or _dt.datetime.now(_dt.UTC).date().isoformat())
    studies = {}
    for folder in (
        sorted(p for p in results_dir.iterdir() if p.is_dir() and not p.name.startswith("."))
        if results_dir.is_dir()
        else []
    ):
        studies[folder.name] = digest_files(folder, result_files(folder))
    return {
        "generated_by": "casadi-model report",
        "date": date,
        "date_policy": "UTC date on which results_sha256 last changed (a rerun that reproduces "
        "the same results keeps it)",
        "git_commit": commit,
        "git_sources_modified": dirty,
        "git_policy": "HEAD when sources_sha256 last changed; git_sources_modified tells whether "
        "the sources then differed from that commit (results are generated before "
        "they are committed)",
        "sources_sha256": sources_digest,
        "results_sha256": results_digest,
        "versions": versions(),
        "platform": {"system": platform.system(), "machine": platform.machine()},
        "studies_sha256": studies,
    }


# ---------------------------------------------------------------------------- writing


def committed_metadata(meta_path: Path) -> dict | None:
    """``metadata.json`` as committed at git HEAD (after ``make clean-results``), if any."""
    meta_path = Path(meta_path).resolve()
    try:
        top = subprocess.run(
            ["git", "-C", str(meta_path.parent.parent), "rev-parse", "--show-toplevel"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        rel = meta_path.relative_to(Path(top).resolve()).as_posix()
        text = subprocess.run(
            ["git", "-C", top, "show", f"HEAD:{rel}"], capture_output=True, text=True, check=True
        ).stdout
        data = json.loads(text)
    except (OSError, ValueError, subprocess.CalledProcessError):
        return None
    return data if isinstance(data, dict) else None


def write_report(results_dir="results", studies_dir=None) -> list[Path]:
    """Build and write ``report.md`` and ``metadata.json`` into ``results_dir``.

    Returns
    -------
    list of Path
        The two files written.
    """
    results_dir = Path(results_dir)
    results_dir.mkdir(parents=True, exist_ok=True)
    report = results_dir / "report.md"
    atomic_write_text(report, build_report(results_dir, studies_dir))
    meta_path = results_dir / "metadata.json"
    previous = _read_json(meta_path) if meta_path.is_file() else committed_metadata(meta_path)
    meta = build_metadata(results_dir, previous=previous)
    atomic_write_text(meta_path, json.dumps(meta, indent=2) + "\n")
    return [report, meta_path]


def studies_for(artefact: str, studies_dir) -> list[str]:
    """Study names whose ``reproduces:`` names ``artefact`` (``fig7``, ``table2``).

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = (Path(d) / "sweep.yaml").write_text("reproduces: Figs. 7-9\\n")
    ...     studies_for("fig8", d), studies_for("fig10", d)
    (['sweep'], [])
    """
    m = re.fullmatch(r"(fig|table)0*(\d+)", artefact.lower())
    if not m:
        raise ValueError(f"{artefact!r}: expected figN or tableN")
    number = int(m.group(2))
    out = []
    for path in sorted(Path(studies_dir).glob("*.yaml")):
        text = _study_file_fields(Path(studies_dir), path.stem).get("reproduces") or ""
        hit = (
            number in parse_figures(text)
            if m.group(1) == "fig"
            else re.search(rf"\bTable\s*{number}\b", text, re.IGNORECASE)
        )
        if hit:
            out.append(path.stem)
    return out
