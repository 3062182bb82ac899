"""Write a run's tables into an experiment's findings page, byte for byte.

    .venv/bin/python experiments/write_tables.py NAME [--tables results/tables] [--add FILE ...]
    .venv/bin/python experiments/write_tables.py NAME --check

The page ``experiments/NAME/README.md`` quotes a table between two marker lines,
``<!-- results/tables/FILE -->`` and ``<!-- /results/tables/FILE -->``, as the README does
(``docs/readme_tables.py``, whose functions this uses). ``--add FILE`` first adds an empty
block for each named table the page does not quote yet, under the heading "The run's
tables", with a line naming the run (the commit and the machine; its cost is for the author
to add). Then every block is replaced by the file's text. ``--check`` only compares and exits
1 naming the blocks that differ. A quoted table missing from ``--tables`` is an error either
way. The last line is one JSON object.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import platform
import subprocess
import sys
from pathlib import Path

from robe.files import write_text

ROOT = Path(__file__).resolve().parents[1]
HEADING = "## The run's tables"


def _readme_tables():
    """docs/readme_tables.py, the README's table writer (a script, not a package module)."""
    path = ROOT / "docs" / "readme_tables.py"
    spec = importlib.util.spec_from_file_location("readme_tables", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


rt = _readme_tables()


def run_line(root: Path = ROOT) -> str:
    """Which run the tables come from: the code's commit and the machine."""
    proc = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], cwd=root, capture_output=True, text=True
    )
    commit = proc.stdout.strip() or "unknown"
    cpu = platform.processor() or platform.machine()
    return f"Run: code of commit {commit}, on {cpu} ({os.cpu_count()} cores); cost: to add."


def with_blocks(page: str, names: list[str], run: str) -> str:
    """The page with an empty quoted block for each of ``names`` it does not quote yet."""
    new = [n for n in names if n not in rt.quoted(page)]
    if not new:
        return page
    blocks = "\n\n".join(f"<!-- results/tables/{n} -->\n<!-- /results/tables/{n} -->" for n in new)
    if HEADING not in page.splitlines():
        return f"{page.rstrip()}\n\n{HEADING}\n\n{run}\n\n{blocks}\n"
    return f"{page.rstrip()}\n\n{blocks}\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("name", help="the experiment: experiments/NAME/README.md")
    parser.add_argument("--tables", type=Path, default=ROOT / "results" / "tables")
    parser.add_argument("--experiments", type=Path, default=ROOT / "experiments")
    parser.add_argument("--add", nargs="+", default=[], metavar="FILE", help="tables to quote")
    parser.add_argument("--check", action="store_true", help="compare only, write nothing")
    args = parser.parse_args(argv)
    page = args.experiments / args.name / "README.md"
    if not page.is_file():
        print(f"{page}: no such findings page", file=sys.stderr)
        return 1
    text = page.read_text(encoding="utf-8")
    if not args.check:
        text = with_blocks(text, args.add, run_line())
        try:
            text = rt.rewritten(text, args.tables)
        except FileNotFoundError as err:
            print(err, file=sys.stderr)
            return 1
        write_text(page, text)
    names = sorted(rt.quoted(text))
    if not names:
        print(f"{page}: no quoted tables (give --add FILE)", file=sys.stderr)
        return 1
    stale = rt.differing(text, args.tables)
    for name in stale:
        print(f"{page}: {name} differs from {args.tables / name}")
    print(json.dumps({"page": str(page), "quoted": names, "differing": stale}))
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
