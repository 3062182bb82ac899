"""Uncover, look again, uncover more: RoBE in a closed loop of up to ``MAX_STEPS`` actions.

After each executed action the blanket is observed again and the next action is planned on
the new cloud for the same episode: the objective and the F-score count from the coverage at
the episode's start (``plan(..., covered_before=...)``), so the planner goes for the target
points still covered and is penalised for covering again what is already bare. The loop stops
once the best next action's predicted F1 gains less than ``min_gain`` over leaving the
blanket as it is, or after ``max_steps`` actions. The first action is exactly single-step
RoBE's (same cloud, coverage, seed), so the multi-step row differs from RoBE's only by what
the later steps add.

A robot driver and the evaluation call ``uncover`` alike, with two callables: ``observe()``
returns the current cloud (N, 3) and ``execute(action)`` carries an action out. ``robe plan``
stays single-step (a robot calls it again with a new cloud).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from robe.data.cloud import process_observation
from robe.data.dataset import NODES_OF
from robe.geometry.objective import covered, f_score
from robe.geometry.outcome import TargetPoints
from robe.model.files import graph_settings
from robe.planning.cmaes import PlanResult, plan
from robe.planning.settings import PlanConfig

#: The most actions one episode may take.
MAX_STEPS = 3


@dataclass(frozen=True)
class Episode:
    """What the loop did: the actions executed, each plan, and why it stopped."""

    actions: list[np.ndarray]
    plans: list[PlanResult]
    stopped: str
    seconds: float

    @property
    def steps(self) -> int:
        return len(self.actions)


def check_steps(max_steps: int, min_gain: float) -> None:
    """``ValueError`` for a step budget outside 1..MAX_STEPS or a negative gain threshold."""
    if not isinstance(max_steps, int | np.integer) or not 1 <= max_steps <= MAX_STEPS:
        raise ValueError(f"max_steps must be an integer from 1 to {MAX_STEPS}, got {max_steps!r}")
    if not (np.isfinite(min_gain) and min_gain >= 0):
        raise ValueError(f"min_gain must be a non-negative number, got {min_gain!r}")


def uncover(
    model,
    observe: Callable[[], np.ndarray],
    execute: Callable[[np.ndarray], object],
    pose: np.ndarray,
    body: np.ndarray,
    target: str,
    cfg: PlanConfig | None = None,
    *,
    max_steps: int = MAX_STEPS,
    min_gain: float = 0.02,
) -> Episode:
    """Plan, execute and observe again until the predicted gain is small (module docstring)."""
    check_steps(max_steps, min_gain)
    cfg = cfg or PlanConfig()
    t0 = time.perf_counter()
    points = TargetPoints.of(pose, body, target)
    graph = graph_settings(model)

    def coverage(cloud: np.ndarray) -> np.ndarray:
        nodes = process_observation(
            np.asarray(cloud, dtype=float), graph["voxel"], nodes=NODES_OF[graph["observation"]]
        ).initial
        return covered(points.points, nodes[:, :2], cfg.cover_radius)

    cloud = observe()
    start = coverage(cloud)
    actions, plans, stopped = [], [], "max_steps"
    for step in range(max_steps):
        result = plan(
            model,
            cloud,
            pose,
            body,
            target,
            replace(cfg, seed=cfg.seed + step),
            covered_before=start,
        )
        if step > 0:
            now = f_score(points.target_mask, start, coverage(cloud), points.head_mask).f1
            if result.predicted_f1 - now < min_gain:
                stopped = "small_gain"
                break
        execute(result.action)
        actions.append(result.action)
        plans.append(result)
        if step + 1 < max_steps:
            cloud = observe()
    return Episode(actions, plans, stopped, time.perf_counter() - t0)
