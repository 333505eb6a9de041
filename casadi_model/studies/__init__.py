"""Study runners: one module per study ``kind``, each a short function config -> Result.

Each runner module defines

* ``SETTINGS``: the JSON-Schema ``properties`` of the keys its study files may set (beyond
  ``kind``, ``title``, ``reproduces``, ``description``, ``pump``);
* ``REQUIRED``: which of them are required;
* ``run(study) -> StudyResult``: pure (no file I/O);
* optionally ``check(study)``: the run-time checks of ``run`` (targets, bounds, resonance)
  without running, used by ``casadi-model check``.

Examples
--------
>>> known_kinds()[:2]
['calibrate', 'modal']
"""

from __future__ import annotations

import importlib
import importlib.util

KINDS = {
    "calibrate": "casadi_model.studies.calibrate",
    "modal": "casadi_model.studies.modal",
    "response": "casadi_model.studies.response",
    "time_history": "casadi_model.studies.time_history",
    "sweep": "casadi_model.studies.sweep",
    "parametric": "casadi_model.studies.parametric",
    "optimise": "casadi_model.studies.optimise",
    "springs": "casadi_model.studies.springs",
}


def available_kinds() -> dict[str, str]:
    """Kinds whose runner module is importable (modules land one study kind at a time)."""
    out = {}
    for kind, module in KINDS.items():
        if importlib.util.find_spec(module) is not None:
            out[kind] = module
    return out


def known_kinds() -> list[str]:
    """Names of the study kinds that can run, sorted."""
    return sorted(available_kinds())


def runner(kind: str):
    """The runner module of a kind."""
    return importlib.import_module(available_kinds()[kind])


def kind_schema(kind: str) -> tuple[dict, list]:
    """``(properties, required)`` of a kind's own study keys."""
    module = runner(kind)
    return dict(module.SETTINGS), list(module.REQUIRED)


def check_study(study) -> None:
    """The run-time checks of a study's kind (targets, bounds, resonance, ...) without running.

    Each runner may define ``check(study)``, raising the same errors ``run`` would.
    """
    check = getattr(runner(study.kind), "check", None)
    if check is not None:
        check(study)


def run_study(study):
    """Run a validated :class:`~casadi_model.config.Study` and return its StudyResult."""
    return runner(study.kind).run(study)
