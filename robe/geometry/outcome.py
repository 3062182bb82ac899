"""Scoring a pick-and-place outcome: coverage before and after, the objective and the F-score.

One scorer for every consumer (the evaluation, the PPO environments, the example figure), so
a simulated outcome is scored the same way wherever it is scored. Coverage is read on the
voxelised 2D cloud (``robe.geometry.cloud.process_cloud``; by default the blanket's surface points,
a node the mean of a voxel's points): the voxels are chosen on the
initial cloud and the same points are read off the final cloud.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robe.geometry.body import body_points, head_mask, target_mask
from robe.geometry.cloud import process_cloud
from robe.geometry.objective import (
    COVER_RADIUS,
    DEFAULT_READING,
    ObjectiveTerms,
    PointRoles,
    covered,
    f_score,
    objective,
    point_roles,
)


@dataclass(frozen=True)
class OutcomeScore:
    """The scores of one outcome and the coverage behind them: TP, FN, FP and F1 of the
    reference's F-score (the paper's tables), ``f1_paper`` of the paper's text, O and its
    terms; ``covered_after`` (P,) per body point; ``nodes_after`` (M, 2) the voxel points."""

    tp: int
    fn: int
    fp: float
    f1: float
    f1_paper: float
    objective: float
    terms: ObjectiveTerms
    covered_after: np.ndarray
    nodes_after: np.ndarray

    def record(self) -> dict[str, float]:
        """The columns an evaluation record keeps."""
        return {
            "tp": self.tp,
            "fn": self.fn,
            "fp": float(self.fp),
            "f1": float(self.f1),
            "f1_paper": float(self.f1_paper),
            "objective": float(self.objective),
        }


@dataclass(frozen=True)
class TargetPoints:
    """The body points of a person and their roles for one target (``robe.geometry.body``,
    ``robe.geometry.objective.point_roles``)."""

    points: np.ndarray
    roles: PointRoles
    target_mask: np.ndarray
    head_mask: np.ndarray

    @classmethod
    def of(cls, pose: np.ndarray, body: np.ndarray, target: str) -> TargetPoints:
        bp = body_points(pose, body)
        return cls(
            bp.points,
            point_roles(bp.points, bp.segments, target),
            target_mask(target, bp.segments),
            head_mask(bp.segments),
        )


class Scorer:
    """Everything about the initial state and the target that no action changes; ``score``
    then costs one unfolding, one lookup and one coverage query per outcome."""

    def __init__(
        self,
        cloth_initial: np.ndarray,
        pose: np.ndarray,
        body: np.ndarray,
        target: str,
        *,
        voxel: float = 0.05,
        cover_radius: float = COVER_RADIUS,
        reading: str = DEFAULT_READING,
        nodes: str = "centroid",
    ) -> None:
        self.target = target
        self.cover_radius = float(cover_radius)
        self.reading = reading
        self._proc = process_cloud(cloth_initial, voxel=voxel, nodes=nodes)
        self.nodes_before = self._proc.initial
        tp = TargetPoints.of(pose, body, target)
        self.points, self.roles = tp.points, tp.roles
        self.target_mask, self.head_mask = tp.target_mask, tp.head_mask
        self.covered_before = covered(tp.points, self.nodes_before, self.cover_radius)

    def final_nodes(self, cloth_final: np.ndarray) -> np.ndarray:
        """(M, 2) the initial cloud's voxel nodes, read off a final cloud."""
        return self._proc.read(cloth_final)

    def score(self, cloth_final: np.ndarray, action: np.ndarray) -> OutcomeScore:
        """Scores of a final cloud (the same points as the initial one, in order)."""
        return self.score_nodes(self.final_nodes(cloth_final), action)

    def score_nodes(self, nodes: np.ndarray, action: np.ndarray) -> OutcomeScore:
        """Scores of the voxel points after the action (M, 2 or 3), e.g. a prediction."""
        nodes = np.asarray(nodes)[:, :2]
        after = covered(self.points, nodes, self.cover_radius)
        terms = objective(
            self.points,
            self.roles,
            self.target,
            self.covered_before,
            after,
            action,
            reading=self.reading,
        )
        fs = f_score(self.target_mask, self.covered_before, after, self.head_mask)
        paper = f_score(
            self.target_mask, self.covered_before, after, self.head_mask, reading="paper"
        )
        return OutcomeScore(
            fs.tp,
            fs.fn,
            float(fs.fp),
            float(fs.f1),
            float(paper.f1),
            float(terms.total),
            terms,
            after,
            nodes,
        )


def score_outcome(
    cloth_initial: np.ndarray,
    cloth_final: np.ndarray,
    pose: np.ndarray,
    body: np.ndarray,
    target: str,
    action: np.ndarray,
    **settings,
) -> OutcomeScore:
    """Score one outcome (keywords as ``Scorer``)."""
    return Scorer(cloth_initial, pose, body, target, **settings).score(cloth_final, action)
