"""Shared fixtures: paths of the shipped study files, read through one helper."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")  # the package selects no backend; the CLI and the tests choose Agg

ROOT = Path(__file__).resolve().parents[1]
STUDIES = ROOT / "studies"


def study_path(name: str) -> Path:
    """Path of a shipped study or pump file (``"baseline_modal"``, ``"pumps/baseline"``)."""
    return STUDIES / f"{name}.yaml"


@pytest.fixture(scope="session")
def baseline_pump():
    from casadi_model.loader import load_pump

    return load_pump(study_path("pumps/baseline"))
