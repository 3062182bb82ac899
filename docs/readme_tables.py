"""Keep the README's quoted tables the run's own tables, byte for byte.

    .venv/bin/python docs/readme_tables.py [--tables results/tables] [--write]

The README quotes a run's table between two marker lines, ``<!-- results/tables/NAME -->``
and ``<!-- /results/tables/NAME -->``; between them stands the file's text exactly. Without
``--write`` this compares every quoted block with the file in ``--tables`` and exits 1
naming the first that differs; with ``--write`` it replaces each block by the file's text
(the README is rewritten atomically). A quoted file missing from ``--tables`` is an error
either way, so the check cannot pass on a run that never made it.

A table that differs is reported as what it differs by: how many of its cells, and the
largest difference between their numbers (``0.73 ± 0.18`` against ``0.74 ± 0.18``: 0.01). With
``--tolerance X`` a table whose text differs only in numbers, none by more than X, passes as
"within tolerance" (a rerun on another CPU, see the README); any other difference fails. The
last line is one JSON object.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

from robe.files import write_text

ROOT = Path(__file__).resolve().parents[1]

_NUMBER = re.compile(r"[-+]?\d+(?:\.\d+)?")

_BLOCK = re.compile(
    r"^<!-- results/tables/(?P<name>[\w.-]+) -->\n(?P<body>.*?)"
    r"^<!-- /results/tables/(?P=name) -->$",
    re.MULTILINE | re.DOTALL,
)


def quoted(readme: str) -> dict[str, str]:
    """Each quoted table's file name and the text the README holds for it."""
    return {m["name"]: m["body"] for m in _BLOCK.finditer(readme)}


def differing(readme: str, tables: Path) -> list[str]:
    """The quoted tables whose README text is not the file's (missing files included)."""
    out = []
    for name, body in quoted(readme).items():
        path = tables / name
        if not path.is_file() or path.read_text(encoding="utf-8") != body:
            out.append(name)
    return out


def difference(quoted_text: str, run_text: str) -> tuple[int, float]:
    """How two versions of one table differ: the number of cells (``|``-separated fields of
    each line) that are not the same text, and the largest difference between their numbers;
    inf where a differing cell's text is more than its numbers (another layout or word)."""
    a, b = quoted_text.splitlines(), run_text.splitlines()
    if len(a) != len(b):
        return abs(len(a) - len(b)), float("inf")
    cells, largest = 0, 0.0
    for line_a, line_b in zip(a, b, strict=True):
        cells_a, cells_b = line_a.split("|"), line_b.split("|")
        if len(cells_a) != len(cells_b):
            return cells + 1, float("inf")
        for x, y in zip(cells_a, cells_b, strict=True):
            if x == y:
                continue
            cells += 1
            nx, ny = _NUMBER.findall(x), _NUMBER.findall(y)
            if _NUMBER.sub("", x).strip() != _NUMBER.sub("", y).strip() or len(nx) != len(ny):
                return cells, float("inf")
            largest = max(
                [
                    largest,
                    *(round(abs(float(u) - float(v)), 9) for u, v in zip(nx, ny, strict=True)),
                ]
            )
    return cells, largest


def rewritten(readme: str, tables: Path) -> str:
    """The README with every quoted block replaced by its file's text."""

    def fill(m: re.Match) -> str:
        path = tables / m["name"]
        if not path.is_file():
            raise FileNotFoundError(f"{path}: the README quotes it, the run did not make it")
        text = path.read_text(encoding="utf-8")
        if not text.endswith("\n"):
            text += "\n"
        return f"<!-- results/tables/{m['name']} -->\n{text}<!-- /results/tables/{m['name']} -->"

    return _BLOCK.sub(fill, readme)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tables", type=Path, default=ROOT / "results" / "tables")
    parser.add_argument("--readme", type=Path, default=ROOT / "README.md")
    parser.add_argument("--write", action="store_true", help="replace the quoted blocks")
    parser.add_argument(
        "--tolerance",
        type=float,
        default=0.0,
        help="pass tables whose numbers differ by at most this much (default 0: exact)",
    )
    args = parser.parse_args(argv)
    text = args.readme.read_text(encoding="utf-8")
    names = sorted(quoted(text))
    if not names:
        print(f"{args.readme}: no quoted tables (<!-- results/tables/NAME --> blocks)")
        return 1
    try:
        if args.write:
            write_text(args.readme, rewritten(text, args.tables))
            text = args.readme.read_text(encoding="utf-8")
    except FileNotFoundError as err:
        print(err, file=sys.stderr)
        return 1
    stale = differing(text, args.tables)
    bodies, largest, failing = quoted(text), {}, []
    for name in stale:
        run = args.tables / name
        if not run.is_file():
            print(f"{args.readme.name}: {name} is not in {args.tables}")
            failing.append(name)
            continue
        cells, largest[name] = difference(bodies[name], run.read_text(encoding="utf-8"))
        within = largest[name] <= args.tolerance
        by = "in more than numbers" if largest[name] == float("inf") else f"by {largest[name]:g}"
        print(
            f"{args.readme.name}: {name} differs from {run}: {cells} cells, {by}"
            + (f" (within tolerance {args.tolerance:g})" if within else "")
        )
        if not within:
            failing.append(name)
    summary = {"quoted": names, "differing": stale, "failing": failing, "tables": str(args.tables)}
    summary["largest_difference"] = {
        k: (None if v == float("inf") else v) for k, v in largest.items()
    }
    print(json.dumps(summary))
    return 1 if failing else 0


if __name__ == "__main__":
    sys.exit(main())
