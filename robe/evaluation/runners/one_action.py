"""The runner of the one-action methods (RoBE, the geometric rule, PPO): plan on the
observation (``robe.planning.methods.plan_with``), execute the action on a fork of the
settled scene, score the outcome."""

from __future__ import annotations

import time

from robe.evaluation.runners.common import Rollout, failed, log, name
from robe.planning.methods import plan_with
from robe.sim.scene import ClothExplodedError


def run(job: Rollout) -> dict:
    """One method on one settled scene: plan, execute (forked), score; one record."""
    record, scene = dict(job.record), job.scene
    t0 = time.perf_counter()
    try:
        result = plan_with(
            job.spec.method,
            job.artifact,
            job.observation(),
            scene.pose,
            scene.body,
            job.target,
            action_space=job.params.action_space,
            seed=job.seed % 2**31,
            plan_config=job.cfg,
        )
    except Exception as err:  # recorded and counted, never dropped
        return failed(job, "the plan failed", err, t0)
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
            "scene %d, %s: the cloth exploded during the action: %s", job.seed, name(record), err
        )
        return {**record, "status": "exploded"}
    score = job.scorer.score(scene.samples.points(outcome.cloth), a)
    valid = float(outcome.grasp_valid)
    record.update(steps=1, f1_step1=score.f1, grasp_valid=valid, grasp_valid_step1=valid)
    return {**record, **score.record()}
