"""What every runner shares: the job's description (``MethodSpec``, ``EvalParams``), one
rollout's inputs (``Rollout``), the observation a method sees, and the record of a failure."""

from __future__ import annotations

import logging
import time
import traceback
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from robe.geometry.outcome import Scorer
from robe.planning.settings import PlanConfig

#: The runners' log (the evaluation job's, as the shard loop's).
log = logging.getLogger(__name__)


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


@dataclass(frozen=True)
class Rollout:
    """One method on one settled scene: what its runner is given."""

    params: EvalParams
    spec: MethodSpec
    #: The group's dynamics model, the target's PPO policy, or None.
    artifact: Any
    scene: Any
    scorer: Scorer
    target: str
    seed: int
    #: The method's planner settings (its planner name's over the job's ``plan``).
    cfg: PlanConfig
    #: The record's fields known before planning (``robe.evaluation.records``' defaults).
    record: dict
    #: Whether the method plans on the dynamics model (whose observation it then sees).
    on_model: bool = False

    @property
    def planned(self) -> PlanConfig:
        """The settings a search runs under: the job's action space, the scene's seed."""
        return replace(self.cfg, action_space=self.params.action_space, seed=self.seed % 2**31)

    def observation(self, scene: Any = None) -> np.ndarray:
        """What the method sees of the blanket (``scene``: default the settled one): the
        surface points, or the mesh vertices for a model trained on them."""
        scene = self.scene if scene is None else scene
        if self.on_model:
            from robe.model.files import graph_settings

            if graph_settings(self.artifact).observation == "vertices":
                return scene.cloth
        return scene.surface


def name(record: dict) -> str:
    """A record's method, variant and planner, for the log."""
    return "/".join(x for x in (record["method"], record["variant"], record["planner"]) if x)


def failed(job: Rollout, what: str, err: Exception, t0: float, status: str = "plan_failed"):
    """The record of a rollout that raised (counted with F1 0, never dropped), its traceback
    logged."""
    log.warning(
        "scene %d, %s: %s: %s\n%s", job.seed, name(job.record), what, err, traceback.format_exc()
    )
    return {**job.record, "status": status, "planning_s": time.perf_counter() - t0}
