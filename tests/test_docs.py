"""Every public function and class is documented; every documented parameter list is complete.

(After python-control: a test walks the public API and fails on an undocumented argument.)
"""

import importlib
import inspect
import pkgutil
import re

import pytest

import casadi_model

MODULES = sorted(m.name for m in pkgutil.walk_packages(casadi_model.__path__, "casadi_model.")
                 if not m.name.endswith("__main__"))


def _public_callables(module):
    for name, obj in vars(module).items():
        if name.startswith("_") or getattr(obj, "__module__", None) != module.__name__:
            continue
        if inspect.isfunction(obj) or inspect.isclass(obj):
            yield name, obj


@pytest.mark.parametrize("module_name", MODULES)
def test_module_and_public_api_are_documented(module_name):
    module = importlib.import_module(module_name)
    assert module.__doc__ and module.__doc__.strip(), f"{module_name} has no module docstring"
    for name, obj in _public_callables(module):
        assert obj.__doc__ and obj.__doc__.strip(), f"{module_name}.{name} has no docstring"
        if inspect.isfunction(obj) and "Parameters\n" in obj.__doc__:
            section = obj.__doc__.split("Parameters\n", 1)[1]
            section = re.split(r"\n\s*(Returns|Raises|Yields|Examples|Notes|See Also)\n", section)[0]
            documented = set(re.findall(r"^\s*([A-Za-z_][\w, ]*?)\s*:", section, re.M))
            documented = {n.strip() for d in documented for n in d.split(",")}
            for arg in inspect.signature(obj).parameters:
                if arg in ("self", "cls") or arg.startswith("_"):
                    continue
                assert arg in documented, f"{module_name}.{name}: argument {arg!r} undocumented"
