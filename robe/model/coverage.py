"""A loss on what the planner scores: the body points' coverage after the pull.

The displacement loss weighs every node alike, wherever the body is; the planner scores an
outcome by which body points stay covered (``robe.geometry.objective.covered``: a node
within ``COVER_RADIUS`` in the bed plane). This term compares, for every body point of
the sample's person, a soft coverage under the predicted final nodes with the coverage
under the simulated ones: binary cross-entropy, each point's soft coverage
``sigmoid((COVER_RADIUS - d) / SOFTNESS)`` of its distance d to the nearest node. It needs
each training graph's body points (``ClothGraphDataset(..., points=True)``).
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import Tensor
from torch_geometric.data import Data
from torch_geometric.utils import to_dense_batch

from robe.geometry.body import N_POINTS
from robe.geometry.objective import COVER_RADIUS

#: Width (m) of the soft coverage's step at the cover radius.
SOFTNESS = 0.01


def nearest_distance(points: Tensor, nodes: Tensor, mask: Tensor) -> Tensor:
    """(B, P) distance of each body point (B, P, 2) to the nearest real node (B, M, 2) of
    its graph (``mask`` (B, M): which nodes are real, ``to_dense_batch``'s padding not)."""
    d = torch.cdist(points, nodes)
    return d.masked_fill(~mask[:, None, :], float("inf")).amin(dim=2)


def coverage_term(batch: Data, predicted: Tensor) -> Tensor:
    """The cross-entropy of the predicted soft coverage (from ``predicted`` displacement in
    metres, (N, D)) against the simulated coverage, over every body point of the batch."""
    start = batch.pos[:, :2]
    pred, mask = to_dense_batch(start + predicted[:, :2], batch.batch)
    true, _ = to_dense_batch(start + batch.y[:, :2], batch.batch)
    points = batch.points.view(-1, N_POINTS, 2)
    soft = torch.sigmoid((COVER_RADIUS - nearest_distance(points, pred, mask)) / SOFTNESS)
    target = (nearest_distance(points, true, mask) < COVER_RADIUS).to(soft.dtype)
    return F.binary_cross_entropy(soft.clamp(1e-6, 1 - 1e-6), target)


def training_loss(model, batch: Data, coverage_weight: float = 0.0) -> Tensor:
    """The displacement MSE (``ClothDynamics.loss``), plus ``coverage_weight`` times the
    coverage term when it is set; one forward pass for both."""
    out = model(batch)
    loss = F.mse_loss(out, model.normalise_target(batch.y))
    if coverage_weight:
        loss = loss + coverage_weight * coverage_term(batch, model.denormalise(out))
    return loss
