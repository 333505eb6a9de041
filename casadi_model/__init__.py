"""casadi_model: 6-DOF dynamics of a hermetic compressor pump on helical springs.

Physics is written once, in CasADi SX (:mod:`casadi_model.assembly`), and evaluated
numerically through the same Functions; studies are YAML files run by ``casadi-model run``
or, from Python, by :func:`run`.

The public names are loaded on first use (PEP 562), so ``import casadi_model`` imports
neither casadi nor scipy nor matplotlib, and never selects a matplotlib backend.

Examples
--------
>>> import casadi_model as cm
>>> cm.__version__
'0.1.0'
>>> pump = cm.load_pump("studies/pumps/baseline.yaml")
>>> round(float(cm.modal_analysis(pump).omega_rad_s[0]), 2)
70.14
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

#: public name -> module that defines it (imported on first attribute access)
_EXPORTS = {
    "load_study": "casadi_model.api",
    "load_pump": "casadi_model.api",
    "run": "casadi_model.api",
    "modal_analysis": "casadi_model.api",
    "steady_state": "casadi_model.api",
    "sweep": "casadi_model.api",
    "SweepSet": "casadi_model.api",
    "StudyResult": "casadi_model.results",
    "ChunkedTable": "casadi_model.results",
    "Pump": "casadi_model.pump",
    "Spring": "casadi_model.pump",
    "Rigidity": "casadi_model.pump",
    "MassProperties": "casadi_model.pump",
    "Excitation": "casadi_model.pump",
    "Study": "casadi_model.pump",
    "ModalResult": "casadi_model.modal",
    "SteadyState": "casadi_model.response",
    "SweepResult": "casadi_model.sweeps",
    "CasadiModelError": "casadi_model.errors",
}

__all__ = [
    "CasadiModelError",
    "ChunkedTable",
    "Excitation",
    "MassProperties",
    "ModalResult",
    "Pump",
    "Rigidity",
    "Spring",
    "SteadyState",
    "Study",
    "StudyResult",
    "SweepResult",
    "SweepSet",
    "load_pump",
    "load_study",
    "modal_analysis",
    "run",
    "steady_state",
    "sweep",
]


def __getattr__(name: str):
    """Load a public name from its module on first use (PEP 562)."""
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'casadi_model' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
