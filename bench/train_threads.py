"""A training job's speed at one and two torch threads, alone and beside a one-core job.

On a two-core machine the workflow runs a training job beside one-core simulator jobs. This
times the training step of the default 2D model (forward + backward + Adam on a batch of 16
whole-blanket graphs, ``bench/model.py``'s synthetic task) at 1 and 2 threads, first with
nothing else running, then with one simulated pick-and-place after another running in a
second process (what an evaluation or collection job does). Throughput for the machine is
graphs per second of the training plus the other job's share of the cores. The last line is
one JSON object.

    .venv/bin/python bench/train_threads.py [--steps 12]
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import os
import platform
import statistics
import sys
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "2")
sys.path.insert(0, str(Path(__file__).resolve().parent))


def _busy(stop, count) -> None:
    """One simulated pick-and-place after another, on one core, until ``stop`` is set."""
    import numpy as np

    from robe.sim import DEFAULT, make_scene

    with make_scene("training", 0, DEFAULT) as scene:
        rng = np.random.default_rng(0)
        while not stop.is_set():
            x, y = rng.uniform(-0.3, 0.3, 2), rng.uniform(0.0, 0.9, 2)
            scene.apply(np.array([x[0], y[0], x[1], y[1]]))
            count.value += 1


def step_seconds(threads: int, steps: int) -> float:
    """Median seconds of one training step at ``threads`` torch threads."""
    import torch
    from model import synthetic_graphs
    from torch_geometric.data import Batch

    from robe.data.dataset import normalisation_stats
    from robe.model.network import ClothDynamics, ModelConfig

    torch.set_num_threads(threads)
    graphs = synthetic_graphs(16, seed=0)
    model = ClothDynamics(ModelConfig())
    model.set_normalisation(normalisation_stats(graphs))
    batch = Batch.from_data_list(graphs)
    opt = torch.optim.Adam(model.parameters(), lr=1e-4)
    times = []
    for k in range(steps + 2):
        t0 = time.perf_counter()
        opt.zero_grad()
        model.loss(batch).backward()
        opt.step()
        if k >= 2:
            times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=12, help="timed training steps per case")
    args = parser.parse_args()
    out: dict = {}
    for beside in (False, True):
        for threads in (1, 2):
            ctx = mp.get_context("spawn")
            stop, count = ctx.Event(), ctx.Value("i", 0)
            other = ctx.Process(target=_busy, args=(stop, count)) if beside else None
            if other is not None:
                other.start()
                time.sleep(8)  # past the other job's imports and first settle
                start = count.value
            t0 = time.perf_counter()
            s = step_seconds(threads, args.steps)
            wall = time.perf_counter() - t0
            key = f"{'beside' if beside else 'alone'}_{threads}t"
            out[f"{key}_step_s"] = round(s, 3)
            if other is not None:
                stop.set()
                other.join()
                out[f"{key}_other_actions_per_min"] = round(60 * (count.value - start) / wall, 1)
            print(f"{key}: {s:.3f} s per step", flush=True)
    out["beside_2t_over_1t"] = round(out["beside_2t_step_s"] / out["beside_1t_step_s"], 2)
    out["alone_1t_over_2t"] = round(out["alone_1t_step_s"] / out["alone_2t_step_s"], 2)
    out["machine"] = f"{platform.machine()}, {os.cpu_count()} cores"
    print(json.dumps(out))


if __name__ == "__main__":
    main()
