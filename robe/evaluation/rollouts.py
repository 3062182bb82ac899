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
"""

from __future__ import annotations

import logging
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from robe.evaluation.records import RECORD_COLUMNS, RECORD_DEFAULTS, optional_columns
from robe.evaluation.scenes import load_settled, rollout_plan, settled_scene
from robe.files import write_parquet
from robe.geometry.outcome import Scorer
from robe.planning.methods import load_method, plan_with
from robe.planning.settings import PlanConfig, planner_settings
from robe.sim.distributions import make_scene
from robe.sim.scene import ClothExplodedError

log = logging.getLogger(__name__)

#: Methods that plan on the group's dynamics model.
MODEL_METHODS = ("robe", "robe_multi", "headroom")


@dataclass(frozen=True)
class MethodSpec:
    """One evaluated method: ``method`` robe, geometric or ppo; ``variant`` the model variant
    (robe) or the PPO policies' environment (sim, model); ``planner`` the objective reading
    of RoBE's CMA-ES (``robe.geometry.objective.READINGS``)."""

    method: str
    variant: str = ""
    planner: str = ""
    #: Only the shard's first N rollouts (a row that decides with fewer paired scenes).
    rollouts: int | None = None


@dataclass(frozen=True)
class EvalParams:
    """One evaluation job: a group of methods on one shard of one distribution."""

    group: str
    methods: tuple[MethodSpec, ...]
    distribution: str
    shard: int
    rollouts: int
    base_seed: int = 0
    action_space: str = "sim"
    plan: dict = field(default_factory=dict)
    sim: dict = field(default_factory=dict)
    #: robe_multi's loop: max_steps, min_gain (``robe.planning.multistep.uncover``).
    multistep: dict = field(default_factory=dict)
    #: The upper-bound rows (``robe.evaluation.ceiling``): the ceiling's CMA-ES budget
    #: (iterations, population) and execution noise (noise, noise_samples), and the
    #: headroom's simulated candidates.
    diagnostics: dict = field(default_factory=dict)


def load_group(
    methods: tuple[MethodSpec, ...], model_path: str | None, policies: dict[str, str]
) -> Callable[[MethodSpec, str], Any]:
    """(method, target) -> what ``plan_with`` needs: the group's dynamics model (robe), the
    target's policy (ppo) or nothing (geometric); each file is read once."""
    kinds = {m.method for m in methods}
    model = load_method("robe", model_path) if kinds & set(MODEL_METHODS) else None
    loaded = {t: load_method("ppo", p) for t, p in policies.items()} if "ppo" in kinds else {}

    def get(spec: MethodSpec, target: str):
        if spec.method in MODEL_METHODS:
            return model
        if spec.method == "ppo":
            return loaded[target]
        return None

    return get


def _observation(spec: MethodSpec, artifact: Any, scene) -> np.ndarray:
    """What the method sees of the blanket: the surface points, or the mesh vertices for a
    model trained on them."""
    if spec.method in MODEL_METHODS:
        from robe.model.files import graph_settings

        if graph_settings(artifact).observation == "vertices":
            return scene.cloth
    return scene.surface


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
            ", ".join(f"{_name(r)} F1 {r['f1']:.2f}" for r in records[-len(specs) :]),
            elapsed,
            elapsed / done * (len(todo) - done),
        )
    return records


def _name(record: dict) -> str:
    return "/".join(x for x in (record["method"], record["variant"], record["planner"]) if x)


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
    """One method on one settled scene: plan, execute (forked), score; one record."""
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
    if spec.method == "robe_multi":
        return _multistep(params, spec, artifact, scene, scorer, target, seed, cfg, record)
    if spec.method in ("ceiling", "headroom"):
        return _upper_bound(params, spec, artifact, scene, scorer, target, seed, cfg, record)
    t0 = time.perf_counter()
    try:
        result = plan_with(
            spec.method,
            artifact,
            _observation(spec, artifact, scene),
            scene.pose,
            scene.body,
            target,
            action_space=params.action_space,
            seed=seed % 2**31,
            plan_config=cfg,
        )
    except Exception as err:  # recorded and counted, never dropped
        log.warning(
            "scene %d, %s: the plan failed: %s\n%s",
            seed,
            _name(record),
            err,
            traceback.format_exc(),
        )
        return {**record, "status": "plan_failed", "planning_s": time.perf_counter() - t0}
    a = result.action
    record.update(
        {f"action_{c}": float(v) for c, v in zip(("gx", "gy", "rx", "ry"), a, strict=True)}
    )
    record["planning_s"] = float(result.seconds)
    record["fallback"] = str(result.extra.get("fallback", ""))
    if result.plan is not None:
        record["predicted_f1"] = float(result.plan.predicted_f1)
        for end in ("low", "high"):
            record[f"predicted_f1_{end}"] = float(getattr(result.plan, f"predicted_f1_{end}"))
    try:
        outcome = scene.apply(a)
    except ClothExplodedError as err:
        log.warning(
            "scene %d, %s: the cloth exploded during the action: %s", seed, _name(record), err
        )
        return {**record, "status": "exploded"}
    score = scorer.score(scene.samples.points(outcome.cloth), a)
    valid = float(outcome.grasp_valid)
    record.update(steps=1, f1_step1=score.f1, grasp_valid=valid, grasp_valid_step1=valid)
    return {**record, **score.record()}


def _upper_bound(
    params: EvalParams,
    spec: MethodSpec,
    model: Any,
    scene,
    scorer: Scorer,
    target: str,
    seed: int,
    cfg: PlanConfig,
    record: dict,
) -> dict:
    """A ceiling or headroom row (``robe.evaluation.ceiling``) on the settled scene."""
    from robe.evaluation import ceiling

    diag = params.diagnostics
    cfg = replace(cfg, action_space=params.action_space, seed=seed % 2**31)
    t0 = time.perf_counter()
    try:
        if spec.method == "ceiling":
            budget = {
                "iterations": int(diag.get("iterations", ceiling.CEILING_ITERATIONS)),
                "population": int(diag.get("population", ceiling.CEILING_POPULATION)),
            }
            row = ceiling.ceiling_row(
                scene,
                scorer,
                target,
                replace(cfg, **budget),
                noise=tuple(float(s) for s in diag.get("noise", ())),
                noise_samples=int(diag.get("noise_samples", 4)),
            )
        else:
            k = int(diag.get("candidates", ceiling.HEADROOM_CANDIDATES))
            obs = _observation(spec, model, scene)
            row = ceiling.headroom_row(model, scene, scorer, obs, target, cfg, k)
    except Exception as err:  # recorded and counted, never dropped
        log.warning(
            "scene %d, %s: failed: %s\n%s", seed, _name(record), err, traceback.format_exc()
        )
        return {**record, "status": "plan_failed", "planning_s": time.perf_counter() - t0}
    row = {**record, **row}
    # A grasp's validity where its outcome was scored, as for every method.
    row["grasp_valid"] = float(row["grasp_valid"]) if row["status"] == "ok" else float("nan")
    return {**row, "grasp_valid_step1": row["grasp_valid"]}


def _multistep(
    params: EvalParams,
    spec: MethodSpec,
    model: Any,
    scene,
    scorer: Scorer,
    target: str,
    seed: int,
    cfg: PlanConfig,
    record: dict,
) -> dict:
    """RoBE in a closed loop (``robe.planning.multistep``) on a fork of the settled scene:
    the actions one after another on the same blanket, each outcome scored from the
    episode's start; the record holds the first action, the scores after the last action
    scored, and the F1 and grasp validity after every step. The loop plans under the same
    config as single-step RoBE (action space, seed), so its first action is RoBE's. A step
    that fails ends the episode with its status; the actions before it keep their F1."""
    from robe.planning.multistep import EpisodeFailed, uncover

    settings = params.multistep
    cfg = replace(cfg, action_space=params.action_space, seed=seed % 2**31)

    def episode(world) -> dict[str, np.ndarray]:
        valid, scores = [], []

        def execute(action: np.ndarray) -> None:
            out = world.apply(action, fork=False)
            scores.append(scorer.score(world.samples.points(out.cloth), action))
            valid.append(float(out.grasp_valid))

        status, error, attempted = "ok", "", None
        try:
            result = uncover(
                model,
                lambda: _observation(spec, model, world),
                execute,
                world.pose,
                world.body,
                target,
                cfg,
                max_steps=int(settings.get("max_steps", 3)),
                min_gain=float(settings.get("min_gain", 0.02)),
            )
        except EpisodeFailed as err:
            result, attempted = err.episode, err.attempted
            exploded = isinstance(err.__cause__, ClothExplodedError)
            status = "exploded" if exploded else "plan_failed"
            error = f"{err}\n" + "".join(traceback.format_exception(err.__cause__))
        # The first action planned, and the prediction of the state the episode reached (as
        # single-step RoBE's record, the attempted action's where none was carried out).
        first = result.plans[0] if result.plans else attempted
        last = result.plans[-1] if result.plans else attempted
        return {
            "status": np.array(status),
            "error": np.array(error),
            "first": np.array(np.full(4, np.nan) if first is None else first.action),
            "valid": np.array(valid, dtype=float),
            "f1s": np.array([s.f1 for s in scores], dtype=float),
            "scores": np.array(_scores(scores[-1]) if scores else np.full(6, np.nan)),
            "predicted": np.array(
                np.full(3, np.nan)
                if last is None
                else [last.predicted_f1, last.predicted_f1_low, last.predicted_f1_high]
            ),
            "planning_s": np.array(result.planning_s),
        }

    t0 = time.perf_counter()
    try:
        out = scene.run_forked(episode)
    except Exception as err:  # the episode itself could not run: nothing was scored
        status = "exploded" if isinstance(err, ClothExplodedError) else "plan_failed"
        log.warning(
            "scene %d, %s: the episode failed: %s\n%s",
            seed,
            _name(record),
            err,
            traceback.format_exc(),
        )
        return {**record, "status": status, "planning_s": time.perf_counter() - t0}
    status = str(out["status"])
    if status != "ok":
        log.warning("scene %d, %s: %s", seed, _name(record), str(out["error"]))
    f1s, valid = out["f1s"].tolist(), out["valid"].tolist()
    record.update(
        {
            f"action_{c}": float(v)
            for c, v in zip(("gx", "gy", "rx", "ry"), out["first"], strict=True)
        }
    )
    record.update({f"f1_step{k + 1}": v for k, v in enumerate(f1s)})
    record.update({f"grasp_valid_step{k + 1}": v for k, v in enumerate(valid)})
    predicted, low, high = out["predicted"].tolist()
    if f1s:
        tp, fn, fp, f1, f1_paper, objective = out["scores"].tolist()
        record.update(tp=int(tp), fn=int(fn), fp=fp, f1=f1, f1_paper=f1_paper, objective=objective)
    return {
        **record,
        "status": status,
        "grasp_valid": valid[0] if valid else float("nan"),
        "steps": len(f1s),
        "predicted_f1": predicted,
        "predicted_f1_low": low,
        "predicted_f1_high": high,
        "planning_s": float(out["planning_s"]),
    }


def _scores(score) -> list[float]:
    """An outcome's record numbers in a fixed order (the child's array of them)."""
    return [score.tp, score.fn, score.fp, score.f1, score.f1_paper, score.objective]


def write_records(records: list[dict], out: str | Path) -> Path:
    """Parquet, written atomically."""
    import pandas as pd

    extra = optional_columns(k for r in records for k in r)
    frame = pd.DataFrame.from_records(records, columns=[*RECORD_COLUMNS, *extra])
    # Numbers that may be missing (NaN) are floats in every file, whatever the rows hold
    # (a grasp's validity is True, False or NaN).
    floats = [c for c, v in RECORD_DEFAULTS.items() if isinstance(v, float)] + extra
    return write_parquet(out, frame.astype(dict.fromkeys(floats, float)))
