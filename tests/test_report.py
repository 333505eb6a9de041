"""The report: built from ``results/`` only, honest about what is and is not reproduced.

* It builds from the committed ``results/``; every key of ``casadi_model.paper.PUBLISHED`` has a
  row, either each study's comparison row or "not yet reproduced"; every figure 5-14 has a
  section, and every image and file it links to exists.
* The committed ``results/report.md`` and ``results/metadata.json`` are the ones the committed
  results give (``make reproduce`` or ``make report`` was run after the last results change).
* On a small synthetic results folder: rows land under their key, figures are matched by the
  ``reproduces:`` text and file names, and metadata keeps its date while the results do not
  change.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pandas as pd
import pytest

from casadi_model import report
from casadi_model.paper import PUBLISHED

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "results"
ROW = re.compile(r"^\| `([^`]+)` +\| (.*)$")


def table_rows(text: str) -> dict[str, list[list[str]]]:
    """Published-number table lines of a report, by key: the cells after the key."""
    out: dict[str, list[list[str]]] = {}
    for line in text.splitlines():
        m = ROW.match(line)
        if m:
            cells = [c.strip() for c in re.split(r"(?<!\\)\|", m.group(2))][:-1]
            out.setdefault(m.group(1), []).append(cells)
    return out


@pytest.fixture(scope="module")
def committed_report() -> str:
    return report.build_report(RESULTS, ROOT / "studies")


def test_every_published_key_has_a_row(committed_report):
    rows = table_rows(committed_report)
    folders = report.load_folders(RESULTS, ROOT / "studies")
    by_key, _ = report.gather_rows(folders)
    missing = [k for k in PUBLISHED if k not in rows]
    assert not missing, f"published numbers absent from the report: {missing}"
    for key in PUBLISHED:
        statuses = [cells[5] for cells in rows[key]]
        if key in by_key:
            assert len(rows[key]) == len(by_key[key]), key
            assert set(statuses) <= {"pass", "miss"}, (key, statuses)
        else:
            assert statuses == ["not yet reproduced"], (key, statuses)


def test_every_figure_has_a_section_and_links_resolve(committed_report):
    for number in range(5, 15):
        assert f"### Figure {number}:" in committed_report
    links = re.findall(r"\]\(([^)]+)\)", committed_report)
    assert links
    broken = [link for link in links if not (RESULTS / link).exists()]
    assert not broken, f"report links to missing files: {broken}"


def test_every_miss_is_explained(committed_report):
    folders = report.load_folders(RESULTS, ROOT / "studies")
    by_key, other = report.gather_rows(folders)
    silent = [
        (s, r["quantity"])
        for rows in by_key.values()
        for s, r in rows
        if r["status"] != "pass" and not str(r["note"]).strip()
    ]
    assert not silent, f"misses without a note: {silent}"


def test_committed_report_and_metadata_are_up_to_date(committed_report):
    if not (RESULTS / "report.md").is_file():
        pytest.fail("results/report.md is not committed: run `make reproduce`")
    assert (RESULTS / "report.md").read_text(encoding="utf-8") == committed_report, (
        "results/report.md is stale: run `make report` (or `make reproduce`) and commit it"
    )
    meta = json.loads((RESULTS / "metadata.json").read_text(encoding="utf-8"))
    again = report.build_metadata(RESULTS, ROOT, previous=meta)
    assert again["results_sha256"] == meta["results_sha256"], (
        "results/metadata.json does not describe the committed results: run `make report`"
    )
    assert set(meta["versions"]) >= {"python", "casadi", "ipopt", "numpy", "scipy", "matplotlib"}


# ---------------------------------------------------------------- synthetic results folder


def _study(
    results: Path,
    name: str,
    summary: dict,
    rows: list[dict] | None = None,
    images=(),
    notes: str | None = None,
) -> None:
    folder = results / name
    folder.mkdir(parents=True)
    (folder / "summary.json").write_text(json.dumps(summary))
    if rows is not None:
        pd.DataFrame(rows).to_csv(folder / "paper_comparison.csv", index=False)
    for im in images:
        (folder / im).write_bytes(b"\x89PNG fake")
    if notes:
        (folder / "notes.md").write_text(notes)


def test_synthetic_results(tmp_path):
    results = tmp_path / "results"
    row = {
        "quantity": "table2.baseline.f1: baseline f1 (rad/s)",
        "paper": 148.44,
        "ours": 148.4373,
        "rel_error": 1.8e-5,
        "tolerance": 3.4e-5,
        "status": "pass",
        "note": "matched by block",
    }
    miss = dict(
        row,
        quantity="table2.baseline.KE: KE (J)",
        paper=1.051,
        ours=1.2,
        status="miss",
        note="because the paper truncates",
    )
    extra = dict(row, quantity="my own check (J)")
    _study(
        results,
        "sweepy",
        {"kind": "sweep", "title": "A sweep", "reproduces": "Figs. 7-9"},
        [row, miss, extra],
        images=["fig08_thy.png", "x_amp.png"],
        notes="# Sweep\n\nFig. 7: see x_amp.png, peaks at 148 rad/s.\n\nOther text.\n",
    )
    _study(
        results,
        "mapped",
        {
            "kind": "sweep",
            "title": "Mapped",
            "reproduces": "Figs. 10-11",
            "paper_figures": {"a": "Fig. 11", "b": "none"},
        },
        images=["a.png", "b.png"],
    )
    _study(
        results,
        "opt_new",
        {
            "kind": "optimise",
            "title": "A new design question",
            "optimum": {
                "variables": {"shockloop.rx": 0.004},
                "objective": 0.19,
                "status": "Solve_Succeeded",
                "success": True,
            },
        },
        notes="Conclusion: move it.\n",
    )
    text = report.build_report(results, tmp_path / "studies")
    rows = table_rows(text)
    assert rows["table2.baseline.f1"][0][2] == "148.4373"
    assert rows["table2.baseline.KE"][0][5] == "miss"
    assert "because the paper truncates" in text.split("## Every published number")[0]
    assert rows["table2.condition1.f1"] == [
        [
            PUBLISHED["table2.condition1.f1"].description,
            "107.83",
            "-",
            "-",
            "-",
            "not yet reproduced",
            "-",
            "no study's paper_comparison.csv has this key yet",
        ]
    ]
    assert "my own check (J)" in text.split("## Other comparisons")[1]
    fig7 = text.split("### Figure 7:")[1].split("### Figure 8:")[0]
    fig8 = text.split("### Figure 8:")[1].split("### Figure 9:")[0]
    fig9 = text.split("### Figure 9:")[1].split("### Figure 10:")[0]
    assert "(sweepy/x_amp.png)" in fig7 and "fig08" not in fig7 and "peaks at 148" in fig7
    assert "(sweepy/fig08_thy.png)" in fig8 and "(sweepy/x_amp.png)" not in fig8
    assert "matched by all figures" in fig9
    fig10 = text.split("### Figure 10:")[1].split("### Figure 11:")[0]
    fig11 = text.split("### Figure 11:")[1].split("### Figure 12:")[0]
    assert "(mapped/a.png)" in fig11 and "(mapped/b.png)" not in fig11
    assert "matched by the study's paper_figures" in fig11
    assert "(mapped/a.png)" in fig10 and "(mapped/b.png)" in fig10  # no mapping for Fig. 10
    assert "Not yet reproduced" in text.split("### Figure 12:")[1]
    beyond = text.split("## Beyond the paper")[1].split("## Full notes")[0]
    assert "A new design question" in beyond and "shockloop.rx = 0.004" in beyond
    assert "Conclusion: move it." in beyond and "sweepy" not in beyond
    assert "<summary>sweepy: A sweep</summary>" in text.split("## Full notes")[1]


def test_metadata_date_moves_only_with_the_results(tmp_path):
    results = tmp_path / "results"
    _study(results, "s", {"kind": "modal"})
    first = report.build_metadata(results, tmp_path, today="2026-01-01")
    (results / "report.md").write_text("the report is not a result\n")
    same = report.build_metadata(results, tmp_path, previous=first, today="2026-03-03")
    assert same == first
    (results / "s" / "summary.json").write_text('{"kind": "modal", "x": 1}')
    changed = report.build_metadata(results, tmp_path, previous=first, today="2026-03-03")
    assert changed["date"] == "2026-03-03"
    assert changed["results_sha256"] != first["results_sha256"]
    assert changed["studies_sha256"]["s"] != first["studies_sha256"]["s"]


def test_write_report_is_atomic_and_idempotent(tmp_path):
    results = tmp_path / "results"
    _study(results, "s", {"kind": "modal", "title": "S"})
    report.write_report(results, tmp_path / "studies")
    first = {p.name: p.read_bytes() for p in results.iterdir() if p.is_file()}
    report.write_report(results, tmp_path / "studies")
    again = {p.name: p.read_bytes() for p in results.iterdir() if p.is_file()}
    assert first == again and sorted(first) == ["metadata.json", "report.html", "report.md"]
    assert not [p for p in results.iterdir() if p.name.startswith(".tmp-")]


def test_studies_for_make_targets():
    names = report.studies_for("fig7", ROOT / "studies")
    for name in names:
        text = (ROOT / "studies" / f"{name}.yaml").read_text()
        assert 7 in report.parse_figures(re.search(r"^reproduces:(.*)$", text, re.M).group(1))
    with pytest.raises(ValueError):
        report.studies_for("figure", ROOT / "studies")


def test_report_opens_with_the_design_conclusions(committed_report):
    """After one paragraph, the design conclusions, each part with its study link."""
    sections = committed_report.split("\n## ")
    assert sections[1].startswith("Design conclusions")
    head = sections[1]
    for study in (
        "opt_stiffness_physical",
        "opt_sag",
        "opt_resonance",
        "opt_position_physical",
        "opt_sensitivity",
    ):
        assert f"]({study}/)" in head, study
    assert "**The lever is Kxx" in head and "sag" in head and "resonance" in head


def test_conclusions_are_rendered_from_the_saved_numbers():
    """Change a number in a folder read back: the sentence changes with it (no model call)."""
    from casadi_model.conclusions import render_conclusions
    from casadi_model.results import StudyResult

    sag = StudyResult.load(RESULTS / "opt_sag")
    text = render_conclusions({"opt_sag": sag})
    assert f"{sag.summary['constraints']['max_sag_m'] * 1e3:.5g} mm sag limit" in text
    sag.summary["constraints"]["max_sag_m"] = 0.0031
    assert "3.1 mm sag limit" in render_conclusions({"opt_sag": sag})
    levers = StudyResult.load(RESULTS / "opt_stiffness_physical")
    table = levers.tables["levers"]
    swapped = table.copy()
    swapped["change"] = swapped["change"].str.replace("Kxx", "Kq", regex=False)
    levers.tables["levers"] = swapped
    assert "**The lever is Kq**" in render_conclusions({"opt_stiffness_physical": levers})
    assert render_conclusions({}) == ""


def test_metadata_records_every_requirement_of_the_project():
    """metadata.json's versions name each dependency of pyproject.toml (none it lacks)."""
    import tomllib

    deps = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["dependencies"]
    names = report.metadata.requirement_names(deps)
    recorded = report.metadata.versions()
    assert "PyYAML" not in recorded
    for name in names:
        assert recorded.get(name), (name, recorded)
    assert {"pint", "SALib", "pyarrow", "dask", "distributed", "ruamel.yaml"} <= set(recorded)
