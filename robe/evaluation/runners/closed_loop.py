"""The runner of RoBE in a closed loop (``robe.planning.multistep``) on a fork of the settled
scene: the actions one after another on the same blanket, each outcome scored from the
episode's start.

The record holds the first action, the scores after the last action scored, and the F1 and
grasp validity after every step. The loop plans under the same config as single-step RoBE
(action space, seed), so its first action is RoBE's. A step that fails ends the episode with
its status; the actions before it keep their F1.
"""

from __future__ import annotations

import time
import traceback

import numpy as np

from robe.evaluation.runners.common import Rollout, failed, log, name
from robe.sim.scene import ClothExplodedError


def run(job: Rollout) -> dict:
    """One closed-loop episode on a fork of the settled scene; one record."""
    t0 = time.perf_counter()
    try:
        out = job.scene.run_forked(lambda world: _episode(job, world))
    except Exception as err:  # the episode itself could not run: nothing was scored
        status = "exploded" if isinstance(err, ClothExplodedError) else "plan_failed"
        return failed(job, "the episode failed", err, t0, status)
    record = dict(job.record)
    status = str(out["status"])
    if status != "ok":
        log.warning("scene %d, %s: %s", job.seed, name(record), str(out["error"]))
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


def _episode(job: Rollout, world) -> dict[str, np.ndarray]:
    """The loop in the forked child: what it reached, as arrays for the parent."""
    from robe.planning.multistep import EpisodeFailed, uncover

    settings = job.params.multistep
    valid, scores = [], []

    def execute(action: np.ndarray) -> None:
        out = world.apply(action, fork=False)
        scores.append(job.scorer.score(world.samples.points(out.cloth), action))
        valid.append(float(out.grasp_valid))

    status, error, attempted = "ok", "", None
    try:
        result = uncover(
            job.artifact,
            lambda: job.observation(world),
            execute,
            world.pose,
            world.body,
            job.target,
            job.planned,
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


def _scores(score) -> list[float]:
    """An outcome's record numbers in a fixed order (the child's array of them)."""
    return [score.tp, score.fn, score.fp, score.f1, score.f1_paper, score.objective]
