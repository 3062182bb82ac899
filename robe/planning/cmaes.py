"""The RoBE planner: CMA-ES over the learned cloth model against the coverage objective.

Given a blanket point cloud, a person's pose and measurements and a target, find the
pick-and-place (grasp x, grasp y, release x, release y) that uncovers the target and little
else. CMA-ES searches a [-1, 1]^4 normalisation of the action space; each population is one
batched model call (the candidates share one graph) and its coverage is scored vectorised.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field, replace
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from robe.data.cloud import ProcessedCloud, process_observation
from robe.data.dataset import NODES_OF
from robe.data.graph import build_graph
from robe.geometry.bed import GRASP_RADIUS, scale_action, unscale_action
from robe.geometry.objective import (
    covered,
    covered_batch,
    f_score,
    objective_terms_batch,
)
from robe.geometry.outcome import TargetPoints
from robe.geometry.pose import JOINTS
from robe.model.files import graph_settings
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
#: Objective given to a candidate whose grasp is forbidden (near the head or neck).
FORBIDDEN = -1000.0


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


#: How a plan builds its graph where the model does not say (``Problem``'s ``graph``).
DEFAULT_GRAPH = {"voxel": 0.05, "radius": 0.06, "mode": "2d", "observation": "surface"}


def observed_nodes(cloud: np.ndarray, graph: dict | None = None) -> ProcessedCloud:
    """The planner's nodes of an observed (N, 3) cloud under a model's graph settings
    (``DEFAULT_GRAPH`` where not given): a 2D model's unfold the overhang, a 3D model's keep
    it. Coverage read off anything else is not what the plan counts from."""
    graph = {**DEFAULT_GRAPH, **(graph or {})}
    return process_observation(
        np.asarray(cloud, dtype=float),
        float(graph["voxel"]),
        graph["mode"],
        NODES_OF[graph["observation"]],
    )


def observed_coverage(
    cloud: np.ndarray, points: np.ndarray, graph: dict | None, radius: float
) -> np.ndarray:
    """(P,) bool: the body points covered under an observed cloud as the planner sees it
    (``observed_nodes``): ``Problem.before`` when no coverage is passed."""
    return covered(points, observed_nodes(cloud, graph).initial[:, :2], radius)


class Problem:
    """Everything fixed during one plan: the graph, body points, coverage before, limits."""

    def __init__(
        self,
        cloud: np.ndarray,
        pose: np.ndarray,
        body: np.ndarray,
        target: str,
        cfg: PlanConfig,
        graph: dict | None = None,
        covered_before: np.ndarray | None = None,
    ) -> None:
        """``graph``: how the model builds its graphs (``robe.model.files.graph_settings``:
        voxel, radius, mode); default 5 cm voxels, 6 cm edges, 2D. ``covered_before``: the
        body points' coverage the objective counts from (default: under this cloud; a
        multi-step episode passes its start's)."""
        graph = {**DEFAULT_GRAPH, **(graph or {})}
        self.cfg = cfg
        self.target = target
        self.low, self.high = cfg.space()
        cloud = np.asarray(cloud, dtype=float)
        proc = observed_nodes(cloud, graph)
        self._proc = proc
        self.nodes = proc.initial  # (M, D)
        self.nodes_2d = self.nodes[:, :2]
        self.radius = float(graph["radius"])
        self.graph = build_graph(self.nodes, np.zeros(4), self.radius)
        self._cloth_index = cKDTree(cloud[:, :2])  # built once for every population
        # Grasps kept on the cloth (cfg.grasp == "cloth"): the observed points a grasp may
        # move to, those inside the grasp's bounds.
        inside = np.all((cloud[:, :2] >= self.low[:2]) & (cloud[:, :2] <= self.high[:2]), axis=1)
        self._grasp_points = cloud[inside, :2]
        self._grasp_index = cKDTree(self._grasp_points) if inside.any() else None
        tp = TargetPoints.of(pose, body, target)
        self.points, self.roles = tp.points, tp.roles
        self.target_mask, self.head_mask = tp.target_mask, tp.head_mask
        self.before = (
            covered(tp.points, self.nodes_2d, cfg.cover_radius)  # = observed_coverage
            if covered_before is None
            else np.asarray(covered_before, dtype=bool)
        )
        joints = np.asarray(pose, dtype=float).reshape(14, 2)
        self.head = joints[JOINTS.index("head")]
        self.neck = joints[JOINTS.index("upper_chest")]
        self.head_radius = float(np.asarray(body, dtype=float)[8])

    def read(self, cloud: np.ndarray) -> np.ndarray:
        """(M, D) this problem's nodes read off a later cloud of the same points (an outcome
        simulated instead of predicted)."""
        return self._proc.read(np.asarray(cloud, dtype=float))

    def to_metric(self, z: np.ndarray) -> np.ndarray:
        """[-1, 1]^4 -> metres; with ``cfg.grasp == "cloth"`` each grasp is moved to the
        nearest observed cloth point inside the action space, so every candidate holds cloth
        (the simulator's grasp rule) and none is wasted on a pull that moves nothing."""
        actions = scale_action(z, (self.low, self.high))
        if self.cfg.grasp == "cloth" and self._grasp_index is not None:
            actions = np.array(actions, dtype=float, copy=True)
            _, k = self._grasp_index.query(actions[..., :2])
            actions[..., :2] = self._grasp_points[k]
        return actions

    def forbidden(self, actions: np.ndarray) -> np.ndarray:
        """Grasps within ``head_clearance`` of the head disc or the head-chest segment."""
        g = actions[:, :2]
        d_head = np.linalg.norm(g - self.head, axis=1) - self.head_radius
        seg = self.head - self.neck
        t = np.clip(((g - self.neck) @ seg) / max(float(seg @ seg), 1e-12), 0.0, 1.0)
        d_neck = np.linalg.norm(g - (self.neck + t[:, None] * seg), axis=1)
        # Only the neck part of the segment: above the shoulders, toward the head.
        near_neck = (d_neck < self.cfg.head_clearance) & (t > 0.5)
        return (d_head < self.cfg.head_clearance) | near_neck

    def grasp_valid(self, actions: np.ndarray) -> np.ndarray:
        """Cloth under the grasp (``robe.geometry.blanket.on_cloth``: a point of the observed
        cloud within ``GRASP_RADIUS`` in 2D); else the action moves nothing."""
        dist, _ = self._cloth_index.query(actions[:, :2])
        return dist < GRASP_RADIUS

    def score(self, actions: np.ndarray, displacement: np.ndarray):
        """Objective terms for (B, 4) metric actions and (B, M, D) predicted displacements."""
        valid = self.grasp_valid(actions)
        disp = np.where(valid[:, None, None], displacement, 0.0)
        final = self.nodes[None] + disp
        after = covered_batch(self.points, final[..., :2], self.cfg.cover_radius)
        terms = objective_terms_batch(
            self.points,
            self.roles,
            self.target,
            self.before,
            after,
            actions,
            alpha=self.cfg.alpha,
            phi=self.cfg.phi,
            reading=self.cfg.reading,
        )
        total = np.where(self.forbidden(actions), FORBIDDEN, terms.total)
        return total, terms, final, after


def predict_population(model, problem: Problem, actions: np.ndarray, batched: bool = True):
    """(B, M, D) displacement for B candidate actions on the problem's graph; (K, B, M, D)
    for an ensemble of K members."""
    import torch

    acts = torch.as_tensor(actions, dtype=torch.float32)
    with torch.no_grad():
        if batched:
            disp = model.predict_actions(problem.graph, acts).numpy()
        else:
            out = []
            for a in actions:  # the reference's way: one graph per candidate
                g = build_graph(problem.nodes, a, problem.radius)
                out.append(model.predict(g).numpy())
            disp = np.stack(out, axis=-3)
    if not np.isfinite(disp).all():
        # Said here: a NaN objective would otherwise surface later as an error of CMA-ES or
        # of the plan's bookkeeping that names neither the model nor the cause.
        bad = int((~np.isfinite(disp)).any(axis=(-2, -1)).sum())
        raise ValueError(
            f"the model's predicted displacement is not finite (NaN or inf) for {bad} of "
            f"{disp.size // disp.shape[-1] // disp.shape[-2]} candidate predictions: the model "
            "file is broken (NaN weights or normalisation) or the input is out of its range"
        )
    return disp


def _population_objective(
    problem: Problem, actions: np.ndarray, disp: np.ndarray, risk: float
) -> np.ndarray:
    """(B,) what CMA-ES maximises: O of the prediction; for an ensemble the members' mean O
    minus ``risk`` times their standard deviation."""
    if disp.ndim == 3:
        return problem.score(actions, disp)[0]
    totals = np.stack([problem.score(actions, d)[0] for d in disp])  # (K, B)
    return totals.mean(axis=0) - risk * totals.std(axis=0)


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

    ``model`` is a dynamics model or an ensemble (``robe.model.ensemble``); ``covered_before``
    as ``Problem``'s; ``keep_search`` keeps every candidate tried (``PlanResult.search``)."""
    cfg = cfg or PlanConfig()
    if target not in START_MEANS:
        raise ValueError(f"unknown target {target!r}; choose one of {', '.join(START_MEANS)}")
    t0 = time.perf_counter()
    if cfg.trust > 0:
        cfg = trust_region(cfg, cloud, pose, target)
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
        total = _population_objective(problem, tried, disp, cfg.risk)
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
    if disp.ndim == 3:
        report = _members_report(model, problem, action, disp, cfg.risk)
    else:
        total, terms, finals, after = problem.score(action[None], disp[None])
        f1 = float(f_score(problem.target_mask, problem.before, after[0], problem.head_mask).f1)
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


def _members_report(model, problem: Problem, action: np.ndarray, disp: np.ndarray, risk: float):
    """PlanResult fields of an ensemble's plan from its members' displacements (K, M, D) for
    the chosen action: every figure a mean over the members, each member scored on its own
    prediction (see ``PlanResult``)."""
    scored = [problem.score(action[None], d[None]) for d in disp]
    totals = np.array([float(total[0]) for total, _, _, _ in scored])
    f1s = np.array(
        [
            f_score(problem.target_mask, problem.before, after[0], problem.head_mask).f1
            for _, _, _, after in scored
        ]
    )
    low, high = (float(v) for v in model.interval(f1s))
    member = int(np.argmin(np.abs(f1s - f1s.mean())))  # the first of equals
    names = asdict(scored[0][1])
    return {
        "objective": float(totals.mean()),
        "objective_std": float(totals.std()),
        "risk": float(risk),
        "score": float(totals.mean() - risk * totals.std()),  # as _population_objective
        "terms": {k: float(np.mean([asdict(t)[k][0] for _, t, _, _ in scored])) for k in names},
        "predicted_f1": float(f1s.mean()),
        "predicted_f1_low": low,
        "predicted_f1_high": high,
        "predicted_cloth": scored[member][2][0],
        "predicted_cloth_member": member,
    }
