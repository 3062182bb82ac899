"""Expected coverage of a predicted outcome; O reads it as expected counts.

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
every probability is 0 or 1, each term is the hard one's. ``robe.geometry.objective``'s
``objective_terms_batch`` and ``f1_batch`` take these probabilities in place of the hard
coverage. The coverage before the action is observed, not predicted, and stays hard.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.spatial import cKDTree
from scipy.special import ndtr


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
