"""No module of the ``robe`` package takes part in an import cycle: every arrow of the house
points down (two modules that need a shared piece import it from a floor below both).

The graph is read from the import statements (``ast``, never by importing), by the same
parser that the workflow's code hashes use (``robe.workflow.codehash``), so it counts every
import: at module level, inside functions and under ``if TYPE_CHECKING:``. A function-level
import only postpones a circle to the first call; it does not untie it. Two kinds of edge
are left out, and why:

* a module's own packages (importing ``robe.sim.scene`` runs ``robe/sim/__init__.py``
  first): every module would otherwise sit in a cycle with the package that holds it;
* names loaded through ``importlib`` (``robe.sim``'s lazy ``__getattr__``): not import
  statements, and they load a module only when the name is asked for, after the import.
"""

from __future__ import annotations

import ast
from pathlib import Path

from robe.workflow.codehash import _imported

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "robe"


def modules() -> dict[str, Path]:
    """Every module of the package, by its dotted name (a package by its ``__init__.py``)."""
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(ROOT).with_suffix("").parts
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


def import_graph() -> dict[str, set[str]]:
    """Module -> the package's modules it imports (``from robe.a import b`` imports robe.a,
    and robe.a.b if that is a module)."""
    found = modules()
    return {
        name: {m for m in _imported(path) if m in found and m != name}
        for name, path in found.items()
    }


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), each sorted:
    the sets of modules that import one another, directly or not."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while not component or component[-1] != v:
                component.append(stack.pop())
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(found)


def test_cycles_are_found():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a", "e"}, "e": {"d"}, "f": set()}
    assert cycles(graph) == [["a", "b", "c"], ["d", "e"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_the_graph_sees_function_level_and_type_checking_imports():
    graph = import_graph()
    assert "robe.sim.scene" in graph["robe.sim.distributions"]  # in make_scene, and typing
    assert "robe.model.loading" in graph["robe.planning.methods"]  # inside a function


def test_the_package_uses_absolute_imports_only():
    """The parser follows absolute imports; a relative one would be a blind spot (for the
    code hashes too)."""
    relative = [
        f"{path.relative_to(ROOT)}:{node.lineno}"
        for path in modules().values()
        for node in ast.walk(ast.parse(path.read_text()))
        if isinstance(node, ast.ImportFrom) and node.level
    ]
    assert relative == []


def test_no_module_of_the_package_takes_part_in_an_import_cycle():
    assert cycles(import_graph()) == []
