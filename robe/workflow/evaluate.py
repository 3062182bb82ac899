"""The tracked job of one evaluation shard: records to Parquet, a run in MLflow."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from robe.evaluation.rollouts import EvalParams, evaluate_shard, write_records
from robe.workflow.tracking import TrackingConfig, run


def evaluate_tracked(
    params: EvalParams,
    tracking: TrackingConfig,
    out: str | Path,
    model_path: str | None = None,
    policies: dict[str, str] | None = None,
    parent_run: str | Path | None = None,
    scenes: str | Path | None = None,
) -> list[dict]:
    """Evaluate one shard of a group and log it, as a child of the model's training run for a
    RoBE group; per method of the group its mean F1 and failure counts. ``scenes``: the
    shard's settled-scenes file (``robe.evaluation.scenes``)."""
    import torch

    # One core per job (the rule's threads), and a forked simulation child never inherits a
    # busy thread pool.
    torch.set_num_threads(1)
    records = evaluate_shard(params, model_path, policies, scenes)
    write_records(records, out)
    parent = json.loads(Path(parent_run).read_text())["run_id"] if parent_run else None
    name = f"eval-{params.group}-{params.distribution}-{params.shard}"
    tags = {"group": params.group, "distribution": params.distribution, "rule": "evaluate"}
    with run(tracking, name, tags=tags, parent_run_id=parent):
        import mlflow

        mlflow.log_params(
            {
                "group": params.group,
                "methods": ", ".join(
                    "/".join(x for x in (m.method, m.variant, m.planner) if x)
                    for m in params.methods
                ),
                "distribution": params.distribution,
                "shard": params.shard,
                "rollouts": params.rollouts,
                "action_space": params.action_space,
            }
        )
        for spec in params.methods:
            mine = [
                r
                for r in records
                if (r["method"], r["variant"], r["planner"])
                == (spec.method, spec.variant, spec.planner)
            ]
            if not mine:
                continue
            key = "_".join(x for x in (spec.method, spec.variant, spec.planner) if x)
            f1 = np.array([r["f1"] for r in mine])
            mlflow.log_metrics(
                {
                    f"{key}.f1_mean": float(f1.mean()),
                    f"{key}.f1_std": float(f1.std()),
                    f"{key}.rollouts": len(mine),
                    f"{key}.failed": sum(r["status"] != "ok" for r in mine),
                    f"{key}.planning_s_mean": float(np.nanmean([r["planning_s"] for r in mine])),
                }
            )
    return records
