"""Seconds per simulated rollout (scene build + settle + one pick-and-place) on one core.

Runs the default settings and the reference code's settings in one process, on the same
scenes and actions, and prints the medians. The last line is one JSON object.

    .venv/bin/python bench/sim.py [--rollouts 5] [--reference-rollouts 2]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

from robe.sim import DEFAULT, REFERENCE, make_scene


def actions(n: int, seed: int) -> list[np.ndarray]:
    """Pulls that start on the blanket (lower half of the bed) and end anywhere on it."""
    rng = np.random.default_rng(seed)
    grasp = rng.uniform([-0.35, 0.0], [0.35, 0.95], size=(n, 2))
    release = rng.uniform([-0.40, -0.6], [0.40, 0.9], size=(n, 2))
    return [np.concatenate([g, r]) for g, r in zip(grasp, release, strict=True)]


def time_rollouts(name: str, settings, todo: list[np.ndarray]) -> dict:
    totals, builds, applies, valid = [], [], [], 0
    for k, action in enumerate(todo):
        t0 = time.perf_counter()
        with make_scene("training", k, settings) as scene:
            t1 = time.perf_counter()
            out = scene.apply(action, fork=False)
        t2 = time.perf_counter()
        totals.append(t2 - t0)
        builds.append(t1 - t0)
        applies.append(t2 - t1)
        valid += out.grasp_valid
        print(
            f"{name:9s} rollout {k}: {t2 - t0:6.2f} s (build+settle {t1 - t0:5.2f} s, "
            f"action {t2 - t1:5.2f} s, {out.steps} steps, grasp valid {out.grasp_valid})",
            flush=True,
        )
    return {
        "rollout_s": statistics.median(totals),
        "build_s": statistics.median(builds),
        "action_s": statistics.median(applies),
        "valid": valid,
        "n": len(todo),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rollouts", type=int, default=5)
    parser.add_argument("--reference-rollouts", type=int, default=2)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    todo = actions(max(args.rollouts, args.reference_rollouts), args.seed)
    ours = time_rollouts("default", DEFAULT, todo[: args.rollouts])
    ref = time_rollouts("reference", REFERENCE, todo[: args.reference_rollouts])
    result = {
        "rollout_s": round(ours["rollout_s"], 3),
        "rollout_s_reference": round(ref["rollout_s"], 3),
        "speedup": round(ref["rollout_s"] / ours["rollout_s"], 2),
        "build_s": round(ours["build_s"], 3),
        "action_s": round(ours["action_s"], 3),
        "vertices": DEFAULT.vertices,
        "vertices_reference": REFERENCE.vertices,
        "rollouts": ours["n"],
        "rollouts_reference": ref["n"],
        "machine": f"{platform.machine()} {os.cpu_count()} cores, {platform.python_version()}",
    }
    print(
        f"default: {result['rollout_s']} s/rollout at {result['vertices']} vertices; "
        f"reference: {result['rollout_s_reference']} s at {result['vertices_reference']}; "
        f"speed-up {result['speedup']}x"
    )
    print(json.dumps(result))


if __name__ == "__main__":
    main()
