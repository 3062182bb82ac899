"""Where a workflow run's time went: Snakemake's per-job benchmark files, summed per rule.

Every expensive rule has a ``benchmark:`` directive, so a finished run leaves one TSV per job
under ``benchmarks/{rule}/``. This prints, per rule, the jobs, the summed and the longest
wall-clock seconds, and core-seconds (wall x the rule's threads, given as RULE=N), and the
total in core-hours. Resumed runs add up: each job's file is its last execution.

    .venv/bin/python bench/workflow.py [--dir benchmarks] [--threads train_model=2]

The last line is one JSON object.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import platform
import sys
from pathlib import Path


def read_seconds(path: Path) -> float:
    """Wall-clock seconds of the job (the first data row's ``s`` column)."""
    with path.open(newline="") as fh:
        rows = list(csv.DictReader(fh, delimiter="\t"))
    if not rows or "s" not in rows[0]:
        raise ValueError(f"{path}: not a Snakemake benchmark file (no 's' column)")
    return float(rows[0]["s"])


def summarise(root: Path, threads: dict[str, int]) -> dict:
    rules = {}
    for rule_dir in sorted(p for p in root.iterdir() if p.is_dir()):
        seconds = [read_seconds(f) for f in sorted(rule_dir.glob("*.tsv"))]
        if not seconds:
            continue
        n = threads.get(rule_dir.name, 1)
        rules[rule_dir.name] = {
            "jobs": len(seconds),
            "wall_s": round(sum(seconds), 1),
            "max_s": round(max(seconds), 1),
            "threads": n,
            "core_s": round(n * sum(seconds), 1),
        }
    total = sum(r["core_s"] for r in rules.values())
    return {"rules": rules, "core_hours": round(total / 3600, 2), "machine": machine()}


def machine() -> str:
    """CPU model and core count of this machine (the one reading the files)."""
    cpu = platform.processor() or platform.machine()
    info = Path("/proc/cpuinfo")
    if info.exists():
        names = [
            ln.split(":", 1)[1].strip()
            for ln in info.read_text().splitlines()
            if ln.startswith("model name")
        ]
        cpu = names[0] if names else cpu
    return f"{cpu}, {os.cpu_count()} cores"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dir", type=Path, default=Path("benchmarks"))
    parser.add_argument(
        "--threads",
        nargs="*",
        default=["train_model=2"],
        help="RULE=N: threads per job of a multi-threaded rule",
    )
    args = parser.parse_args()
    if not args.dir.is_dir():
        sys.exit(f"error: {args.dir} does not exist (run the workflow first)")
    try:
        threads = {k: int(v) for k, v in (t.split("=", 1) for t in args.threads)}
    except ValueError:
        sys.exit("error: --threads takes RULE=N entries, e.g. train_model=2")
    try:
        summary = summarise(args.dir, threads)
    except ValueError as err:
        sys.exit(f"error: {err}")
    for rule, r in summary["rules"].items():
        print(
            f"{rule:14s} {r['jobs']:4d} jobs  {r['wall_s'] / 60:8.1f} min wall "
            f"(longest {r['max_s'] / 60:.1f})  {r['core_s'] / 3600:6.2f} core-h"
        )
    print(f"total {summary['core_hours']:.2f} core-hours")
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
