"""The tracked job of one PPO policy: training curves and the policy file in MLflow."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from robe.baselines.ppo.config import PPOConfig
from robe.baselines.ppo.training import train_policy
from robe.files import write_json
from robe.workflow.tracking import TrackingConfig, run

log = logging.getLogger(__name__)


def train_ppo(
    target: str,
    settings: dict,
    tracking: TrackingConfig,
    out_policy: str | Path,
    out_run: str | Path,
    sim: dict | None = None,
) -> dict:
    """Train the PPO policy of one target, its curves logged to MLflow."""
    cfg = PPOConfig.from_mapping(settings)
    with run(
        tracking, f"ppo-{target}", tags={"method": "ppo", "target": target, "rule": "train_ppo"}
    ) as active:
        import mlflow

        mlflow.log_params({"target": target, **{k: str(v) for k, v in cfg.as_dict().items()}})

        def on_update(record: dict) -> None:
            step = int(record["timesteps"])
            mlflow.log_metrics(
                {
                    k: float(v)
                    for k, v in record.items()
                    if k != "timesteps" and np.isfinite(float(v))
                },
                step=step,
            )
            log.info(
                "ppo %s: %d/%d timesteps, mean reward %.1f, mean F1 %.2f",
                target,
                step,
                cfg.timesteps,
                record["mean_reward"],
                record["mean_f1"],
            )

        summary = train_policy(target, cfg, out_policy, on_update, sim_config=sim or None)
        mlflow.log_artifact(str(out_policy))
        run_id = active.info.run_id
    write_json(
        out_run,
        {
            "run_id": run_id,
            "target": target,
            "run_name": f"ppo-{target}",
            "seconds": summary.get("seconds"),
        },
    )
    return summary
