"""The planning problem: what one plan holds fixed and how it scores a population.

The observed blanket as the model's graph, the body points and their coverage before, the
action limits, and the objective O of a batch of predicted outcomes (``Problem.score``).
The search that proposes the candidates (CMA-ES, its start, trust region and jitter) is
``robe.planning.cmaes``; the ceiling and other measurements score candidates through the
same problem without that search.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from robe.data.graph import GraphSettings, build_graph
from robe.geometry.bed import GRASP_RADIUS, scale_action
from robe.geometry.cloud import ProcessedCloud, process_observation
from robe.geometry.expected import coverage_probability
from robe.geometry.objective import (
    covered,
    covered_batch,
    f1_batch,
    f_score,
    objective_terms_batch,
)
from robe.geometry.outcome import TargetPoints
from robe.geometry.pose import JOINTS
from robe.planning.settings import PlanConfig

#: Objective given to a candidate whose grasp is forbidden (near the head or neck).
FORBIDDEN = -1000.0


def observed_nodes(cloud: np.ndarray, graph: GraphSettings | None = None) -> ProcessedCloud:
    """The planner's nodes of an observed (N, 3) cloud under a model's graph settings
    (``GraphSettings()`` where not given): a 2D model's unfold the overhang, a 3D model's keep
    it. Coverage read off anything else is not what the plan counts from."""
    graph = graph or GraphSettings()
    return process_observation(np.asarray(cloud, dtype=float), graph.voxel, graph.mode, graph.nodes)


def observed_coverage(
    cloud: np.ndarray, points: np.ndarray, graph: GraphSettings | None, radius: float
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
        graph: GraphSettings | None = None,
        covered_before: np.ndarray | None = None,
    ) -> None:
        """``graph``: how the model builds its graphs (``robe.model.files.graph_settings``);
        default ``GraphSettings()``. ``covered_before``: the body points' coverage the
        objective counts from (default: under this cloud; a multi-step episode passes its
        start's)."""
        graph = graph or GraphSettings()
        self.cfg = cfg
        self.target = target
        self.low, self.high = cfg.space()
        cloud = np.asarray(cloud, dtype=float)
        proc = observed_nodes(cloud, graph)
        self._proc = proc
        self.nodes = proc.initial  # (M, D)
        self.nodes_2d = self.nodes[:, :2]
        self.radius = graph.radius
        # A body- or bed-aware model's nodes also see the person or the mattress's edges.
        extra = graph.context(self.nodes_2d, (pose, body))
        self.graph = build_graph(self.nodes, np.zeros(4), self.radius, extra=extra)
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

    def f1(self, after: np.ndarray) -> float:
        """The F-score of one coverage after the action (``score``'s last output, one row):
        the target's points uncovered, the others' kept covered (robe.geometry.objective);
        of expected counts where the row holds probabilities (``cfg.expected``)."""
        if after.dtype != bool:
            return float(f1_batch(self.target_mask, self.before, after[None], self.head_mask)[0])
        return float(f_score(self.target_mask, self.before, after, self.head_mask).f1)

    def score(
        self, actions: np.ndarray, displacement: np.ndarray, coverage: np.ndarray | None = None
    ):
        """Objective terms for (B, 4) metric actions and (B, M, D) predicted displacements;
        the coverage after, (B, P), is bool, or each point's probability of being covered:
        a coverage model's (``coverage`` (B, P), ``predicted_coverage``) or, with
        ``cfg.expected``, the displacement's under a Gaussian error."""
        valid = self.grasp_valid(actions)
        disp = np.where(valid[:, None, None], displacement, 0.0)
        final = self.nodes[None] + disp
        after = covered_batch(self.points, final[..., :2], self.cfg.cover_radius)
        weights = {"alpha": self.cfg.alpha, "phi": self.cfg.phi, "reading": self.cfg.reading}
        p = coverage
        if p is None and self.cfg.expected > 0:
            p = coverage_probability(
                self.points, final[..., :2], self.cfg.cover_radius, self.cfg.expected
            )
        if p is not None:
            # A grasp off the cloth moves nothing: its outcome is observed, not predicted.
            after = np.where(valid[:, None], p, after)
        terms = objective_terms_batch(
            self.points, self.roles, self.target, self.before, after, actions, **weights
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
                g = problem.graph.clone()
                g.x[:, problem.nodes.shape[1] : problem.nodes.shape[1] + 4] = torch.as_tensor(a)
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


def predicted_coverage(model, problem: Problem, actions: np.ndarray, disp: np.ndarray):
    """(B, P) each body point's probability of being covered after each of B candidate
    actions, from a coverage model (``robe.model.point_coverage``) given its trunk's
    displacements ``disp``; None for a model that predicts displacements only."""
    if not hasattr(model, "coverage"):
        return None
    valid = problem.grasp_valid(actions)
    disp = np.where(valid[:, None, None], disp, 0.0)  # as ``Problem.score`` reads them
    return model.coverage(problem.points, problem.nodes, disp, actions)


def population_objective(
    problem: Problem,
    actions: np.ndarray,
    disp: np.ndarray,
    risk: float,
    coverage: np.ndarray | None = None,
) -> np.ndarray:
    """(B,) what CMA-ES maximises: O of the prediction (of a coverage model's ``coverage``
    where given); for an ensemble the members' mean O minus ``risk`` times their standard
    deviation."""
    if disp.ndim == 3:
        return problem.score(actions, disp, coverage)[0]
    totals = np.stack([problem.score(actions, d)[0] for d in disp])  # (K, B)
    return totals.mean(axis=0) - risk * totals.std(axis=0)
