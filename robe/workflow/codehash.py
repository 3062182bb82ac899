"""Content hashes of the code a rule runs, so that changed code reruns exactly its steps.

Snakemake tracks a ``script:`` file itself but not the ``robe`` modules it imports. A rule
passes ``code_hash(script)`` as a ``params:`` entry; the hash covers the script and the
transitive closure of the ``robe`` modules it imports, found by reading the import statements
(``ast``, never by importing), including imports inside functions and the ``__init__.py`` of
every package on the way. Nothing is listed by hand, so a new import is covered the moment
it is written.
"""

from __future__ import annotations

import ast
import hashlib
from pathlib import Path

PACKAGE = "robe"


def _module_file(root: Path, name: str) -> Path | None:
    """The file of module ``name`` ("robe.sim.scene") under ``root`` (the repository), if any."""
    base = root.joinpath(*name.split("."))
    if (base / "__init__.py").is_file():
        return base / "__init__.py"
    if base.with_suffix(".py").is_file():
        return base.with_suffix(".py")
    return None


def _imported(path: Path) -> set[str]:
    """Module names a file imports from ``robe`` (absolute imports; ``from robe.x import y``
    yields both ``robe.x`` and ``robe.x.y``, the latter kept only if it is a module; a string
    that is a dotted ``robe`` name counts as an import by name)."""
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names if a.name.split(".")[0] == PACKAGE)
        elif (
            isinstance(node, ast.ImportFrom)
            and node.level == 0
            and (node.module or "").split(".")[0] == PACKAGE
        ):
            names.add(node.module)
            names.update(f"{node.module}.{a.name}" for a in node.names)
        elif (
            isinstance(node, ast.Constant)
            and isinstance(node.value, str)
            and node.value.split(".")[0] == PACKAGE
            and all(part.isidentifier() for part in node.value.split("."))
        ):
            # A module named in a string is imported by name (a package's lazy exports,
            # importlib.import_module); kept only if it is a module, as above.
            names.add(node.value)
    return names


def module_closure(script: str | Path, root: str | Path) -> list[Path]:
    """The script and every ``robe`` file it needs, transitively, sorted by path."""
    root = Path(root).resolve()
    todo = [Path(script).resolve()]
    seen: set[Path] = set()
    while todo:
        path = todo.pop()
        if path in seen:
            continue
        seen.add(path)
        for name in _imported(path):
            parts = name.split(".")
            # Importing robe.a.b runs robe/__init__.py and robe/a/__init__.py too.
            for k in range(1, len(parts) + 1):
                found = _module_file(root, ".".join(parts[:k]))
                if found is not None and found not in seen:
                    todo.append(found)
    return sorted(seen)


def code_hash(script: str | Path, root: str | Path) -> str:
    """16 hex digits of SHA-256 over the relative paths and contents of ``module_closure``."""
    root = Path(root).resolve()
    digest = hashlib.sha256()
    for path in module_closure(script, root):
        digest.update(str(path.relative_to(root)).encode())
        digest.update(b"\0")
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]
