"""Seconds of planning with what ``robe plan`` uses by default: the shipped model and the
default planner, on the example scene, against the paper's 38 generations.

Two figures per planner: ``robe plan``'s own (a fresh process per plan, as a user runs it:
the planner's clock, so the first plan of a process with torch's first calls), and a
long-lived caller's (a robot stack: one process, every target planned in turn after one
warm-up plan). Threads are torch's default, as ``robe plan`` runs. The last line is one
JSON object.

    .venv/bin/python bench/plan_default.py [--model robe/shipped/...pt] [--repeats 3]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
#: The paper's budget (``plan.iterations``), for comparison with the default planner's.
PAPER = "fscore-warm"


def cli_seconds(model: str, planner: str, target: str) -> float:
    """The seconds ``robe plan`` reports for one plan in a process of its own."""
    cmd = [sys.executable, "-m", "robe.cli", "plan", "--model", model, "--planner", planner]
    cmd += ["--cloud", str(EXAMPLES / "cloud.npy"), "--pose", str(EXAMPLES / "person.json")]
    proc = subprocess.run([*cmd, "--target", target], capture_output=True, text=True, check=True)
    return float(json.loads(proc.stdout.strip().splitlines()[-1])["seconds"])


def main() -> None:
    from robe.geometry.body import TARGETS
    from robe.model.loading import load_model
    from robe.planning.cmaes import plan
    from robe.planning.inputs import load_cloud, load_person
    from robe.planning.settings import PlanConfig, planner_settings
    from robe.planning.shipped import default_model
    from robe.planning.spec import DEFAULT_PLANNER

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", help="model file (default: the shipped one)")
    parser.add_argument("--repeats", type=int, default=3, help="fresh processes per planner")
    args = parser.parse_args()
    path = str(args.model or default_model())
    model = load_model(path)
    cloud = load_cloud(EXAMPLES / "cloud.npy")
    pose, body = load_person(EXAMPLES / "person.json")
    out: dict = {"model": Path(path).name, "default_planner": DEFAULT_PLANNER}
    for name, planner in (("default", DEFAULT_PLANNER), ("paper", PAPER)):
        cfg = PlanConfig(**planner_settings(planner))
        fresh = [cli_seconds(path, planner, "right_arm") for _ in range(args.repeats)]
        plan(model, cloud, pose, body, "right_arm", cfg)  # warm-up
        warm = [plan(model, cloud, pose, body, t, cfg).seconds for t in TARGETS]
        out[f"{name}_cli_s"] = round(statistics.median(fresh), 3)
        out[f"{name}_warm_s"] = round(statistics.median(warm), 3)
        out[f"{name}_warm_max_s"] = round(max(warm), 3)
        print(
            f"{planner}: robe plan {out[f'{name}_cli_s']:.3f} s (median of {len(fresh)}), "
            f"in one process {out[f'{name}_warm_s']:.3f} s (median of {len(warm)} targets)",
            flush=True,
        )
    out["cli_ratio"] = round(out["paper_cli_s"] / out["default_cli_s"], 2)
    out["warm_ratio"] = round(out["paper_warm_s"] / out["default_warm_s"], 2)
    out["machine"] = f"{platform.machine()} {os.cpu_count()} cores"
    print(json.dumps(out))


if __name__ == "__main__":
    main()
