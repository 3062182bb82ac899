"""Upper bounds of the planner, measured in the simulator: diagnostic rows, never methods.

* ``ceiling``: CMA-ES exactly as the planner runs it (same start, same objective reading),
  but every candidate scored on its *simulated* outcome instead of the model's prediction:
  what a perfect model would give under that reading, at a small budget (each candidate is
  one pick-and-place in a fork of the settled scene). The row's F1 is that of the action with
  the best simulated objective; ``f1_best_seen`` is the best F1 among all candidates tried.
  A reading whose ceiling does not clear a baseline cannot beat it with any model.
* ``headroom``: RoBE's own search on the learned model, then the ``candidates`` best distinct
  candidates by predicted objective simulated: the F1 a perfect ranking of the planner's own
  candidates would reach (the row's F1 and action are the best of them). If it does not clear
  a baseline, the limit is the objective or the search, not the model's ranking.

With execution noise (``noise``: standard deviations in metres), the ceiling's chosen action
and the geometric rule's action are each simulated again at ``noise_samples`` Gaussian
offsets, the same offsets for both: whether the room a perfect model would find survives a
robot that misses its pick and place by a centimetre or two, or is a narrow spike of the
simulated F1 that only an exact search of the simulator can hit.

The objective of a simulated outcome is computed on the same voxel nodes as the planner's
prediction (``robe.planning.problem.Problem``), so it is the value a perfect model would have
predicted; F1 is scored by the evaluation's scorer, as every other row.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from robe.evaluation.records import noise_field
from robe.geometry.outcome import Scorer
from robe.planning.cmaes import Search, plan, rule_action, search, start_point
from robe.planning.problem import FORBIDDEN, Problem
from robe.planning.settings import PlanConfig
from robe.sim.scene import ClothExplodedError

#: Budget of the ceiling's CMA-ES: iterations x population simulated candidates.
CEILING_ITERATIONS = 6
CEILING_POPULATION = 8
#: Candidates the headroom row simulates.
HEADROOM_CANDIDATES = 8


@dataclass(frozen=True)
class Simulated:
    """Candidates executed in the simulator: metric ``actions`` (E, 4), their simulated
    ``objective`` (E,) under the plan's reading, evaluation ``f1`` (E,), ``grasp_valid`` (E,)
    and the final surface nodes' records (``scores``: ``OutcomeScore.record()`` dicts)."""

    actions: np.ndarray
    objective: np.ndarray
    f1: np.ndarray
    grasp_valid: np.ndarray
    scores: list[dict]


class _Simulator:
    """Scores candidates on a settled scene: each action in its own fork, the outcome read on
    the problem's nodes (objective) and by the evaluation's scorer (F1)."""

    def __init__(self, scene, problem: Problem, scorer: Scorer) -> None:
        self.scene, self.problem, self.scorer = scene, problem, scorer
        self.actions: list[np.ndarray] = []
        self.objective: list[float] = []
        self.f1: list[float] = []
        self.valid: list[bool] = []
        self.scores: list[dict] = []

    def __call__(self, actions: np.ndarray) -> np.ndarray:
        totals = np.empty(len(actions))
        for b, a in enumerate(actions):
            try:
                out = self.scene.apply(a)
            except ClothExplodedError:  # never chosen, never the best seen
                totals[b] = FORBIDDEN
                self._keep(a, FORBIDDEN, 0.0, False, {})
                continue
            surface = self.scene.samples.points(out.cloth)
            disp = self.problem.read(surface) - self.problem.nodes
            totals[b] = float(self.problem.score(a[None], disp[None])[0][0])
            score = self.scorer.score(surface, a)
            self._keep(a, totals[b], score.f1, bool(out.grasp_valid), score.record())
        return totals

    def _keep(self, a, total: float, f1: float, valid: bool, score: dict) -> None:
        self.actions.append(np.asarray(a, dtype=float))
        self.objective.append(float(total))
        self.f1.append(float(f1))
        self.valid.append(valid)
        self.scores.append(score)

    def result(self) -> Simulated:
        return Simulated(
            np.array(self.actions).reshape(-1, 4),
            np.array(self.objective),
            np.array(self.f1),
            np.array(self.valid, dtype=bool),
            self.scores,
        )


def simulated_search(
    scene, scorer: Scorer, target: str, cfg: PlanConfig
) -> tuple[Search, Simulated]:
    """CMA-ES over the simulator (the ceiling): ``cfg`` as the planner's (reading, start,
    action space), its budget ``cfg.iterations`` x ``cfg.population`` simulated candidates."""
    problem = Problem(scene.surface, scene.pose, scene.body, target, cfg)
    sim = _Simulator(scene, problem, scorer)
    start = start_point(problem, scene.surface, scene.pose, target, cfg)
    found = search(sim, problem, start, cfg, try_start=cfg.start == "geometric")
    return found, sim.result()


def simulate_top(scene, scorer: Scorer, found: Search, cfg: PlanConfig, k: int) -> Simulated:
    """The ``k`` best distinct candidates of a model-planned search, each simulated."""
    problem = Problem(scene.surface, scene.pose, scene.body, scorer.target, cfg)
    sim = _Simulator(scene, problem, scorer)
    sim(found.actions[found.top(k)])
    return sim.result()


def execution_offsets(seed: int, sigma: float, samples: int) -> np.ndarray:
    """(samples, 4) metric offsets of a pick-and-place executed with Gaussian error ``sigma``
    per coordinate: standard normal draws of the scene's seed scaled by ``sigma``, so every
    noise level and both actions of a scene share them (paired, nested comparisons)."""
    unit = np.random.default_rng([seed, 9]).standard_normal((samples, 4))
    return sigma * unit


def noisy_f1(scene, scorer: Scorer, action: np.ndarray, offsets: np.ndarray, low, high) -> float:
    """Mean simulated F1 of ``action`` executed at each offset, clipped into the action space
    [low, high] (a grasp or release at the bed's edge cannot land beyond it); an exploded
    cloth is left out, NaN if every one exploded."""
    f1 = []
    for d in offsets:
        a = np.clip(np.asarray(action, dtype=float) + d, low, high)
        try:
            out = scene.apply(a)
        except ClothExplodedError:
            continue
        f1.append(scorer.score(scene.samples.points(out.cloth), a).f1)
    return float(np.mean(f1)) if f1 else float("nan")


def ceiling_row(
    scene,
    scorer: Scorer,
    target: str,
    cfg: PlanConfig,
    noise: tuple[float, ...] = (),
    noise_samples: int = 4,
) -> dict:
    """The ceiling's record fields: the best-objective action's simulated scores, the best F1
    seen, the candidates simulated; with ``noise``, per level the mean F1 of that action and
    of the rule's action under execution noise (``f1_<level>``, ``rule_f1_<level>``) and the
    rule's exact F1 (``rule_f1``)."""
    t0 = time.perf_counter()
    _, sim = simulated_search(scene, scorer, target, cfg)
    best = int(np.argmax(sim.objective))  # the first best, as the search kept it
    row = _row(sim, best, time.perf_counter() - t0, predicted=float("nan"))
    if noise and sim.scores[best]:
        space = cfg.space()  # the search's own action space, as its Problem holds it
        rule = rule_action(scene.surface, scene.pose, target, *space)
        row["rule_f1"] = noisy_f1(scene, scorer, rule, np.zeros((1, 4)), *space)
        for sigma in noise:
            offsets = execution_offsets(cfg.seed, sigma, noise_samples)
            level = noise_field(sigma)
            row[f"f1_{level}"] = noisy_f1(scene, scorer, sim.actions[best], offsets, *space)
            row[f"rule_f1_{level}"] = noisy_f1(scene, scorer, rule, offsets, *space)
    return row


def headroom_row(
    model, scene, scorer: Scorer, observation: np.ndarray, target: str, cfg: PlanConfig, k: int
) -> dict:
    """The headroom's record fields: RoBE's plan on the model, its ``k`` best distinct
    candidates simulated; the best of them by simulated F1 (a perfect ranking's pick)."""
    t0 = time.perf_counter()
    res = plan(model, observation, scene.pose, scene.body, target, cfg, keep_search=True)
    sim = simulate_top(scene, scorer, res.search, cfg, k)
    best = int(np.argmax(sim.f1))
    return _row(sim, best, time.perf_counter() - t0, predicted=res.predicted_f1)


def _row(sim: Simulated, best: int, seconds: float, predicted: float) -> dict:
    a = sim.actions[best]
    return {
        **{f"action_{c}": float(v) for c, v in zip(("gx", "gy", "rx", "ry"), a, strict=True)},
        **sim.scores[best],
        "grasp_valid": bool(sim.grasp_valid[best]),
        "predicted_f1": predicted,
        "f1_best_seen": float(sim.f1.max()),
        "simulated": len(sim.f1),
        "steps": 1,
        "f1_step1": float(sim.f1[best]),
        "planning_s": seconds,
        # Every candidate's cloth exploded: nothing was scored.
        **({} if sim.scores[best] else {"status": "exploded"}),
    }
