"""The evaluation grid: rollouts of one method on one shard of one distribution.

A rollout: build scene ``seed`` of the distribution, draw its target, ask the method for an
action from the observation (the full-resolution cloud, the pose and the measurements),
execute the action in the simulator, and score the outcome. Scene seeds and targets are
functions of (base seed, distribution, shard, rollout) only, shared by every method, so the
cells of the grid are paired.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from robe.evaluation.records import RECORD_COLUMNS
from robe.files import write_parquet
from robe.geometry.body import TARGETS
from robe.geometry.outcome import score_outcome
from robe.planning.methods import load_method, plan_with
from robe.sim.distributions import DISTRIBUTIONS, make_scene
from robe.sim.scene import ClothExplodedError

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class EvalParams:
    method: str
    distribution: str
    shard: int
    rollouts: int
    variant: str = ""
    base_seed: int = 0
    action_space: str = "sim"
    plan: dict = field(default_factory=dict)
    sim: dict = field(default_factory=dict)


def rollout_plan(base_seed: int, distribution: str, shard: int, n: int) -> list[tuple[int, str]]:
    """(scene seed, target) of each rollout of a shard: the same for every method."""
    # 100 + index keeps evaluation seeds apart from data collection's SeedSequences.
    ss = np.random.SeedSequence([base_seed, 100 + DISTRIBUTIONS.index(distribution), shard])
    rng = np.random.default_rng(ss)
    # Drawn rollout by rollout, so that more rollouts per shard extend the list unchanged.
    draws = [
        (int(rng.integers(0, 2**31 - 1)), int(rng.integers(0, len(TARGETS)))) for _ in range(n)
    ]
    return [(seed, TARGETS[t]) for seed, t in draws]


def method_models(method: str, model_path: str | None, policies: dict[str, str]):
    """target -> what ``plan_with`` needs: one model for every target (robe), the target's
    policy (ppo) or nothing (geometric)."""
    if method == "ppo":
        loaded = {t: load_method("ppo", p) for t, p in policies.items()}
        return lambda target: loaded[target]
    model = load_method(method, model_path)
    return lambda target: model


def evaluate_shard(
    params: EvalParams, model_path: str | None = None, policies: dict[str, str] | None = None
) -> list[dict]:
    """Run the shard's rollouts; one record (``RECORD_COLUMNS``) per rollout."""
    from robe.planning.settings import PlanConfig

    models = method_models(params.method, model_path, policies or {})
    plan_cfg = PlanConfig(**params.plan) if params.plan else PlanConfig()
    records = []
    t0 = time.perf_counter()
    todo = rollout_plan(params.base_seed, params.distribution, params.shard, params.rollouts)
    for k, (seed, target) in enumerate(todo):
        try:
            scene = make_scene(params.distribution, seed, params.sim)
        except ClothExplodedError as err:
            log.warning("rollout %d: scene %d exploded while settling, skipped: %s", k, seed, err)
            continue
        with scene:
            result = plan_with(
                params.method,
                models(target),
                scene.cloth,
                scene.pose,
                scene.body,
                target,
                action_space=params.action_space,
                seed=seed % 2**31,
                iterations=plan_cfg.iterations,
                plan_config=plan_cfg,
            )
            try:
                outcome = scene.apply(result.action, fork=False)
            except ClothExplodedError as err:
                log.warning("rollout %d: cloth exploded during the action: %s", k, err)
                continue
            scores = score_outcome(
                scene.cloth, outcome.cloth, scene.pose, scene.body, target, result.action
            ).record()
        a = result.action
        records.append(
            {
                "method": params.method,
                "variant": params.variant,
                "distribution": params.distribution,
                "shard": params.shard,
                "rollout": k,
                "scene_seed": seed,
                "target": target,
                "action_gx": float(a[0]),
                "action_gy": float(a[1]),
                "action_rx": float(a[2]),
                "action_ry": float(a[3]),
                "grasp_valid": bool(outcome.grasp_valid),
                **scores,
                "predicted_f1": (
                    float("nan") if result.predicted_f1 is None else float(result.predicted_f1)
                ),
                "planning_s": float(result.seconds),
            }
        )
        elapsed = time.perf_counter() - t0
        log.info(
            "rollout %d/%d %s: %s F1 %.2f (predicted %s), plan %.2f s; %.0f s elapsed",
            k + 1,
            len(todo),
            target,
            params.method,
            scores["f1"],
            "-" if result.predicted_f1 is None else f"{result.predicted_f1:.2f}",
            result.seconds,
            elapsed,
        )
    return records


def write_records(records: list[dict], out: str | Path) -> Path:
    """Parquet, written under a temporary name and renamed."""
    import pandas as pd

    frame = pd.DataFrame.from_records(records, columns=list(RECORD_COLUMNS))
    return write_parquet(out, frame)


def split_method(label: str) -> tuple[str, str]:
    """An evaluation method label -> (method, variant): "robe-gnn2d" -> ("robe", "gnn2d")."""
    method, _, variant = label.partition("-")
    return method, variant
