"""Modules imported on first use, so that a command imports only what it runs.

``pd = lazy_module("pandas")`` at the top of a module stands for ``import pandas as pd``
there: the import happens on the first attribute access (``pd.DataFrame``), once, and the
name then behaves as the module. ``casadi-model check`` thereby imports no pandas, scipy or
matplotlib; a study that draws figures imports matplotlib when it draws the first one.

Examples
--------
>>> colorsys = lazy_module("colorsys")
>>> colorsys.rgb_to_hsv(1.0, 0.0, 0.0)
(0.0, 1.0, 1.0)
>>> colorsys
<lazy module 'colorsys' (imported)>
"""

from __future__ import annotations

import importlib


class LazyModule:
    """A module imported on the first attribute access (see :func:`lazy_module`)."""

    __slots__ = ("_module", "_name")

    def __init__(self, name: str):
        object.__setattr__(self, "_name", name)
        object.__setattr__(self, "_module", None)

    def __getattr__(self, attr: str):
        module = self._module
        if module is None:
            module = importlib.import_module(self._name)
            object.__setattr__(self, "_module", module)
        return getattr(module, attr)

    def __dir__(self):
        return dir(importlib.import_module(self._name))

    def __repr__(self) -> str:
        state = "imported" if self._module is not None else "not imported yet"
        return f"<lazy module {self._name!r} ({state})>"


def lazy_module(name: str) -> LazyModule:
    """``name`` (a dotted module path), imported when an attribute is first read.

    Parameters
    ----------
    name : str
        Module path, e.g. ``"pandas"`` or ``"scipy.stats.qmc"``.

    Returns
    -------
    LazyModule

    Examples
    --------
    >>> lazy_module("json").dumps([1])
    '[1]'
    """
    return LazyModule(name)
