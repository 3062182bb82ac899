"""One entry point for every method (RoBE, geometric, PPO): observation in, action out.

Used by ``robe plan`` and by the evaluation, so that both call the methods the same way.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from robe.geometry.body import body_points, head_mask, target_mask
from robe.geometry.cloud import process_observation
from robe.geometry.objective import covered

METHODS = ("robe", "geometric", "ppo")
#: Fields of a plan's JSON that ``MethodResult`` holds as its own.
_OWN = ("action", "target", "objective", "predicted_f1", "seconds")


@dataclass(frozen=True)
class MethodResult:
    """A method's action for one observation, with what it predicts where it can."""

    method: str
    target: str
    action: np.ndarray
    seconds: float
    pose: np.ndarray
    body: np.ndarray
    cloth_2d: np.ndarray
    predicted_cloth: np.ndarray | None = None
    predicted_objective: float | None = None
    predicted_f1: float | None = None
    extra: dict[str, Any] = field(default_factory=dict)
    #: RoBE's plan behind it (``robe.planning.cmaes.PlanResult``), unrounded; else None.
    plan: Any = None

    def to_json(self) -> dict[str, Any]:
        out = {
            "method": self.method,
            "target": self.target,
            "action": [round(float(v), 5) for v in self.action],
            "seconds": round(self.seconds, 4),
        }
        if self.predicted_objective is not None:
            out["predicted_objective"] = round(self.predicted_objective, 4)
            out["predicted_f1"] = round(float(self.predicted_f1), 4)
        out.update(self.extra)
        return out

    def draw(self, path: str | Path) -> Path:
        """The predicted outcome (RoBE) or the action over the current cloth (others)."""
        from robe.geometry.picture import draw_outcome

        bp = body_points(self.pose, self.body)
        after_cloth = self.cloth_2d if self.predicted_cloth is None else self.predicted_cloth
        after = covered(bp.points, after_cloth[:, :2])
        title = f"{self.method}: {self.target}"
        if self.plan is not None and self.plan.ensemble:
            title += (
                f" (members' mean F1 {self.predicted_f1:.2f}; drawn: member "
                f"{self.plan.predicted_cloth_member}'s prediction)"
            )
        elif self.predicted_f1 is not None:
            title += f" (predicted F1 {self.predicted_f1:.2f})"
        return draw_outcome(
            path,
            bp.points,
            target_mask(self.target, bp.segments),
            head_mask(bp.segments),
            after,
            self.cloth_2d[:, :2],
            after_cloth[:, :2],
            self.action,
            title,
        )


def load_method(method: str, path: str | Path | None):
    """What ``plan_with`` needs for ``method``, read from ``path``: the dynamics model (robe),
    a PPO policy (ppo) or nothing (geometric). Files are read without executing code."""
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; choose one of {', '.join(METHODS)}")
    if method == "geometric":
        return None
    if path is None:
        raise ValueError(f"method {method!r} needs a model file")
    if method == "robe":
        from robe.model.loading import load_model

        return load_model(path)
    from robe.baselines.ppo.policy import load_policy

    return load_policy(path)


def plan_with(
    method: str,
    model,
    cloud: np.ndarray,
    pose: np.ndarray,
    body: np.ndarray,
    target: str,
    *,
    action_space: str | None = None,
    seed: int | None = None,
    iterations: int | None = None,
    plan_config=None,
) -> MethodResult:
    """The action of ``method`` for a raw (N, 3) cloud and a person (pose 28, body 9).

    ``model`` is the dynamics model (robe), a loaded PPO policy (ppo) or None (geometric).
    ``plan_config`` (a ``PlanConfig``; default ``PlanConfig()``) is the planner's settings, and
    the baselines read its action space; ``action_space``, ``seed`` and ``iterations`` override
    it only where given, so a caller's config is never replaced by a default behind its back.
    """
    from dataclasses import replace

    from robe.planning.settings import PlanConfig

    t0 = time.perf_counter()
    given = {"action_space": action_space, "seed": seed, "iterations": iterations}
    cfg = replace(plan_config or PlanConfig(), **{k: v for k, v in given.items() if v is not None})
    if method == "robe":
        from robe.planning.cmaes import plan

        res = plan(model, cloud, pose, body, target, cfg)
        return MethodResult(
            "robe",
            target,
            res.action,
            res.seconds,  # the planner's own clock, without the one-off library imports
            pose,
            body,
            res.initial_cloth,
            res.predicted_cloth,
            res.objective,
            res.predicted_f1,
            # What the planner reports, under the names of ``PlanResult.to_json`` (an
            # ensemble's interval, spread and risk-adjusted score included).
            {k: v for k, v in res.to_json().items() if k not in _OWN},
            plan=res,
        )
    cloth_2d = process_observation(np.asarray(cloud, dtype=float)).initial
    if method == "geometric":
        from robe.baselines.geometric import geometric_action

        geo = geometric_action(pose, cloud, target, cfg.action_space)
        return MethodResult(
            "geometric",
            target,
            geo.action,
            time.perf_counter() - t0,
            pose,
            body,
            cloth_2d,
            extra={"strategy": geo.strategy, "fallback": geo.fallback},
        )
    if method == "ppo":
        from robe.baselines.ppo.policy import ppo_action

        if model.target != target:
            raise ValueError(f"this PPO policy was trained for {model.target!r}, not {target!r}")
        action = ppo_action(model, pose, cfg.action_space)
        return MethodResult("ppo", target, action, time.perf_counter() - t0, pose, body, cloth_2d)
    raise ValueError(f"unknown method {method!r}; choose one of {', '.join(METHODS)}")
