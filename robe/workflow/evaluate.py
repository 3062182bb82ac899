"""The tracked job of one evaluation shard: records to Parquet, a run in MLflow."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from robe.evaluation.rollouts import evaluate_shard, write_records
from robe.workflow.tracking import TrackingConfig, run


def evaluate_tracked(
    params,
    tracking: TrackingConfig,
    out: str | Path,
    model_path: str | None = None,
    policies: dict[str, str] | None = None,
    parent_run: str | Path | None = None,
) -> list[dict]:
    """Evaluate one shard and log it as a child of the model's training run (RoBE)."""
    records = evaluate_shard(params, model_path, policies)
    write_records(records, out)
    parent = json.loads(Path(parent_run).read_text())["run_id"] if parent_run else None
    label = f"{params.method}-{params.variant}" if params.variant else params.method
    name = f"eval-{label}-{params.distribution}-{params.shard}"
    tags = {
        "method": params.method,
        "variant": params.variant,
        "distribution": params.distribution,
        "rule": "evaluate",
    }
    with run(tracking, name, tags=tags, parent_run_id=parent):
        import mlflow

        mlflow.log_params(
            {
                "method": params.method,
                "variant": params.variant,
                "distribution": params.distribution,
                "shard": params.shard,
                "rollouts": params.rollouts,
                "action_space": params.action_space,
            }
        )
        if records:
            f1 = np.array([r["f1"] for r in records])
            mlflow.log_metrics(
                {
                    "f1_mean": float(f1.mean()),
                    "f1_std": float(f1.std()),
                    "rollouts": len(records),
                    "planning_s_mean": float(np.mean([r["planning_s"] for r in records])),
                }
            )
    return records
