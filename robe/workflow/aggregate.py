"""The tracked job of one aggregation-round shard: the round's planner, the shard, and a
run in MLflow.

The round's planner (``round_planner``) is ordered here, where the workflow may plan: data
collection (``robe.data.aggregate``) takes the actions it is given and simulates them.

The run (``collect-<variant>-<shard>``) is a child of the training run of the model that
planned, and logs that model's planned-action bias on the round's fresh scenes: the mean
predicted minus simulated F1 of its plans, the number the round is meant to drive to zero.
"""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np

from robe.data.aggregate import Chooser, RoundParams, collect_round_shard
from robe.workflow.tracking import TrackingConfig, run


def round_planner(params: RoundParams, model_path: str | Path) -> Chooser:
    """The round's choice of actions per scene: plan with the model at ``model_path`` (the
    round's planner, seeded by the scene), then the exploration candidates."""
    from robe.model.loading import load_model
    from robe.planning.cmaes import plan
    from robe.planning.settings import PlanConfig, planner_settings

    model = load_model(model_path)
    cfg = replace(
        PlanConfig(**params.plan),
        **planner_settings(params.planner),
        action_space=params.action_space,
    )

    def choose(scene, target: str, seed: int) -> tuple[list[np.ndarray], float]:
        res = plan(
            model,
            scene.surface,
            scene.pose,
            scene.body,
            target,
            replace(cfg, seed=seed % 2**31),
            keep_search=True,
        )
        return exploration(scene, res, params.actions_per_scene), float(res.predicted_f1)

    return choose


def collect_round_tracked(
    params: RoundParams,
    variant: str,
    model_path: str | Path,
    model_run: str | Path,
    tracking: TrackingConfig,
    out: str | Path,
    sidecar: str | Path,
) -> dict:
    """Collect the shard, then log it under the planning model's run."""
    meta = collect_round_shard(params, round_planner(params, model_path), out, sidecar)
    parent = json.loads(Path(model_run).read_text())["run_id"]
    name = f"collect-{variant}-{params.shard}"
    tags = {"variant": variant, "rule": "collect_round", "round": str(params.round)}
    with run(tracking, name, tags=tags, parent_run_id=parent):
        import mlflow

        mlflow.log_params(
            {
                "round": params.round,
                "shard": params.shard,
                "planner": params.planner,
                "scenes": params.scenes,
                "actions_per_scene": params.actions_per_scene,
            }
        )
        metrics = {"samples": meta["samples"], "exploded": meta["exploded"]}
        if meta["planned_bias"] is not None:
            metrics |= {"planned_f1": meta["planned_f1"], "planned_bias": meta["planned_bias"]}
        mlflow.log_metrics(metrics)
    return meta


def exploration(scene, res, n: int) -> list[np.ndarray]:
    """The plan, then, for exploration, the search's best distinct candidates by predicted
    objective (``Search.top``) whose grasp holds cloth (the simulator's rule), up to ``n``
    actions: what the planner would take if the model ranked them a little differently,
    which is where the model's errors decide the outcome."""
    actions = [np.asarray(res.action, dtype=float)]
    for i in res.search.top(4 * n):
        if len(actions) == n:
            break
        a = res.search.actions[i]
        if any(np.allclose(a, b) for b in actions) or scene.grasp_point(a[:2]) is None:
            continue
        actions.append(np.asarray(a, dtype=float))
    return actions
