"""Keep the README's quoted tables the run's own tables, byte for byte.

    .venv/bin/python docs/readme_tables.py [--tables results/tables] [--write]

The README quotes a run's table between two marker lines, ``<!-- results/tables/NAME -->``
and ``<!-- /results/tables/NAME -->``; between them stands the file's text exactly. Without
``--write`` this compares every quoted block with the file in ``--tables`` and exits 1
naming the first that differs; with ``--write`` it replaces each block by the file's text
(the README is rewritten atomically). A quoted file missing from ``--tables`` is an error
either way, so the check cannot pass on a run that never made it. The last line is one
JSON object.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

from robe.files import write_text

ROOT = Path(__file__).resolve().parents[1]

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
    for name in stale:
        print(f"{args.readme.name}: {name} differs from {args.tables / name}")
    print(json.dumps({"quoted": names, "differing": stale, "tables": str(args.tables)}))
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
