"""Uncover, look again, uncover more: RoBE in a closed loop of up to ``MAX_STEPS`` actions.

After each executed action the blanket is observed again and the next action is planned on
the new cloud for the same episode: the objective and the F-score count from the coverage at
the episode's start (``plan(..., covered_before=...)``), so the planner goes for the target
points still covered and is penalised for covering again what is already bare. The loop stops
once the best next action's predicted F1 gains less than ``min_gain`` over leaving the
blanket as it is, or after ``max_steps`` actions. The first plan is single-step RoBE's own
call (same cloud, config and seed, the coverage read by the model's own graph settings), so
the multi-step row differs from RoBE's only by what the later steps add; the start's coverage
is the one that plan counted from, whatever the model's mode.

A robot driver and the evaluation call ``uncover`` alike, with two callables: ``observe()``
returns the current cloud (N, 3) and ``execute(action)`` carries an action out. ``robe plan``
stays single-step (a robot calls it again with a new cloud). A step that raises ends the
episode with ``EpisodeFailed``, which carries what was done before it: the actions already
executed stay executed, and their outcome is what the episode reached.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from robe.geometry.objective import f_score
from robe.geometry.outcome import TargetPoints
from robe.model.files import graph_settings
from robe.planning.cmaes import PlanResult, plan
from robe.planning.problem import observed_coverage
from robe.planning.settings import PlanConfig

#: The most actions one episode may take.
MAX_STEPS = 3
#: Why an episode stopped: its budget, a predicted gain under ``min_gain``, a step raised.
STOPS = ("max_steps", "small_gain", "failed")


@dataclass(frozen=True)
class Episode:
    """What the loop did.

    ``actions[k]`` was executed as ``plans[k]`` planned it; ``stopped`` is one of ``STOPS``;
    ``declined`` is the plan not executed because its predicted gain was under ``min_gain``
    (None otherwise); ``start`` the body points' coverage every step counted from (None if
    the first plan never finished); ``planning_s`` the seconds spent planning (the plans and
    the stop rule's reading of the coverage, not observing or executing, so that it times
    what single-step RoBE's ``planning_s`` times).
    """

    actions: list[np.ndarray]
    plans: list[PlanResult]
    stopped: str
    planning_s: float
    start: np.ndarray | None = None
    declined: PlanResult | None = None

    @property
    def steps(self) -> int:
        return len(self.actions)


class EpisodeFailed(RuntimeError):
    """A step of the loop raised (the error is ``__cause__``). ``episode`` holds what was
    done before it (``stopped`` "failed"), ``step`` the failed step (0 = the first),
    ``phase`` what failed in it ("plan", "execute" or "observe") and ``attempted`` the plan
    whose execution failed (None unless ``phase`` is "execute")."""

    def __init__(
        self,
        episode: Episode,
        step: int,
        phase: str,
        error: BaseException,
        attempted: PlanResult | None = None,
    ) -> None:
        super().__init__(
            f"step {step + 1} of the loop failed to {phase} after {episode.steps} "
            f"action(s): {type(error).__name__}: {error}"
        )
        self.episode, self.step, self.phase, self.attempted = episode, step, phase, attempted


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
    """Plan, execute and observe again until the predicted gain is small (module docstring).
    Raises ``EpisodeFailed`` (with the partial episode) when a step raises."""
    check_steps(max_steps, min_gain)
    cfg = cfg or PlanConfig()
    points = TargetPoints.of(pose, body, target)
    graph = graph_settings(model)
    actions: list[np.ndarray] = []
    plans: list[PlanResult] = []
    start: np.ndarray | None = None
    planning, step, phase, result = 0.0, 0, "observe", None
    try:
        cloud = observe()
        for step in range(max_steps):
            phase = "plan"
            t0 = time.perf_counter()
            result = plan(
                model,
                cloud,
                pose,
                body,
                target,
                replace(cfg, seed=cfg.seed + step),
                covered_before=start,  # None at first: the plan reads it as single-step does
            )
            if step == 0:
                start = result.covered_before
            else:
                now = observed_coverage(cloud, points.points, graph, cfg.cover_radius)
                gain = (
                    result.predicted_f1
                    - f_score(points.target_mask, start, now, points.head_mask).f1
                )
            planning += time.perf_counter() - t0
            if step > 0 and gain < min_gain:
                return Episode(actions, plans, "small_gain", planning, start, result)
            phase = "execute"
            execute(result.action)
            actions.append(result.action)
            plans.append(result)
            if step + 1 < max_steps:
                phase = "observe"
                cloud = observe()
    except Exception as err:
        partial = Episode(list(actions), list(plans), "failed", planning, start)
        attempted = result if phase == "execute" else None
        raise EpisodeFailed(partial, step, phase, err, attempted) from err
    return Episode(actions, plans, "max_steps", planning, start)
