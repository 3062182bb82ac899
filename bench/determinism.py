"""Whether planning gives the same bits under another CPU's kernels: hashes of the shipped
model's raw outputs and of the planned actions, to compare across settings.

Plans a few simulated scenes (and the example scene) with the default planner and the
shipped model, and predicts a fixed population of random actions on each scene. Run it once
per kernel setting and compare the hashes: a setting that changes them is one a CPU with
other kernels (another SIMD level, another BLAS code path, another thread count) changes.

    .venv/bin/python bench/determinism.py [--threads 1] [--mkldnn off] [--plans 3]
    ATEN_CPU_CAPABILITY=avx2 .venv/bin/python bench/determinism.py
    MKL_CBWR=COMPATIBLE .venv/bin/python bench/determinism.py

``--save FILE.npz`` keeps the raw outputs and actions, so two settings' largest differences
can be read off (``--against FILE.npz``). The last line is one JSON object: the setting, the
hashes, the planning seconds (median over the plans) and, with ``--against``, the largest
differences.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import statistics
import time
from pathlib import Path

import numpy as np

from robe.geometry.body import TARGETS

ROOT = Path(__file__).resolve().parents[1]
#: (distribution, seed, target): a few scenes of the evaluation's distributions.
SCENES = (
    ("training", 0, "right_lower_leg"),
    ("combo", 1, "upper_body"),
    ("body", 2, "left_arm"),
)
ENV = ("ATEN_CPU_CAPABILITY", "MKL_CBWR", "MKL_ENABLE_INSTRUCTIONS", "ONEDNN_MAX_CPU_ISA")
ENV += ("OPENBLAS_CORETYPE", "NPY_DISABLE_CPU_FEATURES", "OMP_NUM_THREADS")


def digest(*arrays: np.ndarray) -> str:
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()[:16]


def scenes(cache: Path) -> list[tuple[str, np.ndarray, np.ndarray, np.ndarray, str]]:
    """(name, cloud, pose, body, target) per scene; simulated once, then read from ``cache``."""
    from robe.planning.inputs import load_cloud, load_person

    if not cache.is_file():
        from robe.sim import make_scene

        arrays = {}
        for dist, seed, _ in SCENES:
            with make_scene(dist, seed) as scene:
                arrays[f"{dist}{seed}_cloud"] = scene.cloth
                arrays[f"{dist}{seed}_pose"] = scene.pose
                arrays[f"{dist}{seed}_body"] = scene.body
        np.savez(cache, **arrays)
    with np.load(cache, allow_pickle=False) as f:
        out = [
            (f"{d}{s}", f[f"{d}{s}_cloud"], f[f"{d}{s}_pose"], f[f"{d}{s}_body"], t)
            for d, s, t in SCENES
        ]
    pose, body = load_person(ROOT / "examples" / "person.json")
    out.append(("example", load_cloud(ROOT / "examples" / "cloud.npy"), pose, body, "right_arm"))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=None, help="torch intra-op threads")
    parser.add_argument("--mkldnn", choices=("on", "off"), default="on")
    parser.add_argument("--planner", default="fscore-warm")
    parser.add_argument("--plans", type=int, default=3, help="plans per scene (timing)")
    parser.add_argument(
        "--all-targets", action="store_true", help="plan every target on each scene (one plan each)"
    )
    parser.add_argument("--cache", type=Path, default=Path("/tmp/robe_determinism_scenes.npz"))
    parser.add_argument("--save", type=Path)
    parser.add_argument("--against", type=Path)
    args = parser.parse_args()

    import torch

    if args.threads is not None:
        torch.set_num_threads(args.threads)
    torch.backends.mkldnn.enabled = args.mkldnn == "on"

    from robe.model.loading import load_model
    from robe.planning.cmaes import plan
    from robe.planning.problem import Problem, predict_population
    from robe.planning.settings import PlanConfig, planner_settings
    from robe.planning.shipped import default_model

    model = load_model(default_model())
    cfg = PlanConfig(**planner_settings(args.planner))
    from robe.model.files import graph_settings

    raw, actions, values, seconds = {}, {}, {}, []
    for name, cloud, pose, body, target in scenes(args.cache):
        problem = Problem(cloud, pose, body, target, cfg, graph_settings(model))
        z = np.random.default_rng(0).uniform(-1, 1, (8, 4))
        raw[name] = predict_population(model, problem, problem.to_metric(z))
        for _ in range(args.plans):
            t = time.perf_counter()
            res = plan(model, cloud, pose, body, target, cfg, keep_search=True)
            seconds.append(time.perf_counter() - t)
        actions[name] = res.action
        values[name] = res.search.values
        for other in TARGETS if args.all_targets else ():
            res = plan(model, cloud, pose, body, other, cfg, keep_search=True)
            actions[f"{name}/{other}"] = res.action
            values[f"{name}/{other}"] = res.search.values

    names = list(raw)
    plans = list(actions)
    out = {
        "setting": {k: os.environ.get(k) for k in ENV if k in os.environ},
        "threads": torch.get_num_threads(),
        "mkldnn": args.mkldnn,
        "capability": torch.backends.cpu.get_cpu_capability(),
        "planner": args.planner,
        "raw": digest(*(raw[n] for n in names)),
        "actions": digest(*(actions[n] for n in plans)),
        "search_values": digest(*(values[n] for n in plans)),
        "raw_per_scene": {n: digest(raw[n]) for n in names},
        "actions_per_scene": {n: digest(actions[n]) for n in names},
        "plan_seconds_median": round(statistics.median(seconds), 3),
        "plans": len(seconds),
    }
    arrays = {f"raw_{n}": raw[n] for n in names}
    arrays.update({f"action_{n}": actions[n] for n in plans})
    arrays.update({f"values_{n}": values[n] for n in plans})
    if args.save:
        np.savez(args.save, **arrays)
    if args.against:
        with np.load(args.against, allow_pickle=False) as f:
            out["plans_differing"] = sum(
                not np.array_equal(f[f"action_{n}"], actions[n]) for n in plans
            )
            out["plans_differing_over_1mm"] = sum(
                float(np.max(np.abs(f[f"action_{n}"] - actions[n]))) > 1e-3 for n in plans
            )
            out["max_abs_diff"] = {
                kind: float(
                    max(
                        np.max(np.abs(f[k] - arrays[k]))
                        if f[k].shape == arrays[k].shape
                        else np.inf
                        for k in arrays
                        if k.startswith(kind)
                    )
                )
                for kind in ("raw", "action", "values")
            }
    print(json.dumps(out))


if __name__ == "__main__":
    main()
