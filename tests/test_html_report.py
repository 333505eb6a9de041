"""The HTML report: self-contained, built from the committed results, figures with their data.

* The committed ``results/report.html`` is the one the committed results give, compared by
  its data (each figure's JSON, :func:`casadi_model.golden.compare_html`), not its bytes.
* It is self-contained: plotly.js embedded once, no tag loads anything (no ``src=``, no
  stylesheet link), at most 20 MB; every results folder has its section.
* The interactive figures keep what the static ones promise: sweeps decimated with every
  resonance row and every peak kept exactly, rpm beside rad/s in the hover, the modes' rigid
  motion ``t + theta x r``, a generic figure for a kind nobody taught the module.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from casadi_model import golden, interactive
from casadi_model.interactive import modal as imodal
from casadi_model.report import html as rhtml
from casadi_model.report import load_folder, load_folders
from casadi_model.results import StudyResult

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "results"
COMMITTED = RESULTS / "report.html"


@pytest.fixture(scope="module")
def built() -> str:
    return rhtml.build_html_report(RESULTS, ROOT / "studies")


def test_committed_report_html_is_what_the_results_give(built):
    diffs = golden.compare_html(built, COMMITTED.read_text(encoding="utf-8"), 1e-7, "report.html")
    assert not diffs, "results/report.html is stale (run make report):\n" + "\n".join(
        map(str, diffs[:10])
    )


def test_report_html_is_self_contained(built):
    assert len(built.encode()) <= 20 * 2**20
    assert len(re.findall(r"\* plotly\.js v\d", built)) == 1, "plotly.js embedded exactly once"
    tags = re.findall(r"<(?:script|link|img|iframe|source|video|audio)\b[^>]*>", built)
    loading = [t for t in tags if re.search(r"\b(src|href)\s*=", t)]
    assert not loading, loading[:3]
    assert "cdn.plot.ly" not in rhtml.page_text(built)


def test_every_study_has_a_section_with_its_figures(built):
    figures = rhtml.read_figures(built[: len(built) // 1])
    for folder in load_folders(RESULTS, ROOT / "studies"):
        assert f'id="study-{rhtml.anchor(folder.name)}"' in built, folder.name
    drawn = {study for study, _ in figures}
    for study in ("sweep_baseline", "baseline_modal", "start_stop", "tolerance_baseline"):
        assert study in drawn, study
    for key, spec in figures.items():
        assert spec["data"], key
        assert spec["layout"]["title"]["text"], key


def test_report_html_follows_report_md_order(built):
    headings = re.findall(r'<h2 id="([^"]+)"', built)
    order = ["design-conclusions", "overview", "every-published-number", "studies"]
    assert [h for h in headings if h in order] == order


def _sweep_frame(n: int = 60_001) -> pd.DataFrame:
    omega = np.linspace(1.0, 400.0, n)
    amp = 1e-4 / np.abs(1 - (omega / 150.0) ** 2) + 1e-6 * np.sin(omega)
    resonance = np.zeros(n, dtype=int)
    k = int(np.argmin(np.abs(omega - 150.0)))
    amp[k], resonance[k] = np.inf, 1
    return pd.DataFrame(
        {"variant": "a", "omega_rad_s": omega, "x_amp_m": amp, "resonance": resonance}
    )


def test_sweep_decimation_keeps_resonances_and_peaks():
    frame = _sweep_frame()
    natural = pd.DataFrame(
        {
            "variant": ["a"],
            "mode": [1],
            "omega_rad_s": [150.0],
            "dominant_dof": ["x"],
            "driven": [1],
        }
    )
    summary = {"kind": "sweep", "title": "t", "harmonics": [1, 2]}
    spec = interactive.figures(summary, {"sweep": frame, "natural_frequencies": natural})[
        "x_amplitude"
    ]()
    curve = spec["data"][0]
    x = np.array(curve["x"])
    assert len(x) < len(frame) / 10
    k = int(np.flatnonzero(frame["resonance"].to_numpy())[0])
    assert frame["omega_rad_s"][k] in x, "the resonance row is kept exactly"
    i = list(x).index(frame["omega_rad_s"][k])
    assert curve["y"][i] is None or not math.isfinite(curve["y"][i])
    finite_y = np.array([v for v in curve["y"] if v is not None and math.isfinite(v)])
    amp = frame["x_amp_m"].to_numpy()
    peak = amp[np.isfinite(amp)].max()
    assert finite_y.max() == float(f"{peak:.7g}"), "the highest finite point is kept (7 digits)"
    np.testing.assert_allclose(curve["customdata"], x * 60 / (2 * np.pi), atol=5e-4)
    assert "rpm" in curve["hovertemplate"] and "rad/s" in curve["hovertemplate"]
    marks = [t for t in spec["data"] if str(t.get("name", "")).startswith("resonance")]
    assert [m["x"] for m in marks] == [[150.0], [75.0]], "harmonic 2 excites at omega / 2"


def test_mode_shape_frames_move_the_box_rigidly():
    """Each frame's box corners are the rest corners plus ``s * (t + theta x r)``."""
    modes = pd.DataFrame(
        {
            "mode": [1],
            "omega_rad_s": [70.0],
            "dominant_dof": ["thy"],
            "phi_x": [0.2],
            "phi_y": [0.0],
            "phi_z": [-0.05],
            "phi_thx": [0.0],
            "phi_thy": [4.9],
            "phi_thz": [0.3],
        }
    )
    springs = [
        {"name": f"s{i}", "position": p, "axis": [0.0, 0.0, 1.0]}
        for i, p in enumerate([[0.05, 0.04, -0.03], [-0.05, 0.04, -0.03], [0.0, -0.04, 0.02]])
    ]
    spec = imodal.mode_shapes_figure({"title": "t"}, modes, springs).to_dict()
    corners = imodal.box_corners(springs)
    phi = modes.iloc[0][[f"phi_{d}" for d in imodal.DOF]].to_numpy(float)
    u = np.cross(phi[3:], corners) + phi[:3]  # independent of rigid_displacement
    rest = np.array([[p for p in xyz if p is not None] for xyz in _edges(spec["frames"][0])])
    peak = np.array([[p for p in xyz if p is not None] for xyz in _edges(spec["frames"][3])])
    moved = peak - rest
    scale = np.linalg.norm(moved) / np.linalg.norm(_corner_motion(u, spec["frames"][0]))
    # coordinates are written to 6 significant digits (about 1e-7 m here)
    np.testing.assert_allclose(moved, scale * _corner_motion(u, spec["frames"][0]), atol=1e-6)
    assert np.abs(moved).max() > 1e-3
    assert len(spec["frames"]) == imodal.PHASES
    assert spec["layout"]["sliders"][0]["steps"][0]["label"] == "1 (thy)"


def _edges(frame_spec):
    body = frame_spec["data"][0]
    return [body["x"], body["y"], body["z"]]


def _corner_motion(u, frame_spec):
    """The corner displacement ``u`` laid out as the box's edge list (x, y, z rows)."""
    rows = [[], [], []]
    for i, j in imodal.EDGES:
        for k in (i, j):
            for axis in range(3):
                rows[axis].append(u[k][axis])
    return np.array(rows)


def test_a_kind_nobody_knows_still_gets_figures():
    tables = {
        "response": pd.DataFrame(
            {"f_Hz": np.arange(20.0), "accelerance_m_s2_N": np.arange(20.0) ** 2}
        ),
        "labels": pd.DataFrame({"name": ["a", "b"], "value_N": [1.0, 2.0]}),
    }
    makers = interactive.figures({"kind": "frf_new", "title": "New"}, tables)
    assert set(makers) == {"response", "labels"}
    spec = makers["response"]()
    assert spec["data"][0]["y"] == [float(v) for v in np.arange(20.0) ** 2]
    assert spec["layout"]["xaxis"]["title"]["text"] == "f_Hz (Hz)"


def test_study_result_figure_with_the_plotly_backend():
    result = StudyResult.load(RESULTS / "sweep_baseline")
    fig = result.figure("x_amplitude", backend="plotly")
    assert type(fig).__name__ == "Figure" and fig.layout.title.text.startswith(
        result.summary["title"]
    )
    assert "x_amplitude" in result.plotly_figure_names()
    with pytest.raises(ValueError, match="backend"):
        result.figure("x_amplitude", backend="bokeh")
    with pytest.raises(KeyError, match="no interactive figure"):
        result.figure("nothing", backend="plotly")


def test_study_page_is_one_self_contained_section():
    folder = load_folder(RESULTS / "sweep_baseline", ROOT / "studies")
    page = rhtml.build_study_page(folder, rhtml.study_figures(folder, ROOT / "studies"))
    assert len(re.findall(r"\* plotly\.js v\d", page)) == 1
    figures = rhtml.read_figures(page)
    assert {s for s, _ in figures} == {"sweep_baseline"} and len(figures) == 5
    assert json.loads(json.dumps(figures[("sweep_baseline", "x_amplitude")]))["data"]


def test_frf_and_update_studies_get_their_figures():
    """One FRF figure per input (Hz with rad/s and rpm in the hover); the updating study's
    frequencies measured / initial / updated, every bar the table's number."""
    frf = StudyResult.load(RESULTS / "tap_test_frf")
    makers = interactive.figures(frf.summary, dict(frf.tables))
    inputs = sorted(set(frf.tables["frf"]["input"]))
    assert [n for n in makers if n.startswith("frf_")] == [f"frf_{i}" for i in inputs]
    spec = makers[f"frf_{inputs[0]}"]()
    assert len(spec["data"]) == frf.tables["frf"].query("input == @inputs[0]")["sensor"].nunique()
    assert "rad/s" in spec["data"][0]["hovertemplate"] and "rpm" in spec["data"][0]["hovertemplate"]
    assert spec["layout"]["yaxis"]["type"] == "log"
    update = StudyResult.load(RESULTS / "update_tap_test")
    bars = interactive.figures(update.summary, dict(update.tables))["frequency_errors"]()
    corr = update.tables["correlation"]
    assert bars["data"][2]["y"] == [float(f"{v:.7g}") for v in corr["f_updated_Hz"]]
