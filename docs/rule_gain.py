"""Predicted against simulated gain of RoBE's plans over the geometric rule, from a run's records.

.venv/bin/python docs/rule_gain.py [--records results/eval] [--scenes results/scenes]
    [--variant shipped] [--planner fscore-warm] [--model examples/models/gnn2d-3075fdcc8361.pt]

For every scene that both the RoBE group (its ``--planner`` rows) and geometric ran, the model's
predicted F1 of the rule's own action is computed on the restored settled scene (no action
simulated): the rule's F1 was simulated by the geometric rows, the plan's predicted and
simulated F1 are in its record. Prints per distribution the model's bias on the rule's actions
and on the plans, then the plans' predicted against simulated gain over the rule by bins of
predicted gain and of the plan's distance from the rule's action (the larger of the grasp's
and the release's move, metres); the last line is one JSON object of the headline figures.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import pandas as pd

from robe.evaluation.scenes import settled_cloth
from robe.geometry.objective import f_score
from robe.model.files import graph_settings
from robe.model.loading import load_model
from robe.planning.cmaes import rule_action
from robe.planning.problem import Problem, predict_population
from robe.planning.settings import PlanConfig, planner_settings
from robe.sim.distributions import make_scene

ACTION = ["action_gx", "action_gy", "action_rx", "action_ry"]
GAIN_BINS = [-1.0, 0.0001, 0.05, 0.10, 0.20, 1.0]
DISTANCE_BINS = [-1.0, 0.10, 0.20, 0.40, 3.0]


def rule_prediction(
    model, cloud, pose, body, target: str, cfg: PlanConfig
) -> tuple[float, np.ndarray]:
    """(predicted F1, action) of the geometric rule's action, scored as the planner scores
    its warm start."""
    problem = Problem(cloud, pose, body, target, cfg, graph_settings(model))
    rule = rule_action(cloud, pose, target, problem.low, problem.high)
    disp = predict_population(model, problem, rule[None])
    _, _, _, after = problem.score(rule[None], disp)
    return float(f_score(problem.target_mask, problem.before, after[0], problem.head_mask).f1), rule


def load(records: Path, variant: str, planner: str) -> pd.DataFrame:
    """One row per paired scene: the plan's record beside the rule's simulated F1 and action."""

    def read(group: str) -> pd.DataFrame:
        files = sorted(records.glob(f"{group}/*/shard-*.parquet"))
        if not files:
            raise SystemExit(f"no records under {records}/{group}")
        return pd.concat([pd.read_parquet(f) for f in files], ignore_index=True)

    plans = read(f"robe-{variant}")
    plans = plans[plans["planner"] == planner]
    if plans.empty:
        raise SystemExit(f"no records of planner {planner!r} under {records}/robe-{variant}")
    geo = read("geometric")[["distribution", "scene_seed", "f1", *ACTION]]
    geo = geo.rename(columns={"f1": "sim_rule", **{c: f"rule_{c}" for c in ACTION}})
    return plans.merge(geo, on=["distribution", "scene_seed"], validate="one_to_one")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--records", type=Path, default=Path("results/eval"))
    parser.add_argument("--scenes", type=Path, default=Path("results/scenes"))
    parser.add_argument("--variant", default="shipped")
    parser.add_argument("--planner", default="fscore-warm")
    parser.add_argument("--model", default="examples/models/gnn2d-3075fdcc8361.pt")
    args = parser.parse_args()
    import torch

    torch.set_num_threads(1)
    model = load_model(args.model)
    settings = {k: v for k, v in planner_settings(args.planner).items() if k != "trust"}
    cfg = PlanConfig(**settings)
    df = load(args.records, args.variant, args.planner)
    pred_rule = []
    for row in df.itertuples():
        path = args.scenes / row.distribution / f"shard-{row.shard}.npz"
        cloth = settled_cloth(path, int(row.rollout), int(row.scene_seed))
        with make_scene(row.distribution, int(row.scene_seed), {}, cloth=cloth) as scene:
            f1, rule = rule_prediction(
                model, scene.surface, scene.pose, scene.body, row.target, cfg
            )
        if np.abs(rule - np.array([getattr(row, f"rule_{c}") for c in ACTION])).max() > 1e-6:
            raise SystemExit(f"scene {row.scene_seed}: the rule's action differs from its record")
        pred_rule.append(f1)
    df["pred_rule"] = pred_rule
    df["pred_gain"] = df["predicted_f1"] - df["pred_rule"]
    df["sim_gain"] = df["f1"] - df["sim_rule"]
    plan, rule = df[ACTION].to_numpy(), df[[f"rule_{c}" for c in ACTION]].to_numpy()
    df["distance"] = np.maximum(
        np.hypot(*(plan[:, :2] - rule[:, :2]).T), np.hypot(*(plan[:, 2:] - rule[:, 2:]).T)
    )
    pd.set_option("display.width", 160)
    out: dict = {}
    for dist, g in df.groupby("distribution"):
        print(f"\n{dist}: {len(g)} scenes, planner {args.planner}, model {args.model}")
        bias_rule = float((g["pred_rule"] - g["sim_rule"]).mean())
        bias_plan = float((g["predicted_f1"] - g["f1"]).mean())
        corr = float(np.corrcoef(g["pred_gain"], g["sim_gain"])[0, 1])
        corr_rule = float(np.corrcoef(g["pred_rule"], g["sim_rule"])[0, 1])
        print(
            f"  rule: predicted {g['pred_rule'].mean():.3f}, simulated {g['sim_rule'].mean():.3f}, "
            f"bias {bias_rule:+.3f}, corr {corr_rule:.2f}; plan: predicted "
            f"{g['predicted_f1'].mean():.3f}, simulated {g['f1'].mean():.3f}, bias "
            f"{bias_plan:+.3f}; gain predicted "
            f"{g['pred_gain'].mean():+.3f}, simulated {g['sim_gain'].mean():+.3f} (corr {corr:.2f})"
        )
        for col, bins in (("pred_gain", GAIN_BINS), ("distance", DISTANCE_BINS)):
            table = g.groupby(pd.cut(g[col], bins), observed=True).agg(
                n=("f1", "size"),
                predicted_gain=("pred_gain", "mean"),
                simulated_gain=("sim_gain", "mean"),
            )
            print(f"  by {col}:\n" + table.round(3).to_string().replace("\n", "\n    "))
        out[dist] = {
            "n": len(g),
            "bias_rule": round(bias_rule, 4),
            "bias_plan": round(bias_plan, 4),
            "predicted_gain": round(float(g["pred_gain"].mean()), 4),
            "simulated_gain": round(float(g["sim_gain"].mean()), 4),
            "gain_corr": round(corr, 3),
            "rule_corr": round(corr_rule, 3),
        }
    print(json.dumps(out))


if __name__ == "__main__":
    main()
