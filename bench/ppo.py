"""What a PPO policy costs: simulator seconds per env step against SB3's own update overhead.

Measures, single-threaded (one core):

1. the real simulator in ``BeddingEnv``: the settle of each pooled scene (paid once per
   scene) and the seconds per env step (one forked pick-and-place on a settled scene), on a
   pool of ``--pool`` scenes and ``--steps`` actions whose grasps lie on the blanket;
2. the same training loop on ``PaperFoldScene`` (analytic cloth, ~ms per step): PPO's
   rollout bookkeeping and updates per timestep, with the fake env's own step time taken out;

3. the learned-model environment (``ModelBeddingEnv``) on the same pooled scenes, with a
   trained model (``--model``): seconds per env step and timesteps per second of a whole PPO
   training run on it, updates included;

and prints core-hours per policy at ``--timesteps`` (default 100, this project's default
budget) and the paper's 1,000,000, and the timesteps per second of both environments,
measured in one run. The last line is one JSON object.

    .venv/bin/python bench/ppo.py [--pool 2] [--steps 6] [--update-timesteps 2000]
        [--model results/models/gnn2d/model.pt] [--model-timesteps 5000]
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import platform
import statistics
import tempfile
import time
from dataclasses import replace
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np
import torch

from robe.baselines.ppo.config import PPOConfig
from robe.baselines.ppo.env import BeddingEnv
from robe.baselines.ppo.model_env import ModelBeddingEnv, State
from robe.baselines.ppo.standin import PaperFoldScene
from robe.baselines.ppo.training import train_policy
from robe.geometry.bed import unscale_action
from robe.model.files import graph_settings
from robe.model.loading import load_model

DEFAULT_MODEL = Path(__file__).resolve().parents[1] / "tests" / "fixtures" / "gnn2d-500.pt"

PAPER_TIMESTEPS = 1_000_000


def on_blanket_actions(n: int, seed: int) -> list[np.ndarray]:
    """Pulls whose grasp lies on the blanket (lower bed), released anywhere on the bed."""
    rng = np.random.default_rng(seed)
    grasp = rng.uniform([-0.35, 0.0], [0.35, 0.95], size=(n, 2))
    release = rng.uniform([-0.40, -0.6], [0.40, 0.9], size=(n, 2))
    return [np.concatenate([g, r]) for g, r in zip(grasp, release, strict=True)]


def time_simulator(target: str, pool: int, steps: int, seed: int, model=None) -> dict:
    env = BeddingEnv(target, pool_size=pool, seed=seed)
    states = []
    try:
        settles = []
        for k in range(pool):
            t0 = time.perf_counter()
            env.reset(options={"scene": k})
            settles.append(time.perf_counter() - t0)
            print(f"pool scene {k} (seed {env.scene_seeds[k]}): settled in {settles[-1]:.2f} s")
            scene = env._entry(k).scene
            if model is not None:
                vertices = graph_settings(model).observation == "vertices"
                cloud = scene.cloth if vertices else scene.surface
                states.append(State(cloud, scene.pose, scene.body))
        env.reset(seed=seed)
        valid_s, all_s = [], []
        for k, metric in enumerate(on_blanket_actions(steps, seed)):
            env.reset()
            t0 = time.perf_counter()
            _, reward, *_, info = env.step(unscale_action(metric))
            dt = time.perf_counter() - t0
            all_s.append(dt)
            if info["grasp_valid"]:
                valid_s.append(dt)
            print(
                f"step {k}: {dt:5.2f} s, scene {info['scene']}, grasp valid "
                f"{info['grasp_valid']}, reward {reward:7.1f}, F1 {info['f1']:.2f}"
            )
    finally:
        env.close()
    return {
        "settle_s": statistics.median(settles),
        "env_step_s": statistics.median(valid_s or all_s),
        "valid_steps": len(valid_s),
        "steps": len(all_s),
        "states": states,
    }


def time_model_env(target: str, model, states: list, steps: int, timesteps: int, seed: int) -> dict:
    """Seconds per step of the learned-model env, and timesteps/s of PPO training on it."""
    env = ModelBeddingEnv(target, model, states)
    env.reset(seed=seed)
    times = []
    for metric in on_blanket_actions(steps, seed + 1):
        env.reset()
        t0 = time.perf_counter()
        env.step(unscale_action(metric))
        times.append(time.perf_counter() - t0)
    cfg = replace(PPOConfig(), timesteps=timesteps, n_steps=1000, batch_size=100, seed=seed)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        summary = train_policy(
            target,
            cfg,
            Path(tmp) / "p.pt",
            make_env=lambda _: ModelBeddingEnv(target, model, states),
        )
        train_s = time.perf_counter() - t0
    return {
        "model_step_s": statistics.median(times[1:] or times),
        "model_train_timesteps_per_s": summary["timesteps"] / train_s,
        "model_train_timesteps": summary["timesteps"],
    }


def time_updates(target: str, timesteps: int, seed: int) -> dict:
    cfg = replace(PPOConfig(), timesteps=timesteps, pool_size=4, seed=seed)
    # The fake env alone, the same number of steps, as the rollouts take them.
    env = BeddingEnv(target, pool_size=cfg.pool_size, seed=seed, scene_factory=PaperFoldScene)
    env.build_pool()
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    t0 = time.perf_counter()
    for _ in range(timesteps):
        env.reset()
        env.step(rng.uniform(-1, 1, size=4).astype(np.float32))
    fake_s = (time.perf_counter() - t0) / timesteps
    env.close()

    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        summary = train_policy(target, cfg, Path(tmp) / "p.pt", scene_factory=PaperFoldScene)
        train_s = time.perf_counter() - t0
    steps = summary["timesteps"]
    return {
        "fake_step_s": fake_s,
        "train_s": train_s,
        "train_timesteps": steps,
        "update_overhead_s_per_step": max(train_s / steps - fake_s, 0.0),
    }


def core_hours(timesteps: int, step_s: float, overhead_s: float, pool: int, settle_s: float):
    return (timesteps * (step_s + overhead_s) + pool * settle_s) / 3600


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--target", default="right_lower_leg")
    parser.add_argument("--pool", type=int, default=2)
    parser.add_argument("--steps", type=int, default=6)
    parser.add_argument("--update-timesteps", type=int, default=2000)
    parser.add_argument(
        "--timesteps", type=int, default=PPOConfig().timesteps, help="budget to cost"
    )
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--model", default=str(DEFAULT_MODEL), help="trained model.pt")
    parser.add_argument("--model-steps", type=int, default=200)
    parser.add_argument("--model-timesteps", type=int, default=5000)
    args = parser.parse_args()
    torch.set_num_threads(1)
    logging.basicConfig(level=logging.WARNING)

    model = load_model(args.model)
    sim = time_simulator(args.target, args.pool, args.steps, args.seed, model)
    upd = time_updates(args.target, args.update_timesteps, args.seed)
    mod = time_model_env(
        args.target, model, sim["states"], args.model_steps, args.model_timesteps, args.seed
    )
    default_pool = PPOConfig().pool_size
    cost = {
        n: core_hours(
            n, sim["env_step_s"], upd["update_overhead_s_per_step"], default_pool, sim["settle_s"]
        )
        for n in (args.timesteps, PAPER_TIMESTEPS)
    }
    share = sim["env_step_s"] / (sim["env_step_s"] + upd["update_overhead_s_per_step"])
    result = {
        "env_step_s": round(sim["env_step_s"], 3),
        "settle_s": round(sim["settle_s"], 3),
        "valid_steps": sim["valid_steps"],
        "steps": sim["steps"],
        "fake_step_s": round(upd["fake_step_s"], 5),
        "update_overhead_s_per_step": round(upd["update_overhead_s_per_step"], 5),
        "update_timesteps": upd["train_timesteps"],
        "simulator_share": round(share, 4),
        "timesteps_default": args.timesteps,
        "core_hours_per_policy_default": round(cost[args.timesteps], 2),
        "core_hours_per_policy_paper": round(cost[PAPER_TIMESTEPS], 1),
        "core_hours_all_targets_default": round(10 * cost[args.timesteps], 1),
        "pool_size_default": default_pool,
        "sim_timesteps_per_s": round(
            1 / (sim["env_step_s"] + upd["update_overhead_s_per_step"]), 3
        ),
        "model_step_s": round(mod["model_step_s"], 5),
        "model_timesteps_per_s": round(mod["model_train_timesteps_per_s"], 1),
        "model_vs_sim_timesteps": round(
            mod["model_train_timesteps_per_s"]
            * (sim["env_step_s"] + upd["update_overhead_s_per_step"]),
            1,
        ),
        "model_core_minutes_per_100k": round(1e5 / mod["model_train_timesteps_per_s"] / 60, 1),
        "model": args.model,
        "machine": f"{platform.machine()} {os.cpu_count()} cores, {platform.python_version()}",
    }
    print(
        f"env step {result['env_step_s']} s (simulator), PPO overhead "
        f"{1000 * result['update_overhead_s_per_step']:.2f} ms/step: the simulator is "
        f"{100 * share:.2f}% of the time"
    )
    print(
        f"core-hours per policy: {result['core_hours_per_policy_default']} at "
        f"{args.timesteps} timesteps (pool {default_pool}), "
        f"{result['core_hours_per_policy_paper']} at {PAPER_TIMESTEPS:,} (paper)"
    )
    print(
        f"timesteps per second: {result['sim_timesteps_per_s']} in the simulator, "
        f"{result['model_timesteps_per_s']} on the learned model "
        f"({result['model_vs_sim_timesteps']}x); 100,000 model timesteps = "
        f"{result['model_core_minutes_per_100k']} core-minutes"
    )
    print(json.dumps(result))


if __name__ == "__main__":
    main()
