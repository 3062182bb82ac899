"""The evaluation grid: rollouts of one group of methods on one shard of one distribution.

A group is the methods that read the same trained artifact: one RoBE model under each of its
planner settings, the geometric rule, one set of PPO policies. A group is one job per shard,
so a changed model reruns only its own evaluations. Every group restores each scene from the
shard's settled-scenes file (``robe.evaluation.scenes``: settled once, for every group), and
within the job the restored scene serves each of the group's methods exactly
(``Scene.apply`` forks it).

A rollout: restore scene ``seed`` of the distribution (``rollout_plan``), give each method the
observation (the blanket's surface points, or the mesh vertices for a model trained on them,
plus the pose and the measurements), execute its action in the simulator, and score the
outcome on the surface points (``robe.geometry.outcome``). Scene seeds and targets are
functions of (base seed, distribution, shard, rollout) only and shared by every method, so
the grid is paired; targets cycle through the ten in order, so every cell holds each target
equally often and rollout k has the same target in every distribution.

Nothing is dropped: a plan that raises and an action whose cloth explodes are recorded with
their ``status`` and F1 0 (a closed loop with the F1 its earlier actions reached), and their
traceback is logged; a scene that explodes while settling is replaced, for every method
alike, by the next seed of its own stream. ``planning_s`` times planning alone for every
method, never the simulator; a grasp's validity is recorded for the actions executed only.

Each method's rollout is its runner's (``robe.evaluation.runners``, named by the table of
methods, ``robe.evaluation.methods``); this module holds the shard's loop around them.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

from robe.evaluation.methods import method_of
from robe.evaluation.records import RECORD_COLUMNS, RECORD_DEFAULTS, optional_columns
from robe.evaluation.runners import closed_loop, one_action, upper_bound
from robe.evaluation.runners.common import EvalParams, MethodSpec, Rollout, name
from robe.evaluation.scenes import load_settled, rollout_plan, settled_scene
from robe.files import write_parquet
from robe.geometry.outcome import Scorer
from robe.planning.methods import load_method
from robe.planning.settings import PlanConfig, planner_settings
from robe.sim.distributions import make_scene

__all__ = ["EvalParams", "MethodSpec", "evaluate_shard", "load_group", "write_records"]

log = logging.getLogger(__name__)
#: The runners, by the name the table of methods gives them.
RUNNERS: dict[str, Callable[[Rollout], dict]] = {
    r.__name__.rpartition(".")[2]: r.run for r in (closed_loop, one_action, upper_bound)
}


def load_group(
    methods: tuple[MethodSpec, ...], model_path: str | None, policies: dict[str, str]
) -> Callable[[MethodSpec, str], Any]:
    """(method, target) -> what the method's runner plans with: the group's dynamics model,
    the target's policy or nothing (``robe.evaluation.methods``' inputs); each file is read
    once."""
    inputs = {method_of(m.method).inputs for m in methods}
    model = load_method("robe", model_path) if "model" in inputs else None
    loaded = {t: load_method("ppo", p) for t, p in policies.items()} if "policies" in inputs else {}

    def get(spec: MethodSpec, target: str):
        needs = method_of(spec.method).inputs
        if needs == "model":
            return model
        if needs == "policies":
            return loaded[target]
        return None

    return get


def evaluate_shard(
    params: EvalParams,
    model_path: str | None = None,
    policies: dict[str, str] | None = None,
    scenes: str | None = None,
) -> list[dict]:
    """Run the shard's rollouts for every method of the group; one record each
    (``RECORD_COLUMNS``). ``scenes``: the shard's settled-scenes file
    (``robe.evaluation.scenes.settle_shard``), each scene restored from it; without it every
    scene is settled here."""
    import torch

    # One core per job, and never a busy thread pool in the parent when a rollout forks: a
    # forked child of a process whose OpenMP pool has run can hang on its first forward.
    torch.set_num_threads(1)
    artifacts = load_group(params.methods, model_path, policies or {})
    base_plan = PlanConfig(**params.plan)
    records = []
    t0 = time.perf_counter()
    todo = rollout_plan(params.base_seed, params.distribution, params.shard, params.rollouts)
    settled = None
    if scenes is not None:
        settled = load_settled(
            scenes,
            params.distribution,
            params.shard,
            params.base_seed,
            params.rollouts,
            params.sim,
        )
    for k, (seed, target) in enumerate(todo):
        if settled is None:
            scene, seed = settled_scene(
                params.distribution, seed, params.base_seed, params.shard, k, params.sim
            )
        else:
            seed = int(settled[0][k])
            scene = make_scene(params.distribution, seed, params.sim, cloth=settled[1][k])
        with scene:
            scorer = Scorer(scene.surface, scene.pose, scene.body, target, reading="reference")
            specs = [s for s in params.methods if s.rollouts is None or k < s.rollouts]
            for spec in specs:
                rec = _rollout(
                    params, spec, artifacts(spec, target), scene, scorer, target, seed, base_plan
                )
                records.append({**rec, "rollout": k})
        elapsed = time.perf_counter() - t0
        done = k + 1
        log.info(
            "rollout %d/%d (%s, scene %d): %s; %.0f s elapsed, ~%.0f s left",
            done,
            len(todo),
            target,
            seed,
            ", ".join(f"{name(r)} F1 {r['f1']:.2f}" for r in records[-len(specs) :]),
            elapsed,
            elapsed / done * (len(todo) - done),
        )
    return records


def _rollout(
    params: EvalParams,
    spec: MethodSpec,
    artifact: Any,
    scene,
    scorer: Scorer,
    target: str,
    seed: int,
    base_plan: PlanConfig,
) -> dict:
    """One method on one settled scene, by its runner (``robe.evaluation.methods``)."""
    record = {
        **RECORD_DEFAULTS,
        "method": spec.method,
        "variant": spec.variant,
        "planner": spec.planner,
        "distribution": params.distribution,
        "shard": params.shard,
        "scene_seed": seed,
        "target": target,
        "fn": int(scorer.target_mask.sum()),
    }
    cfg = replace(base_plan, **planner_settings(spec.planner)) if spec.planner else base_plan
    m = method_of(spec.method)
    job = Rollout(
        params, spec, artifact, scene, scorer, target, seed, cfg, record, m.inputs == "model"
    )
    return RUNNERS[m.runner](job)


def write_records(records: list[dict], out: str | Path) -> Path:
    """Parquet, written atomically."""
    import pandas as pd

    extra = optional_columns(k for r in records for k in r)
    frame = pd.DataFrame.from_records(records, columns=[*RECORD_COLUMNS, *extra])
    # Numbers that may be missing (NaN) are floats in every file, whatever the rows hold
    # (a grasp's validity is True, False or NaN).
    floats = [c for c, v in RECORD_DEFAULTS.items() if isinstance(v, float)] + extra
    return write_parquet(out, frame.astype(dict.fromkeys(floats, float)))
