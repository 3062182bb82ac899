"""Seconds per full 304-evaluation CMA-ES plan on one core: batched vs one candidate a call.

Batched: each population of 8 is one model call on the shared graph (``predict_actions``),
its coverage scored vectorised. Sequential: a graph per candidate and one forward each, as
the reference did. Both on the same simulated scene, model and seed; early stopping off so
both run all 38 x 8 evaluations. The last line is one JSON object.

    .venv/bin/python bench/plan.py [--model results/models/gnn2d/model.pt] [--repeats 3]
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
import torch

from robe.model.loading import load_model
from robe.model.network import ClothDynamics, ModelConfig
from robe.planning.cmaes import plan
from robe.planning.problem import Problem, predict_population
from robe.planning.settings import PlanConfig


def _buffers_of(model) -> dict:
    """The normalisation buffers only (they do not depend on the network's size)."""
    return {k: v for k, v in model.state_dict().items() if k.endswith(("_mean", "_std"))}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--model",
        help="a trained model.pt (default: an untrained default-"
        "sized model; the cost does not depend on the weights)",
    )
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--target", default="both_lower_legs")
    args = parser.parse_args()
    torch.set_num_threads(1)

    from robe.sim import make_scene

    with make_scene("training", 0) as scene:
        cloud, pose, body = scene.cloth, scene.pose, scene.body
    if args.model:
        model, label = load_model(args.model), args.model
    else:
        torch.manual_seed(0)
        model, label = ClothDynamics(ModelConfig()), "untrained default ModelConfig()"
    model.eval()
    cfg = PlanConfig(stop_at=float("inf"))

    problem = Problem(cloud, pose, body, args.target, cfg)
    acts = problem.to_metric(np.random.default_rng(0).uniform(-1, 1, (8, 4)))
    predict_population(model, problem, acts)  # warm-up
    t = time.perf_counter()
    for _ in range(20):
        predict_population(model, problem, acts)
    forward8_ms = (time.perf_counter() - t) / 20 * 1000

    times = {"batched": [], "sequential": []}
    for _ in range(args.repeats):
        for mode in times:
            t = time.perf_counter()
            res = plan(model, cloud, pose, body, args.target, cfg, batched=mode == "batched")
            times[mode].append(time.perf_counter() - t)
            print(
                f"{mode:10s} plan: {times[mode][-1]:6.2f} s, {res.evaluations} evaluations,"
                f" objective {res.objective:.1f}",
                flush=True,
            )
    # The reference's whole recipe: its network size, one candidate per forward.
    torch.manual_seed(0)
    reference = ClothDynamics(ModelConfig.reference())
    reference.load_state_dict(_buffers_of(model), strict=False)
    reference.eval()
    t = time.perf_counter()
    plan(reference, cloud, pose, body, args.target, cfg, batched=False)
    reference_s = time.perf_counter() - t
    print(f"reference-sized model, sequential: {reference_s:.2f} s", flush=True)
    b, s = statistics.median(times["batched"]), statistics.median(times["sequential"])
    result = {
        "plan_s_batched": round(b, 3),
        "plan_s_sequential": round(s, 3),
        "speedup": round(s / b, 2),
        "plan_s_reference": round(reference_s, 3),
        "speedup_vs_reference": round(reference_s / b, 2),
        "forward8_ms": round(forward8_ms, 2),
        "evaluations": res.evaluations,
        "nodes": problem.graph.num_nodes,
        "edges": problem.graph.num_edges,
        "model": label,
        "machine": f"{platform.machine()} {os.cpu_count()} cores, 1 thread",
    }
    print(f"batched {b:.2f} s vs sequential {s:.2f} s per plan ({s / b:.1f}x)")
    print(json.dumps(result))


if __name__ == "__main__":
    main()
