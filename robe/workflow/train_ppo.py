"""The tracked job of one PPO policy: its learning curve and policy file in MLflow.

``env`` "sim" trains in the simulator (the paper's baseline); "model" on the learned
dynamics model (``robe.baselines.ppo.model_env``), from the training distribution's settled
scenes that the data collection simulated.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from robe.baselines.ppo.config import PPOConfig
from robe.baselines.ppo.training import train_policy
from robe.files import write_json
from robe.workflow.tracking import TrackingConfig, run

log = logging.getLogger(__name__)


def model_states(model, manifest: str | Path, pool_size: int) -> list:
    """The first ``pool_size`` settled scenes of the training split, observed as the model
    was trained to observe them."""
    from robe.baselines.ppo.model_env import State
    from robe.data.dataset import load_split, observed
    from robe.model.files import graph_settings

    arrays, _, mesh = load_split(manifest, "train", limit=pool_size)
    return [
        State(observed(c, graph_settings(model), mesh), p, b)
        for c, p, b in zip(arrays["cloth_initial"], arrays["pose"], arrays["body"], strict=True)
    ]


def outcome_scenes(cfg: PPOConfig, sim: dict | None) -> dict:
    """What the scene seeds of the simulator's pool mean: the label of a shared rollout."""
    return {"distribution": cfg.distribution, "sim": dict(sim or {})}


def record_first_rollout(settings: dict, out: str | Path, *, sim: dict | None = None) -> int:
    """Simulate the rollout that every target's policy collects before its first update
    (``robe.baselines.ppo.outcomes``) and write its outcomes to ``out``; their number."""
    from robe.baselines.ppo.training import first_rollout

    cfg = PPOConfig.from_mapping(settings)
    outcomes = first_rollout(cfg, outcome_scenes(cfg, sim), sim_config=sim or None)
    outcomes.save(out)
    return len(outcomes)


def train_ppo(
    target: str,
    settings: dict,
    tracking: TrackingConfig,
    out_policy: str | Path,
    out_run: str | Path,
    *,
    env: str = "sim",
    sim: dict | None = None,
    model_path: str | Path | None = None,
    manifest: str | Path | None = None,
    outcomes: str | Path | None = None,
) -> dict:
    """Train the PPO policy of one target in ``env``, its curves logged to MLflow.
    ``outcomes``: the shared first rollout's file (``record_first_rollout``), for "sim"."""
    cfg = PPOConfig.from_mapping(settings)
    make_env = None
    shared = None
    if outcomes is not None:
        from robe.baselines.ppo.outcomes import Outcomes

        shared = Outcomes.load(outcomes, outcome_scenes(cfg, sim))
    if env == "model":
        from robe.baselines.ppo.model_env import ModelBeddingEnv
        from robe.planning.methods import load_method

        model = load_method("robe", model_path)
        states = model_states(model, manifest, cfg.pool_size)
        log.info("ppo %s on the model %s: %d pooled scenes", target, model_path, len(states))

        def make_env(stream: int) -> ModelBeddingEnv:
            return ModelBeddingEnv(
                target, model, states, action_space_name=cfg.action_space, reading=cfg.reading
            )
    elif env != "sim":
        raise ValueError(f"unknown PPO environment {env!r}; choose sim or model")
    name = f"ppo-{env}-{target}"
    tags = {"method": "ppo", "env": env, "target": target, "rule": f"train_ppo_{env}"}
    with run(tracking, name, tags=tags) as active:
        import mlflow

        mlflow.log_params(
            {"target": target, "env": env, **{k: str(v) for k, v in cfg.as_dict().items()}}
        )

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

        summary = train_policy(
            target,
            cfg,
            out_policy,
            on_update,
            sim_config=sim or None,
            make_env=make_env,
            outcomes=shared,
        )
        if shared is not None:
            counts = {k: summary[k] for k in ("shared_steps", "simulated_steps")}
            mlflow.log_metrics({k: float(v) for k, v in counts.items()})
            expected = min(cfg.n_steps * cfg.n_envs, cfg.timesteps)
            if counts["shared_steps"] < expected:
                log.warning(
                    "ppo %s: only %d of the first rollout's %d steps were in %s: the shared "
                    "rollout was made with other settings (or on a machine that rounds "
                    "differently); the rest were simulated here",
                    target,
                    counts["shared_steps"],
                    expected,
                    outcomes,
                )
        mlflow.log_artifact(str(out_policy))
        run_id = active.info.run_id
    write_json(
        out_run,
        {
            "run_id": run_id,
            "target": target,
            "env": env,
            "run_name": name,
            "seconds": summary.get("seconds"),
            **{k: summary[k] for k in ("shared_steps", "simulated_steps") if k in summary},
        },
    )
    return summary
