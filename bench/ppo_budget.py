"""What the PPO (sim) baseline's training budget buys, to size its default budget.

One policy per target is trained once, as the workflow trains it (``ppo`` settings of the
default configuration, one core), keeping a snapshot of the policy before training and after
every update. Each snapshot then acts on the same settled evaluation scenes (restored from one
settle each, so the snapshots are paired scene for scene) and its outcome is scored for that
target. Printed per target: the mean F1 of every snapshot, its paired difference to the last
snapshot with a 95% bootstrap interval, and how far its actions lie from the last's. If a
smaller budget's snapshot measures the same as the full budget's, the row does not need the
full budget. ``--env model`` measures the PPO (model) row's budget the same way: the policy
trains on the learned model (``--model``, default the shipped one) over ``--pool`` settled
training scenes of shards apart from the evaluation's, and its snapshots act in the
simulator; ``--budgets`` keeps only those snapshots (a model run has one per update). The
last line is one JSON object.

    .venv/bin/python bench/ppo_budget.py [--targets upper_body] [--timesteps 200] [--scenes 20]
    .venv/bin/python bench/ppo_budget.py --env model --timesteps 100000 --n-steps 1000 \
        --batch-size 100 --budgets 10000 30000 100000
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
    from robe.evaluation.methods import BY_NAME

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--targets", nargs="+", default=["upper_body"])
    parser.add_argument("--timesteps", type=int, default=200, help="the full budget")
    parser.add_argument("--scenes", type=int, default=20, help="paired evaluation scenes")
    parser.add_argument("--distribution", default="training")
    parser.add_argument("--shard", type=int, default=0, help="evaluation shard of the scenes")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--env", choices=BY_NAME["ppo"].choices, default="sim")
    parser.add_argument("--n-steps", type=int, default=None, help="PPO rollout per update")
    parser.add_argument("--batch-size", type=int, default=None, help="PPO minibatch")
    parser.add_argument("--budgets", type=int, nargs="*", default=None, help="snapshots kept")
    parser.add_argument("--model", default=None, help="model file (default: the shipped one)")
    parser.add_argument("--pool", type=int, default=64, help="model env: pooled scenes")
    parser.add_argument("--pool-shard", type=int, default=90, help="model env: their shard")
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
        make_env = _model_env(args, Path(tmp)) if args.env == "model" else None
        over = {"n_steps": args.n_steps, "batch_size": args.batch_size}
        over = {k: v for k, v in over.items() if v is not None}
        if args.env == "model":
            over["pool_size"] = args.pool
        for target in args.targets:
            cfg = PPOConfig(timesteps=args.timesteps, seed=args.seed, **over)
            snaps = Path(tmp) / target
            t0 = time.perf_counter()
            env_of = make_env(target) if make_env else None
            train_policy(target, cfg, snaps / "final.pt", snapshots=snaps, make_env=env_of)
            train_s = time.perf_counter() - t0
            files = {int(f.stem.split("-")[1]): f for f in snaps.glob("policy-*.pt")}
            keep = set(args.budgets or files) | {max(files)}
            actors = {b: load_policy(f) for b, f in files.items() if b in keep}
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
                                "variant": args.env,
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
                "s_per_timestep": round(train_s / max(full, 1), 5),
            }
    out |= {
        "env": args.env,
        "settings": over,
        "timesteps": args.timesteps,
        "scenes": args.scenes,
        "distribution": args.distribution,
        "machine": f"{platform.machine()}, {os.cpu_count()} cores",
    }
    print(json.dumps(out))


def _model_env(args, tmp: Path):
    """A ``make_env`` factory per target: the model env over settled training scenes of a
    shard apart from the evaluation's, observed as the model was trained to observe them."""
    from robe.baselines.ppo.model_env import ModelBeddingEnv, State
    from robe.evaluation.scenes import settle_shard
    from robe.planning.methods import load_method
    from robe.planning.shipped import default_model
    from robe.sim.distributions import make_scene

    model = load_method("robe", args.model or default_model())
    model = getattr(model, "trunk", model)  # a coverage model's dynamics, as ppo_model trains on
    pool = tmp / "pool.npz"
    settle_shard(
        "training", args.pool_shard, args.pool, pool, pool.with_suffix(".json"), base_seed=args.seed
    )
    import numpy as np

    stored, states = np.load(pool), []
    for k, seed in enumerate(stored["scene_seed"]):
        with make_scene("training", int(seed), None, stored["cloth"][k]) as scene:
            states.append(State(scene.samples.points(stored["cloth"][k]), scene.pose, scene.body))
    print(f"model env: {len(states)} pooled scenes", flush=True)
    return lambda target: lambda stream: ModelBeddingEnv(target, model, states)


if __name__ == "__main__":
    main()
