"""Training one PPO policy per target with stable-baselines3 (paper Sec. IV-B).

The paper's budget is 1,000,000 timesteps per policy (``config/paper.yaml``); the default is
sized for a workstation. With one-step episodes the discount and GAE do not matter (every
step is terminal: the advantage is r - V(s)). Two environments in parallel (``n_envs = 2``,
one forked subprocess and one pool each) use two cores.
"""

from __future__ import annotations

import logging
import math
import tempfile
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from robe.baselines.ppo.config import PPOConfig
from robe.baselines.ppo.env import BeddingEnv, SceneFactory, _target_index
from robe.baselines.ppo.outcomes import Outcomes
from robe.baselines.ppo.policy import POLICY_FORMAT, activation, save_policy
from robe.geometry.body import TARGETS

log = logging.getLogger(__name__)

UpdateHook = Callable[[dict[str, Any]], None]


_TRAIN_KEYS = {
    "train/policy_gradient_loss": "policy_loss",
    "train/value_loss": "value_loss",
    "train/entropy_loss": "entropy_loss",
    "train/approx_kl": "approx_kl",
    "train/clip_fraction": "clip_fraction",
    "train/explained_variance": "explained_variance",
    "train/std": "action_std",
}


def _make_callback(
    total: int,
    target: str,
    on_update: UpdateHook | None,
    history: list,
    snapshot: Callable[[Any], None] | None = None,
):
    from stable_baselines3.common.callbacks import BaseCallback

    class ReportUpdates(BaseCallback):
        """Collects each rollout's rewards and F-scores; reports after the update that follows."""

        def _on_training_start(self) -> None:
            self._t0 = time.perf_counter()
            self._rewards: list[float] = []
            self._f1: list[float] = []
            self._valid: list[bool] = []
            self._simulated: int | None = None
            self._pending: dict[str, Any] | None = None
            if snapshot is not None:
                snapshot(self.model)

        def _on_rollout_start(self) -> None:
            self._flush()

        def _on_step(self) -> bool:
            for info in self.locals["infos"]:
                if "simulated" in info:  # a simulator's step, or one read from shared outcomes
                    self._simulated = (self._simulated or 0) + bool(info["simulated"])
                if "f1" in info:
                    self._f1.append(float(info["f1"]))
                    self._valid.append(bool(info["grasp_valid"]))
            self._rewards.extend(float(r) for r in np.asarray(self.locals["rewards"]).ravel())
            return True

        def _on_rollout_end(self) -> None:
            self._pending = {
                "timesteps": int(self.num_timesteps),
                "episodes": len(self._rewards),
                "mean_reward": float(np.mean(self._rewards)) if self._rewards else math.nan,
                "max_reward": float(np.max(self._rewards)) if self._rewards else math.nan,
                "mean_f1": float(np.mean(self._f1)) if self._f1 else math.nan,
                "grasp_valid_rate": float(np.mean(self._valid)) if self._valid else math.nan,
            }
            self._rewards, self._f1, self._valid = [], [], []

        def _on_training_end(self) -> None:
            self._flush()

        def _flush(self) -> None:
            if self._pending is None:
                return
            stats, self._pending = self._pending, None
            logged = self.model.logger.name_to_value
            stats.update({v: float(logged[k]) for k, v in _TRAIN_KEYS.items() if k in logged})
            elapsed = time.perf_counter() - self._t0
            stats["updates"] = len(history) + 1
            stats["elapsed_s"] = elapsed
            history.append(stats)
            done = stats["timesteps"]
            # Read steps take no time: the pace is timed on simulated steps alone (the steps
            # still to come are all simulated).
            timed = done if self._simulated is None else self._simulated
            rate = elapsed / timed if timed else None
            pace = (
                f"{rate:.2f} s/step, ~{rate * max(total - done, 0):.0f} s left"
                if rate is not None
                else "no step simulated yet"
            )
            log.info(
                "ppo %s: %d/%d timesteps, mean reward %.1f, mean F1 %.3f, valid grasps %.0f%%, %s",
                target,
                done,
                total,
                stats["mean_reward"],
                stats["mean_f1"],
                100 * stats["grasp_valid_rate"],
                pace,
            )
            if on_update is not None:
                on_update(dict(stats))
            if snapshot is not None:
                snapshot(self.model)

    return ReportUpdates()


def train_policy(
    target: str,
    cfg: PPOConfig,
    out_path: str | Path,
    on_update: UpdateHook | None = None,
    *,
    scene_factory: SceneFactory | None = None,
    sim_config: Any = None,
    make_env: Callable[[int], Any] | None = None,
    snapshots: str | Path | None = None,
    outcomes: Any = None,
    in_process: bool = False,
) -> dict[str, Any]:
    """Train the PPO policy of ``target``; save it to ``out_path``; return a summary.

    ``on_update(stats)`` is called after every PPO update with the rollout's ``timesteps``
    (so far), ``mean_reward``, ``max_reward``, ``mean_f1``, ``grasp_valid_rate``,
    ``episodes`` and the update's losses (``policy_loss``, ``value_loss``, ``approx_kl``,
    ...). The summary has the path, the config, the history of those stats and the time.
    ``scene_factory`` / ``sim_config`` go to each ``BeddingEnv``; with ``n_envs`` > 1 each
    environment runs in its own forked subprocess with its own pool (stream = its index).
    ``make_env(stream)`` replaces the simulator's environment (e.g. ``ModelBeddingEnv``).
    ``snapshots``: a folder that gets the policy as it was before training and after every
    update (``policy-<timesteps>.pt``), to measure what a smaller budget would have given.
    ``outcomes`` (``robe.baselines.ppo.outcomes.Outcomes``) go to every simulator
    environment: steps they hold are read, not simulated (a forked subprocess reads its copy;
    ``in_process`` keeps every environment in this process, so that what they add stays).
    """
    import stable_baselines3
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.logger import Logger
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    _target_index(target)
    out = Path(out_path)

    def env_fn(stream: int) -> Callable[[], Any]:
        def make() -> Any:
            if make_env is not None:
                return make_env(stream)
            return BeddingEnv(
                target,
                distribution=cfg.distribution,
                action_space_name=cfg.action_space,
                pool_size=cfg.pool_size,
                seed=cfg.seed,
                stream=stream,
                scene_factory=scene_factory,
                sim_config=sim_config,
                reading=cfg.reading,
                outcomes=outcomes,
            )

        return make

    threads = torch.get_num_threads()
    if cfg.torch_threads is not None:
        torch.set_num_threads(cfg.torch_threads)
    fns = [env_fn(i) for i in range(cfg.n_envs)]
    subprocesses = cfg.n_envs > 1 and not in_process
    venv = SubprocVecEnv(fns, start_method="fork") if subprocesses else DummyVecEnv(fns)
    history: list[dict[str, Any]] = []
    t0 = time.perf_counter()

    def _meta(model: Any, seconds: float) -> dict[str, Any]:
        return {
            "format": POLICY_FORMAT,
            "target": target,
            "action_space": cfg.action_space,
            "config": cfg.as_dict(),
            "timesteps": int(model.num_timesteps),
            "seconds": seconds,
            "history": list(history),
            "versions": {
                "stable_baselines3": stable_baselines3.__version__,
                "torch": torch.__version__,
            },
        }

    def snapshot(model: Any) -> None:
        path = Path(snapshots) / f"policy-{model.num_timesteps}.pt"
        save_policy(path, _meta(model, time.perf_counter() - t0), model.policy.state_dict())

    try:
        model = PPO(
            "MlpPolicy",
            venv,
            learning_rate=cfg.learning_rate,
            n_steps=cfg.n_steps,
            batch_size=cfg.batch_size,
            n_epochs=cfg.n_epochs,
            ent_coef=cfg.ent_coef,
            clip_range=cfg.clip_range,
            policy_kwargs={
                "net_arch": list(cfg.net_arch),
                "activation_fn": activation(cfg.activation),
            },
            seed=cfg.seed,
            device=cfg.device,
            verbose=0,
        )
        # A logger of our own writing nowhere: SB3's default makes an empty folder under
        # the temp directory for every policy. The callback reads its values in memory.
        model.set_logger(Logger(folder=None, output_formats=[]))
        model.learn(
            total_timesteps=cfg.timesteps,
            callback=_make_callback(
                cfg.timesteps, target, on_update, history, snapshot if snapshots else None
            ),
        )
        seconds = time.perf_counter() - t0
        meta = _meta(model, seconds)
        save_policy(out, meta, model.policy.state_dict())
        shared = _shared_counts(venv) if outcomes is not None else None
    finally:
        venv.close()
        torch.set_num_threads(threads)
    if shared is not None:
        log.info(
            "ppo %s: %d steps read from the shared outcomes, %d simulated",
            target,
            shared["shared_steps"],
            shared["simulated_steps"],
        )
    log.info("ppo %s: %d timesteps in %.0f s, saved %s", target, meta["timesteps"], seconds, out)
    return {
        "path": str(out),
        "target": target,
        "timesteps": meta["timesteps"],
        "seconds": seconds,
        "config": cfg.as_dict(),
        "history": history,
        **(shared or {}),
    }


def _shared_counts(venv: Any) -> dict[str, int]:
    """Steps the environments read from shared outcomes and steps they simulated. Each
    subprocess counts on its own copy; environments in this process share one object."""
    held = {id(o): o for o in venv.get_attr("outcomes")}.values()
    return {
        "shared_steps": sum(o.hits for o in held),
        "simulated_steps": sum(o.misses for o in held),
    }


def first_rollout(
    cfg: PPOConfig,
    scene: dict[str, Any],
    *,
    scene_factory: SceneFactory | None = None,
    sim_config: Any = None,
) -> Outcomes:
    """The simulated outcomes of the rollout every target's policy collects before its first
    update (``robe.baselines.ppo.outcomes``): the actions depend on the shared seed and
    scenes, not on the target, so any target's training draws them; the update that follows
    is thrown away. ``scene`` labels what the scene seeds mean (distribution, simulator)."""
    outcomes = Outcomes(scene, record=True)
    first = replace(cfg, timesteps=cfg.n_steps * cfg.n_envs)
    with tempfile.TemporaryDirectory() as tmp:
        train_policy(
            TARGETS[0],
            first,
            Path(tmp) / "policy.pt",
            scene_factory=scene_factory,
            sim_config=sim_config,
            outcomes=outcomes,
            in_process=True,
        )
    log.info("first rollout: %d simulated outcomes", len(outcomes))
    return outcomes
