"""The ``robe`` package's house: no module takes part in an import cycle, and every arrow
points down the floors (``FLOORS``: geometry, sim, data, model, baselines, planning,
evaluation, workflow, then the CLI), so two modules that need a shared piece import it from
a floor below both. No module is over 450 lines.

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


#: The house, bottom floor first: a module may import from its own floor and those below.
FLOORS = (
    ("robe", "robe.files"),
    ("robe.geometry",),
    ("robe.sim",),
    ("robe.data",),
    ("robe.model",),
    ("robe.baselines",),
    ("robe.planning",),
    ("robe.evaluation",),
    ("robe.workflow",),
    ("robe.cli", "robe.__main__"),
)


def floor_of(module: str) -> int:
    """The floor of a module: that of the longest listed name it is or lies under."""
    best, level = "", None
    for k, names in enumerate(FLOORS):
        for name in names:
            inside = module == name or module.startswith(name + ".")
            if inside and len(name) > len(best):
                best, level = name, k
    if level is None:
        raise AssertionError(f"{module} is on no floor: add its package to FLOORS")
    return level


def upward(graph: dict[str, set[str]]) -> list[str]:
    """Every import from a higher floor, as 'importer -> imported'."""
    return sorted(f"{a} -> {b}" for a, bs in graph.items() for b in bs if floor_of(b) > floor_of(a))


def test_floors_are_read_by_the_longest_name():
    assert floor_of("robe") == floor_of("robe.files") == 0
    assert floor_of("robe.geometry.outcome") == 1
    assert floor_of("robe.cli") == len(FLOORS) - 1
    assert upward({"robe.geometry.outcome": {"robe.data.cloud"}}) == [
        "robe.geometry.outcome -> robe.data.cloud"
    ]
    assert upward({"robe.workflow.grid": {"robe.planning.settings", "robe"}}) == []


def test_every_import_points_down_the_floors():
    assert upward(import_graph()) == []


def test_no_module_of_the_package_is_over_450_lines():
    long = {
        name: n
        for name, path in modules().items()
        if (n := len(path.read_text().splitlines())) > 450
    }
    assert long == {}
