"""The keys of ``kind: parametric`` (JSON Schema of its settings; run by :mod:`casadi_model.studies.parametric`)."""

from __future__ import annotations

from ..schema import VARIANTS_SCHEMA

SETTINGS = {"variants": VARIANTS_SCHEMA}
REQUIRED = ["variants"]
