"""Expected coverage of a predicted outcome and the objective O of its expected counts.

A displacement model predicts each cloth node's mean position. Read with the hard test of
``robe.geometry.objective.covered``, a body point 4.9 cm from a predicted node counts as
covered and one at 5.1 cm as bare, although the model's error is larger than that gap; the
planner's search then finds the actions whose predictions sit just on the right side of the
5 cm step. Here each predicted node's position carries a Gaussian error of standard deviation
``sigma`` (m) on each coordinate, and a body point is covered with probability

    P(covered) = Phi((radius - d) / sigma),

d the distance to the nearest predicted node: a Gaussian-smoothed step. This is an
approximation. It reads the nearest node only, and treats the error of d as that of one
coordinate (the error along the line to the node). The errors of neighbouring nodes are
strongly correlated (a fold lands somewhere else as a whole), so the product over nodes taken
as independent, 1 - prod(1 - P_i), would count one uncertain fold many times over and call
nearly every point covered. Where a point lies deep under the predicted cloth, the nearest
node alone under-counts its coverage (Phi(radius / sigma) at d = 0); that is the same for
every candidate that leaves it covered.

O's counts become expected counts: a point's indicator (uncovered, covered) is replaced by
its probability, and the F-score's TP, FN and the number of points behind FP are sums of
probabilities, so O is a smooth function of the predicted positions. FP = gamma(E[rho]),
``gamma``'s closed form read at a real count (continuous, exact at integers), and F1 is the
F-score of the expected counts, not the expected F-score: a ratio of expectations. Where
every probability is 0 or 1, each term is the hard one's. The coverage before the action is
observed, not predicted, and stays hard.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.spatial import cKDTree
from scipy.special import ndtr

from robe.geometry.objective import (
    ALPHA,
    DEFAULT_READING,
    HEAD_WEIGHT,
    LENGTH_PENALTY,
    MAX_ACTION_LENGTH,
    PHI,
    READINGS,
    XI_DISTANCE,
    ObjectiveTerms,
    PointRoles,
    gamma,
)


def coverage_probability(points: Any, cloths: Any, radius: float, sigma: float) -> np.ndarray:
    """(B, P) float: each body point's probability of being covered under each of B predicted
    clouds ``cloths`` (B, M, 2) (or (B, M, 3), z ignored), ``sigma`` > 0 m."""
    if not sigma > 0:
        raise ValueError(f"sigma must be > 0 m, got {sigma!r}")
    points = np.asarray(points, dtype=float)
    cloths = np.asarray(cloths, dtype=float)
    if cloths.ndim != 3 or cloths.shape[2] not in (2, 3):
        raise ValueError(f"cloths must have shape (B, M, 2) or (B, M, 3), got {cloths.shape}")
    out = np.zeros((len(cloths), len(points)))
    for b, cloth in enumerate(cloths):
        if len(cloth):
            d, _ = cKDTree(cloth[:, :2]).query(points, k=1)
            out[b] = ndtr((radius - d) / sigma)
    return out


def _probability(x: Any, n: int, name: str) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    if x.ndim != 2 or x.shape[1] != n:
        raise ValueError(f"{name} must have shape (B, {n}), got {x.shape}")
    if np.any((x < 0) | (x > 1)):
        raise ValueError(f"{name} must hold probabilities in [0, 1]")
    return x


def expected_f1(target_mask: Any, covered_before: Any, p_covered: Any, head_mask: Any) -> Any:
    """(B,) F1 of the reference reading (``robe.geometry.objective.f1_batch``) from expected
    counts: ``p_covered`` (B, P) each point's probability of being covered after."""
    t = np.asarray(target_mask, dtype=bool)
    before = np.asarray(covered_before, dtype=bool)
    h = np.asarray(head_mask, dtype=bool)
    bare = 1.0 - _probability(p_covered, len(t), "p_covered")
    nontarget = ~t & ~h
    n_t = int(t.sum())
    covered_nontarget = int((before & nontarget).sum())
    w = n_t / (n_t + covered_nontarget) if n_t + covered_nontarget else 0.0
    tp = (bare * t).sum(axis=1)
    fp = np.asarray(gamma((bare * (before & nontarget)).sum(axis=1), w), dtype=float)
    denom = tp + 0.5 * (fp + (n_t - tp))
    return np.divide(tp, denom, out=np.zeros(len(bare)), where=denom > 0)


def expected_terms_batch(
    roles: PointRoles,
    covered_before: Any,
    p_covered: Any,
    actions: Any,
    *,
    alpha: float = ALPHA,
    phi: float = PHI,
    head_weight: float = HEAD_WEIGHT,
    length_penalty: float = LENGTH_PENALTY,
    max_length: float = MAX_ACTION_LENGTH,
    reading: str = DEFAULT_READING,
) -> ObjectiveTerms:
    """``robe.geometry.objective.objective_terms_batch`` of expected counts: ``p_covered``
    (B, P) each point's probability of being covered after, ``covered_before`` (P,) bool."""
    if reading not in READINGS:
        raise ValueError(f"unknown reading {reading!r}; valid readings: {', '.join(READINGS)}")
    n = len(roles.target)
    after = _probability(p_covered, n, "p_covered")
    before = np.asarray(covered_before, dtype=bool)
    if before.shape != (n,):
        raise ValueError(f"covered_before must have shape ({n},), got {before.shape}")
    actions = np.asarray(actions, dtype=float)
    if actions.shape != (len(after), 4):
        raise ValueError(f"actions must have shape ({len(after)}, 4), got {actions.shape}")

    n_t, n_h = roles.target.sum(), roles.head.sum()
    n_other = n - n_t
    bare = 1.0 - after
    if reading == "fscore":
        o_t = alpha * expected_f1(roles.target, before, after, roles.head)
        penalised, scale = np.zeros_like(bare), 0.0
        head_count = (after * (~before & roles.head)).sum(axis=1)
    else:
        o_t = alpha * (bare * roles.target).sum(axis=1) / n_t
        if reading == "paper":
            xi = n_t / (XI_DISTANCE * n_other) if n_other else 0.0
            penalised, scale = bare * roles.nontarget, phi / 100 * xi
            head_count = (after * roles.head).sum(axis=1)
        else:
            penalised = bare * (before & roles.nontarget)
            scale = phi / (XI_DISTANCE * n_other) if n_other else 0.0
            head_count = (after * (~before & roles.head)).sum(axis=1)
    o_n = 0.0 - scale * (penalised * roles.distance).sum(axis=1)
    o_h = 0.0 - head_weight * alpha * head_count / n_h if n_h else np.zeros(len(after))
    length = np.linalg.norm(actions[:, 2:] - actions[:, :2], axis=1)
    too_long = length > max_length if reading == "paper" else length >= max_length
    o_d = np.where(too_long, -length_penalty, 0.0)
    return ObjectiveTerms(o_t + o_n + o_h + o_d, o_t, o_n, o_h, o_d)
