"""The house rules that keep the package easy to change, checked on its source.

* no import cycle among the modules of ``casadi_model`` (static imports, those inside
  functions included; a package ``__init__`` importing its own submodules is not a cycle);
* the data classes (``pump.py``) and the schema pieces (``schema.py``) are leaves: they import
  none of the package's physics;
* importing the package selects no matplotlib backend (``plotting.py`` never calls
  ``matplotlib.use``; only the CLI and the tests choose one);
* no function is much longer than a screen (80 lines is the aim; 100 the hard limit here).
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "casadi_model"
LONGEST_FUNCTION = 100


def _modules() -> dict[str, Path]:
    out = {}
    for f in PACKAGE.rglob("*.py"):
        parts = list(f.relative_to(PACKAGE.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = f
    return out


def import_graph() -> dict[str, set[str]]:
    """Module -> the package modules it imports (anywhere in its source)."""
    mods = _modules()

    def resolve(name: str):
        while name and name not in mods:
            name = name.rpartition(".")[0]
        return name or None

    graph = {m: set() for m in mods}
    for m, f in mods.items():
        pkg = m if f.name == "__init__.py" else m.rpartition(".")[0]
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    up = pkg.split(".")
                    up = up[: len(up) - (node.level - 1)]
                    base = ".".join(up + ([base] if base else []))
                targets = [f"{base}.{a.name}" for a in node.names] + [base]
            for t in targets:
                r = resolve(t)
                if r and r != m and r.startswith("casadi_model"):
                    graph[m].add(r)
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in graph:
        if v not in index:
            visit(v)
    return out


def test_the_cycle_finder_finds_a_cycle():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_cycle_in_the_package():
    found = cycles(import_graph())
    assert not found, f"import cycles (the house plan wants none): {found}"


def test_data_classes_and_schema_pieces_are_leaves():
    graph = import_graph()
    for leaf in ("casadi_model.pump", "casadi_model.schema", "casadi_model.errors"):
        physics = {
            m
            for m in graph[leaf]
            if m not in ("casadi_model.errors", "casadi_model.units", "casadi_model.pump")
        }
        assert not physics, f"{leaf} imports {sorted(physics)}"


def test_no_module_selects_a_matplotlib_backend():
    for f in PACKAGE.rglob("*.py"):
        if f.name == "cli.py":
            continue
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Attribute)
                and node.func.attr == "use"
                and getattr(node.func.value, "id", "") == "matplotlib"
            ):
                raise AssertionError(f"{f.relative_to(PACKAGE.parent)} calls matplotlib.use")


def test_no_function_is_much_longer_than_a_screen():
    long = []
    for f in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = node.end_lineno - node.lineno + 1
                if n > LONGEST_FUNCTION:
                    long.append(f"{f.relative_to(PACKAGE.parent)}:{node.lineno} {node.name} ({n})")
    assert not long, f"functions over {LONGEST_FUNCTION} lines: {long}"
