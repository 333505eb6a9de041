"""Figures are deterministic: the same figure drawn twice is byte-identical, so a rerun of
``make reproduce`` leaves ``git status`` clean.

Two figures of different types, from two studies of the foundation (the modal bar chart and the
calibration residual chart), each drawn twice as PNG and twice as SVG (fixed metadata, fixed
SVG hash salt), and the PNG compared with the committed one in ``results/``.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from casadi_model.loader import load_study
from casadi_model.studies import run_study

ROOT = Path(__file__).resolve().parents[1]
FIGURES = [("baseline_modal", "frequencies"), ("calibrate", "residuals")]


@pytest.fixture(scope="module")
def drawn(tmp_path_factory):
    """Each figure drawn twice in PNG and twice in SVG: ``{(study, fig, suffix): [a, b]}``."""
    out = {}
    for study_name, fig in FIGURES:
        path = ROOT / "studies" / f"{study_name}.yaml"
        if not path.is_file():
            pytest.fail(f"studies/{study_name}.yaml is missing: the figure test needs it")
        result = run_study(load_study(path))
        assert fig in result.figures, f"{study_name} no longer draws {fig!r}"
        folder = tmp_path_factory.mktemp(study_name)
        for suffix in (".png", ".svg"):
            paths = [folder / f"{fig}_{k}{suffix}" for k in (1, 2)]
            for p in paths:
                result.figures[fig](p)
            out[(study_name, fig, suffix)] = paths
    return out


@pytest.mark.parametrize("study_name,fig", FIGURES)
@pytest.mark.parametrize("suffix", [".png", ".svg"])
def test_same_figure_twice_is_byte_identical(drawn, study_name, fig, suffix):
    first, second = drawn[(study_name, fig, suffix)]
    assert first.stat().st_size > 1000
    assert first.read_bytes() == second.read_bytes(), f"{study_name}/{fig}{suffix} differs"


@pytest.mark.parametrize("study_name,fig", FIGURES)
def test_svg_has_no_date(drawn, study_name, fig):
    text = drawn[(study_name, fig, ".svg")][0].read_text(encoding="utf-8")
    assert "<dc:date>" not in text


@pytest.mark.parametrize("study_name,fig", FIGURES)
def test_png_equals_the_committed_one(drawn, study_name, fig):
    committed = ROOT / "results" / study_name / f"{fig}.png"
    if not committed.is_file():
        pytest.skip(f"results/{study_name}/{fig}.png is not committed yet")
    assert drawn[(study_name, fig, ".png")][0].read_bytes() == committed.read_bytes(), (
        f"results/{study_name}/{fig}.png differs from a fresh drawing (run `make golden`?)")
