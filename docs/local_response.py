"""How the simulated and the predicted F1 change when the geometric rule's action is moved a little.

.venv/bin/python docs/local_response.py [--records results/eval] [--scenes results/scenes]
    [--model examples/models/gnn2d-3075fdcc8361.pt] [--distributions training combo]
    [--scenes-per 10] [--radii 0.02 0.05 0.10] [--directions 3] [--seed 0] [--csv FILE]

The planner's gains over the rule are moves of a few centimetres to a few decimetres away from
the rule's action. This asks, on settled evaluation scenes the geometric rows ran, whether the
simulated F1 changes smoothly over such moves and whether the model predicts the change: per
scene, the rule's action (its record's) and ``--directions`` moves of each length in
``--radii`` (metres, a uniform direction in the 4-D action space, clipped into the plan's
space, from ``--seed``) are each simulated on the restored scene and predicted by the model,
scored as the evaluation and the planner score them. The rule's action simulated again must
give its record's F1 exactly (the restore is exact). Per distribution and move length it
prints the simulated change's mean size and spread, the predicted change's, their
correlation (plain and of ranks), how often they agree in sign (where the simulated F1
changed by more than 0.01), and the model's bias on the moved actions; the last
line is one JSON object of these figures.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

from robe.evaluation.scenes import settled_cloth
from robe.files import write_text
from robe.geometry.objective import f_score
from robe.geometry.outcome import Scorer
from robe.model.files import graph_settings
from robe.model.loading import load_model
from robe.planning.problem import Problem, predict_population
from robe.planning.settings import PlanConfig
from robe.sim.distributions import make_scene

ACTION = ["action_gx", "action_gy", "action_rx", "action_ry"]


def moves(rule: np.ndarray, radii, directions: int, rng, low, high) -> np.ndarray:
    """(len(radii) * directions, 4) actions at each distance from ``rule`` in uniform
    directions, clipped into [low, high]."""
    out = []
    for r in radii:
        u = rng.standard_normal((directions, 4))
        out.append(np.clip(rule + r * u / np.linalg.norm(u, axis=1, keepdims=True), low, high))
    return np.concatenate(out)


def predicted_f1(model, problem: Problem, actions: np.ndarray) -> np.ndarray:
    """The model's predicted F1 of each action, as the planner scores a population."""
    _, _, _, after = problem.score(actions, predict_population(model, problem, actions))
    mask, before, head = problem.target_mask, problem.before, problem.head_mask
    return np.array([f_score(mask, before, a, head).f1 for a in after])


def summary(g: pd.DataFrame) -> dict:
    """The figures of one distribution and move length."""
    sim, pred = g["sim_change"], g["pred_change"]
    moved, many = sim.abs() > 0.01, len(g) > 2
    return {
        "n": len(g),
        "sim_change_abs": round(float(sim.abs().mean()), 4),
        "sim_change_std": round(float(sim.std(ddof=1)), 4) if many else None,
        "pred_change_abs": round(float(pred.abs().mean()), 4),
        "pred_change_std": round(float(pred.std(ddof=1)), 4) if many else None,
        "corr": round(float(np.corrcoef(pred, sim)[0, 1]), 3) if many else None,
        # Rank correlation: a few large changes (a grasp moved off the cloth) dominate the
        # plain one, the planner's small moves this.
        "rank_corr": round(float(pred.corr(sim, method="spearman")), 3) if many else None,
        "sign_agrees": round(float((np.sign(pred[moved]) == np.sign(sim[moved])).mean()), 3)
        if moved.any()
        else None,
        "bias": round(float((g["pred"] - g["sim"]).mean()), 4),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--records", type=Path, default=Path("results/eval"))
    parser.add_argument("--scenes", type=Path, default=Path("results/scenes"))
    parser.add_argument("--model", default="examples/models/gnn2d-3075fdcc8361.pt")
    parser.add_argument("--distributions", nargs="+", default=["training", "combo"])
    parser.add_argument("--scenes-per", type=int, default=10)
    parser.add_argument("--radii", type=float, nargs="+", default=[0.02, 0.05, 0.10])
    parser.add_argument("--directions", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--csv", type=Path, help="also write every moved action's row here")
    args = parser.parse_args()
    import torch

    torch.set_num_threads(1)  # a forked rollout of a process whose thread pool ran can hang
    model = load_model(args.model)
    cfg = PlanConfig()
    rng = np.random.default_rng(args.seed)
    rows, t0 = [], time.perf_counter()
    for dist in args.distributions:
        files = sorted((args.records / "geometric" / dist).glob("shard-*.parquet"))
        if not files:
            sys.exit(f"no geometric records under {args.records}/geometric/{dist}")
        geo = pd.concat([pd.read_parquet(f) for f in files], ignore_index=True)
        geo = geo[geo["status"] == "ok"].sort_values(["shard", "rollout"])
        for k, rec in enumerate(geo.head(args.scenes_per).itertuples()):
            path = args.scenes / dist / f"shard-{rec.shard}.npz"
            cloth = settled_cloth(path, int(rec.rollout), int(rec.scene_seed))
            rule = np.array([getattr(rec, c) for c in ACTION])
            with make_scene(dist, int(rec.scene_seed), {}, cloth=cloth) as scene:
                problem = Problem(
                    scene.surface, scene.pose, scene.body, rec.target, cfg, graph_settings(model)
                )
                actions = np.vstack(
                    [rule, moves(rule, args.radii, args.directions, rng, problem.low, problem.high)]
                )
                pred = predicted_f1(model, problem, actions)
                scorer = Scorer(
                    scene.surface, scene.pose, scene.body, rec.target, reading="reference"
                )
                sim = np.array(
                    [
                        scorer.score(scene.samples.points(scene.apply(a).cloth), a).f1
                        for a in actions
                    ]
                )
            if sim[0] != rec.f1:
                sys.exit(
                    f"scene {rec.scene_seed}: the rule's F1 {sim[0]} is not its record's {rec.f1}"
                )
            radii = np.repeat(args.radii, args.directions)
            for j in range(1, len(actions)):
                rows.append(
                    {
                        "distribution": dist,
                        "scene_seed": int(rec.scene_seed),
                        "target": rec.target,
                        "radius": radii[j - 1],
                        "sim": sim[j],
                        "pred": pred[j],
                        "sim_change": sim[j] - sim[0],
                        "pred_change": pred[j] - pred[0],
                    }
                )
            print(
                f"{dist} scene {k + 1}/{args.scenes_per} ({rec.target}): rule F1 {sim[0]:.3f} "
                f"(predicted {pred[0]:.3f}); {time.perf_counter() - t0:.0f} s elapsed",
                flush=True,
            )
    df = pd.DataFrame(rows)
    if args.csv:
        write_text(args.csv, df.to_csv(index=False))
    out: dict = {}
    for (dist, radius), g in df.groupby(["distribution", "radius"], sort=False):
        out.setdefault(dist, {})[f"{radius:g}"] = s = summary(g)
        print(f"{dist}, moves of {radius:g} m: " + ", ".join(f"{k} {v}" for k, v in s.items()))
    print(json.dumps(out))


if __name__ == "__main__":
    main()
