"""Losses on what the planner scores: the body points' coverage after the pull, and its
change between two pulls of one scene.

The displacement loss weighs every node alike, wherever the body is; the planner scores an
outcome by which body points stay covered (``robe.geometry.objective.covered``: a node
within ``COVER_RADIUS`` in the bed plane). This term compares, for every body point of
the sample's person, a soft coverage under the predicted final nodes with the coverage
under the simulated ones: binary cross-entropy, each point's soft coverage
``sigmoid((COVER_RADIUS - d) / SOFTNESS)`` of its distance d to the nearest node. It needs
each training graph's body points (``ClothGraphDataset(..., points=True)``).

The planner only ever compares pulls of one settled scene, so an error that two pulls share
(where the cloth lay before either) cannot change its choice; only an error in the change
between them can. The pair term asks for that change: for every two pulls of one scene in a
batch (graphs with the same ``scene``; ``robe.model.training`` then batches whole scenes),
the squared difference of their coverage errors, (e_i - e_j)^2 per body point, with e the
soft coverage minus the simulated one.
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


def coverages(batch: Data, predicted: Tensor) -> tuple[Tensor, Tensor]:
    """(B, P) soft coverage of each body point under the predicted final nodes (from
    ``predicted`` displacement in metres, (N, D)) and (B, P) its simulated coverage (0 or 1)."""
    start = batch.pos[:, :2]
    pred, mask = to_dense_batch(start + predicted[:, :2], batch.batch)
    true, _ = to_dense_batch(start + batch.y[:, :2], batch.batch)
    points = batch.points.view(-1, N_POINTS, 2)
    soft = torch.sigmoid((COVER_RADIUS - nearest_distance(points, pred, mask)) / SOFTNESS)
    target = (nearest_distance(points, true, mask) < COVER_RADIUS).to(soft.dtype)
    return soft, target


def coverage_term(batch: Data, predicted: Tensor) -> Tensor:
    """The cross-entropy of the predicted soft coverage against the simulated coverage, over
    every body point of the batch."""
    return _cross_entropy(*coverages(batch, predicted))


def pair_term(batch: Data, predicted: Tensor) -> Tensor:
    """The mean over every two pulls of one scene in the batch and every body point of the
    squared difference of their coverage errors; 0 when no scene has two pulls here."""
    soft, target = coverages(batch, predicted)
    return _pair_error(batch.scene, soft - target)


def _cross_entropy(soft: Tensor, target: Tensor) -> Tensor:
    return F.binary_cross_entropy(soft.clamp(1e-6, 1 - 1e-6), target)


def _pair_error(scene: Tensor, error: Tensor) -> Tensor:
    i, j = torch.triu_indices(len(error), len(error), offset=1, device=error.device)
    same = scene[i] == scene[j]
    if not bool(same.any()):
        return error.sum() * 0.0  # keeps the graph: a batch of single pulls adds nothing
    return (error[i[same]] - error[j[same]]).square().mean()


def training_loss(
    model, batch: Data, coverage_weight: float = 0.0, pair_weight: float = 0.0
) -> Tensor:
    """The displacement MSE (``ClothDynamics.loss``), plus ``coverage_weight`` times the
    coverage term and ``pair_weight`` times the pair term where set; one forward pass."""
    out = model(batch)
    loss = F.mse_loss(out, model.normalise_target(batch.y))
    if coverage_weight or pair_weight:
        soft, target = coverages(batch, model.denormalise(out))
        if coverage_weight:
            loss = loss + coverage_weight * _cross_entropy(soft, target)
        if pair_weight:
            loss = loss + pair_weight * _pair_error(batch.scene, soft - target)
    return loss
