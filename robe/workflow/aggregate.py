"""The tracked job of one aggregation-round shard: the shard, and a run in MLflow.

The run (``collect-<variant>-<shard>``) is a child of the training run of the model that
planned, and logs that model's planned-action bias on the round's fresh scenes: the mean
predicted minus simulated F1 of its plans, the number the round is meant to drive to zero.
"""

from __future__ import annotations

import json
from pathlib import Path

from robe.data.aggregate import RoundParams, collect_round_shard
from robe.workflow.tracking import TrackingConfig, run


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
    meta = collect_round_shard(params, model_path, out, sidecar)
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
