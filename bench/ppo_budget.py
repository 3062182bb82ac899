"""What the PPO (sim) baseline's training budget buys, to size its default budget.

One policy per target is trained once, as the workflow trains it (``ppo`` settings of the
default configuration, one core), keeping a snapshot of the policy before training and after
every update. Each snapshot then acts on the same settled evaluation scenes (restored from one
settle each, so the snapshots are paired scene for scene) and its outcome is scored for that
target. Printed per target: the mean F1 of every snapshot, its paired difference to the last
snapshot with a 95% bootstrap interval, and how far its actions lie from the last's. If a
smaller budget's snapshot measures the same as the full budget's, the row does not need the
full budget. The last line is one JSON object.

    .venv/bin/python bench/ppo_budget.py [--targets upper_body] [--timesteps 200] [--scenes 20]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--targets", nargs="+", default=["upper_body"])
    parser.add_argument("--timesteps", type=int, default=200, help="the full budget")
    parser.add_argument("--scenes", type=int, default=20, help="paired evaluation scenes")
    parser.add_argument("--distribution", default="training")
    parser.add_argument("--shard", type=int, default=0, help="evaluation shard of the scenes")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    import numpy as np
    import pandas as pd

    from robe.baselines.ppo.config import PPOConfig
    from robe.baselines.ppo.policy import load_policy
    from robe.baselines.ppo.training import train_policy
    from robe.evaluation.bootstrap import paired_differences
    from robe.evaluation.scenes import settle_shard
    from robe.geometry.outcome import Scorer
    from robe.sim.distributions import make_scene

    out: dict = {"targets": {}}
    with tempfile.TemporaryDirectory() as tmp:
        scenes = Path(tmp) / "scenes.npz"
        settle_shard(
            args.distribution,
            args.shard,
            args.scenes,
            scenes,
            scenes.with_suffix(".json"),
            base_seed=args.seed,
        )
        stored = np.load(scenes)
        for target in args.targets:
            cfg = PPOConfig(timesteps=args.timesteps, seed=args.seed)
            snaps = Path(tmp) / target
            t0 = time.perf_counter()
            train_policy(target, cfg, snaps / "final.pt", snapshots=snaps)
            train_s = time.perf_counter() - t0
            actors = {int(f.stem.split("-")[1]): load_policy(f) for f in snaps.glob("policy-*.pt")}
            budgets = sorted(actors)
            rows, actions = [], {b: [] for b in budgets}
            for k, seed in enumerate(stored["scene_seed"]):
                with make_scene(args.distribution, int(seed), None, stored["cloth"][k]) as scene:
                    scorer = Scorer(scene.surface, scene.pose, scene.body, target)
                    for b in budgets:
                        a = actors[b].action(scene.pose)
                        outcome = scene.apply(a)
                        f1 = scorer.score(scene.samples.points(outcome.cloth), a).f1
                        rows.append(
                            {
                                "method": "ppo",
                                "variant": "sim",
                                "distribution": args.distribution,
                                "scene_seed": int(seed),
                                "target": target,
                                "f1": f1,
                                "label": f"{b} timesteps",
                            }
                        )
                        actions[b].append(a)
                print(f"{target}: scene {k + 1}/{len(stored['scene_seed'])}", flush=True)
            df = pd.DataFrame(rows)
            full = budgets[-1]
            per = {}
            for b in budgets:
                f1 = df.loc[df["label"] == f"{b} timesteps", "f1"]
                entry = {"f1_mean": round(float(f1.mean()), 4)}
                if b != full:
                    d = paired_differences(df, f"{b} timesteps", f"{full} timesteps").iloc[0]
                    gap = np.abs(np.array(actions[b]) - np.array(actions[full]))
                    entry |= {
                        "minus_full": round(float(d["mean_diff"]), 4),
                        "ci": [round(float(d["ci_low"]), 4), round(float(d["ci_high"]), 4)],
                        "action_gap_m_mean": round(float(gap.mean()), 4),
                        "action_gap_m_max": round(float(gap.max()), 4),
                    }
                per[str(b)] = entry
                print(f"{target} {b:>6d} timesteps  {entry}")
            out["targets"][target] = {
                "budgets": per,
                "train_s": round(train_s, 1),
                "s_per_timestep": round(train_s / max(full, 1), 2),
            }
    out |= {
        "timesteps": args.timesteps,
        "scenes": args.scenes,
        "distribution": args.distribution,
        "machine": f"{platform.machine()}, {os.cpu_count()} cores",
    }
    print(json.dumps(out))


if __name__ == "__main__":
    main()
