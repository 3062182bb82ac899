"""The RoBE planner: CMA-ES over the learned cloth model against the coverage objective.

Given a blanket point cloud, a person's pose and measurements and a target, find the
pick-and-place (grasp x, grasp y, release x, release y) that uncovers the target and little
else. CMA-ES searches a [-1, 1]^4 normalisation of the action space; each population is one
batched model call (the candidates share one graph) and its coverage is scored vectorised by
the planning problem (``robe.planning.problem``); this module is the search: its start,
trust region, jitter and stopping.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field, replace
from typing import Any

import numpy as np

from robe.geometry.bed import unscale_action
from robe.model.files import graph_settings
from robe.planning.problem import (
    Problem,
    population_objective,
    predict_population,
    predicted_coverage,
)
from robe.planning.settings import PlanConfig

#: CMA-ES starting means in the normalised space, per target region (the reference's).
START_MEANS = {
    "right_arm": (0.5, -0.4, 0.0, 0.0),
    "right_lower_leg": (0.5, 0.5, 0.0, 0.0),
    "right_leg": (0.5, 0.5, 0.0, 0.0),
    "left_arm": (-0.5, -0.4, 0.0, 0.0),
    "left_lower_leg": (-0.5, 0.5, 0.0, 0.0),
    "left_leg": (-0.5, 0.5, 0.0, 0.0),
    "upper_body": (0.0, 0.0, 0.0, 0.5),
    "entire_body": (0.0, 0.0, 0.0, 0.5),
    "both_lower_legs": (0.0, 0.0, 0.0, -0.5),
    "lower_body": (0.0, 0.0, 0.0, -0.5),
}


@dataclass(frozen=True)
class PlanResult:
    """A plan: the best action found and what the model predicts of it.

    One model: ``objective`` and ``terms`` are O and its terms of the predicted outcome,
    ``predicted_f1`` its F1, ``predicted_cloth`` the predicted nodes, ``score`` = ``objective``.

    An ensemble: ``objective``, ``terms`` and ``predicted_f1`` are the members' means (each
    member's prediction scored on its own), ``objective_std`` the members' standard deviation
    of O, ``predicted_f1_low`` / ``_high`` the calibrated interval of their F1, and ``score``
    what CMA-ES maximised: the members' mean O minus ``risk`` times their standard deviation.
    ``predicted_cloth`` is the prediction of member ``predicted_cloth_member``, the member
    whose F1 is nearest the members' mean: an outcome a member does predict (the members'
    mean node positions are no member's outcome, and their coverage is not the mean F1).
    """

    action: np.ndarray
    objective: float
    predicted_f1: float
    predicted_cloth: np.ndarray
    initial_cloth: np.ndarray
    evaluations: int
    iterations: int
    seconds: float
    stopped_early: bool
    target: str
    terms: dict[str, float] = field(default_factory=dict)
    #: What CMA-ES maximised (see the class docstring).
    score: float = float("nan")
    #: The body points' coverage O and F1 counted from (``plan(..., covered_before=...)``,
    #: else the coverage under the observed cloud), (P,) bool.
    covered_before: np.ndarray | None = None
    #: The calibrated interval of an ensemble's members' predicted F1 (NaN for one model).
    predicted_f1_low: float = float("nan")
    predicted_f1_high: float = float("nan")
    #: An ensemble's: the members' standard deviation of O, the risk weight of ``score``,
    #: the member whose prediction ``predicted_cloth`` is (NaN, NaN, -1 for one model).
    objective_std: float = float("nan")
    risk: float = float("nan")
    predicted_cloth_member: int = -1
    #: Every candidate CMA-ES tried (``plan(..., keep_search=True)``), else None.
    search: Search | None = None

    @property
    def ensemble(self) -> bool:
        """Whether an ensemble made the plan (its members' figures are set)."""
        return self.predicted_cloth_member >= 0

    def to_json(self) -> dict[str, Any]:
        members = {}
        if self.ensemble:
            members = {
                "predicted_f1_interval": [
                    round(self.predicted_f1_low, 4),
                    round(self.predicted_f1_high, 4),
                ],
                "objective_std": round(self.objective_std, 4),
                "risk": self.risk,
                "score": round(self.score, 4),
                "predicted_cloth_member": self.predicted_cloth_member,
            }
        return {
            "action": [round(float(v), 5) for v in self.action],
            "target": self.target,
            "objective": round(self.objective, 4),
            "predicted_f1": round(self.predicted_f1, 4),
            **members,
            "terms": {k: round(v, 4) for k, v in self.terms.items()},
            "evaluations": self.evaluations,
            "iterations": self.iterations,
            "seconds": round(self.seconds, 4),
            "stopped_early": self.stopped_early,
        }


@dataclass(frozen=True)
class Search:
    """One CMA-ES run: every candidate it tried (normalised ``zs`` (E, 4), metric
    ``actions`` (E, 4), objective ``values`` (E,), in the order tried), the index of the best,
    the iterations run and whether it stopped at ``stop_at``."""

    zs: np.ndarray
    actions: np.ndarray
    values: np.ndarray
    best: int
    iterations: int
    stopped_early: bool

    def top(self, k: int, min_distance: float = 0.05) -> np.ndarray:
        """Indices of up to ``k`` best candidates, each at least ``min_distance`` (in the
        normalised space) from every better one kept: the best distinct actions tried."""
        kept: list[int] = []
        for i in np.argsort(-self.values, kind="stable"):
            if len(kept) == k:
                break
            if all(np.linalg.norm(self.zs[i] - self.zs[j]) >= min_distance for j in kept):
                kept.append(int(i))
        return np.array(kept, dtype=int)


def start_point(problem: Problem, cloud, pose, target: str, cfg: PlanConfig) -> np.ndarray:
    """Where CMA-ES starts, in [-1, 1]^4: the reference's mean for the target's region, or
    the geometric baseline's action (``cfg.start``)."""
    if cfg.start == "reference":
        return np.asarray(START_MEANS[target], dtype=float)
    action = rule_action(cloud, pose, target, problem.low, problem.high)
    return np.clip(unscale_action(action, (problem.low, problem.high)), -1.0, 1.0)


def rule_action(cloud, pose, target: str, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """The geometric rule's action in the sim space, clipped into a plan's (which may be
    smaller): where the warm start and the trust region sit."""
    from robe.baselines.geometric import geometric_action

    return np.clip(geometric_action(pose, cloud, target).action, low, high)


def jitter_offsets(cfg: PlanConfig) -> np.ndarray:
    """(J, 4) metric offsets each candidate is scored at: zero, then ``jitter_samples - 1``
    Gaussian draws of ``cfg.jitter`` from the plan's seed (zero alone without jitter)."""
    if cfg.jitter == 0 or cfg.jitter_samples == 1:
        return np.zeros((1, 4))
    rng = np.random.default_rng([cfg.seed, 4])
    drawn = rng.normal(0.0, cfg.jitter, size=(cfg.jitter_samples - 1, 4))
    return np.vstack([np.zeros((1, 4)), drawn])


def trust_region(cfg: PlanConfig, cloud, pose, target: str) -> PlanConfig:
    """``cfg`` with its action space cut to the box of half-width ``cfg.trust`` (m) around the
    geometric rule's action, inside the plan's own space."""
    low, high = cfg.space()
    rule = rule_action(cloud, pose, target, low, high)
    box = np.maximum(low, rule - cfg.trust), np.minimum(high, rule + cfg.trust)
    return replace(cfg, bounds=tuple(tuple(float(v) for v in b) for b in box))


def search(evaluate, problem: Problem, start, cfg: PlanConfig, *, try_start: bool = False):
    """CMA-ES over the problem's normalised action space from ``start`` (4,), maximising
    ``evaluate(actions (B, 4) metric) -> (B,)``: the planner's loop, whatever scores the
    candidates (the learned model, or the simulator itself for the ceiling). With
    ``try_start`` the start itself is scored first (one more evaluation), so the result is
    never worse than it by the evaluator's measure. Returns a ``Search``."""
    import cma

    opts = {
        "popsize": cfg.population,
        "bounds": [-1, 1],
        "seed": cfg.seed + 1,
        "maxiter": cfg.iterations,
        "verbose": -9,
        "tolfun": 0,
        "tolx": 0,
        "tolflatfitness": cfg.iterations + 1,
    }
    es = cma.CMAEvolutionStrategy(list(start), cfg.sigma0, opts)
    zs_all, acts_all, vals_all = [], [], []
    if try_start:
        z0 = np.asarray(start, dtype=float)[None]
        zs_all.append(z0)
        acts_all.append(problem.to_metric(z0))
        vals_all.append(np.asarray(evaluate(acts_all[0]), dtype=float))
    iterations = 0
    stopped = bool(vals_all) and bool(vals_all[0].max() >= cfg.stop_at)
    while iterations < cfg.iterations and not stopped:
        zs = np.asarray(es.ask())
        actions = problem.to_metric(zs)
        total = np.asarray(evaluate(actions), dtype=float)
        es.tell(list(zs), list(-total))  # CMA minimises
        zs_all.append(zs)
        acts_all.append(actions)
        vals_all.append(total)
        iterations += 1
        if np.max(np.concatenate(vals_all)) >= cfg.stop_at:
            stopped = True
            break
    values = np.concatenate(vals_all)
    return Search(
        np.concatenate(zs_all),
        np.concatenate(acts_all),
        values,
        int(np.argmax(values)),  # the first of equal best values, as the loop kept it
        iterations,
        stopped,
    )


def plan(
    model,
    cloud,
    pose,
    body,
    target: str,
    cfg: PlanConfig | None = None,
    *,
    batched: bool = True,
    covered_before: np.ndarray | None = None,
    keep_search: bool = False,
) -> PlanResult:
    """Optimise the action for ``target``; returns the best action found and its prediction.

    ``model`` is a dynamics model, an ensemble (``robe.model.ensemble``) or a searcher with a
    chooser (``robe.model.pair``: the search runs on the searcher, the chooser picks among
    its best and reports); ``covered_before`` as ``Problem``'s; ``keep_search`` keeps every
    candidate tried (``PlanResult.search``)."""
    cfg = cfg or PlanConfig()
    if target not in START_MEANS:
        raise ValueError(f"unknown target {target!r}; choose one of {', '.join(START_MEANS)}")
    # pycma's first import (about 3 s: it loads scipy.stats and matplotlib) is paid once
    # per process, not per plan: out of the plan's clock.
    import cma  # noqa: F401

    t0 = time.perf_counter()
    if cfg.trust > 0:
        cfg = trust_region(cfg, cloud, pose, target)
    pair = model if hasattr(model, "chooser") else None
    if pair is not None:
        model = pair.searcher
    problem = Problem(cloud, pose, body, target, cfg, graph_settings(model), covered_before)
    best: list = [-np.inf, None]
    first: list = []  # the first candidate's prediction: the warm start's

    offsets = jitter_offsets(cfg)  # (J, 4), the first the candidate itself

    def evaluate(actions: np.ndarray) -> np.ndarray:
        n = len(offsets)
        tried = actions
        if n > 1:  # each candidate and its jittered copies, in one batch
            tried = np.clip(actions[:, None, :] + offsets[None], problem.low, problem.high)
            tried = tried.reshape(-1, 4)
        disp = predict_population(model, problem, tried, batched)
        cover = predicted_coverage(model, problem, tried, disp)
        total = population_objective(problem, tried, disp, cfg.risk, cover)
        total = total.reshape(len(actions), n).mean(axis=1)
        k = int(np.argmax(total))
        if total[k] > best[0]:  # the prediction kept is the candidate's own
            best[:] = [float(total[k]), disp[..., k * n, :, :]]
        if not first:
            first.append(disp[..., 0, :, :])
        return total

    start = start_point(problem, cloud, pose, target, cfg)
    warm = cfg.start == "geometric"
    found = search(evaluate, problem, start, cfg, try_start=warm)
    action, disp = found.actions[found.best], best[1]
    if warm and found.values[found.best] < found.values[0] + cfg.margin:
        # Not predicted better than the rule by the margin: keep the rule's action.
        found = replace(found, best=0)
        action, disp = found.actions[0], first[0]
    if pair is not None:
        chooser_graph = graph_settings(pair.chooser)
        if chooser_graph != graph_settings(model):  # else the searcher's graph is the same
            problem = Problem(cloud, pose, body, target, cfg, chooser_graph, covered_before)
        found, disp = choose(pair, problem, found, cfg, warm, batched)
        action = found.actions[found.best]
    if disp.ndim == 3:
        report = _members_report(model, problem, action, disp, cfg.risk)
    else:
        cover = predicted_coverage(model, problem, action[None], disp[None])
        total, terms, finals, after = problem.score(action[None], disp[None], cover)
        f1 = problem.f1(after[0])
        report = {
            "objective": float(total[0]),
            "score": float(total[0]),
            "predicted_f1": f1,
            "predicted_cloth": finals[0],
            "terms": {k: float(np.asarray(v)[0]) for k, v in asdict(terms).items()},
        }
    return PlanResult(
        action=action,
        initial_cloth=problem.nodes,
        covered_before=problem.before.copy(),
        evaluations=len(found.values),
        iterations=found.iterations,
        seconds=time.perf_counter() - t0,
        stopped_early=found.stopped_early,
        target=target,
        search=found if keep_search else None,
        **report,
    )


def choose(pair, problem: Problem, found: Search, cfg: PlanConfig, warm: bool, batched: bool):
    """The chooser's pick among the search's ``pair.among`` best distinct candidates (and the
    rule's action, the search's first candidate, with the warm start), by ``pair.weight`` x
    the chooser's objective + (1 - weight) x the searcher's: ``found`` with its ``best`` at
    the pick, and the chooser's displacement (M, D) for it, which the plan reports (an
    estimate whose errors the search did not select)."""
    kept = [int(i) for i in found.top(pair.among)]
    if warm and 0 not in kept:
        kept.append(0)
    kept = np.array(kept, dtype=int)
    actions = found.actions[kept]
    disp = predict_population(pair.chooser, problem, actions, batched)
    theirs = population_objective(problem, actions, disp, cfg.risk)
    score = pair.weight * theirs + (1.0 - pair.weight) * found.values[kept]
    k = int(np.argmax(score))  # the first of equals: the searcher's better candidate
    return replace(found, best=int(kept[k])), disp[k]


def _members_report(model, problem: Problem, action: np.ndarray, disp: np.ndarray, risk: float):
    """PlanResult fields of an ensemble's plan from its members' displacements (K, M, D) for
    the chosen action: every figure a mean over the members, each member scored on its own
    prediction (see ``PlanResult``)."""
    scored = [problem.score(action[None], d[None]) for d in disp]
    totals = np.array([float(total[0]) for total, _, _, _ in scored])
    f1s = np.array([problem.f1(after[0]) for _, _, _, after in scored])
    low, high = (float(v) for v in model.interval(f1s))
    member = int(np.argmin(np.abs(f1s - f1s.mean())))  # the first of equals
    names = asdict(scored[0][1])
    return {
        "objective": float(totals.mean()),
        "objective_std": float(totals.std()),
        "risk": float(risk),
        "score": float(totals.mean() - risk * totals.std()),  # as population_objective
        "terms": {k: float(np.mean([asdict(t)[k][0] for _, t, _, _ in scored])) for k in names},
        "predicted_f1": float(f1s.mean()),
        "predicted_f1_low": low,
        "predicted_f1_high": high,
        "predicted_cloth": scored[member][2][0],
        "predicted_cloth_member": member,
    }
