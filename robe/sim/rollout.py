"""Simulate one rollout and write it to disk: shared by ``robe simulate`` and the workflow."""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from robe.files import write_npz
from robe.geometry.bed import check_action
from robe.sim.distributions import make_scene, variation

log = logging.getLogger(__name__)

#: Arrays of a rollout file, all float32 but ``grasp_valid`` (bool).
ROLLOUT_KEYS = ("cloth_initial", "cloth_final", "pose", "body", "action", "grasp_valid")


@dataclass(frozen=True)
class RolloutRequest:
    distribution: str
    seed: int
    action: tuple[float, float, float, float]
    sim: dict = field(default_factory=dict)


def simulate_to_file(request: RolloutRequest, out: str | Path, png: str | Path | None = None):
    """Build the scene, apply the action, write the arrays (and a picture); return the outcome."""
    variation(request.distribution)  # unknown names fail before the slow build
    action = check_action(request.action)
    if Path(out).suffix != ".npz":
        raise ValueError(f"the output must be an .npz file, got {out}")
    log.info("building scene %s/%d", request.distribution, request.seed)
    with make_scene(request.distribution, request.seed, request.sim) as scene:
        log.info(
            "settled in %.1f s (%d steps); executing %s",
            scene.build_seconds,
            scene.settle_steps,
            action.round(3).tolist(),
        )
        outcome = scene.apply(action)
        log.info("done: grasp valid %s, %d steps", outcome.grasp_valid, outcome.steps)
        write_npz(
            out,
            cloth_initial=scene.cloth.astype(np.float32),
            cloth_final=outcome.cloth.astype(np.float32),
            pose=scene.pose.astype(np.float32),
            body=scene.body.astype(np.float32),
            action=action.astype(np.float32),
            grasp_valid=np.array(outcome.grasp_valid),
        )
        if png:
            from robe.sim.picture import draw_rollout

            draw_rollout(
                png,
                scene.capsules,
                scene.cloth,
                outcome.cloth,
                action,
                title=f"{request.distribution} seed {request.seed}",
            )
    return outcome
