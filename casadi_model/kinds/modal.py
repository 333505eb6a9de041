"""The keys of ``kind: modal`` (JSON Schema of its settings; run by :mod:`casadi_model.studies.modal`)."""

from __future__ import annotations

SETTINGS: dict = {}
REQUIRED: list = []
