"""The coverage loss: low where the predicted nodes cover the body points as the simulated
ones do, and a gradient that reaches the network."""

from __future__ import annotations

import numpy as np
import torch
from torch_geometric.data import Batch

from robe.data.graph import build_graph
from robe.geometry.body import body_points
from robe.geometry.pose import DEFAULT_BODY, DEFAULT_POSE
from robe.model.coverage import coverage_term, training_loss
from robe.model.network import ClothDynamics, ModelConfig


def covering_graph(shift: float):
    """A sheet of nodes on the body points' box, pulled off by ``shift`` (m) in x."""
    points = body_points(DEFAULT_POSE, DEFAULT_BODY).points
    lo, hi = points.min(0) - 0.05, points.max(0) + 0.05
    gx, gy = np.meshgrid(np.arange(lo[0], hi[0], 0.04), np.arange(lo[1], hi[1], 0.04))
    pos = np.stack([gx.ravel(), gy.ravel()], axis=1)
    y = np.zeros_like(pos)
    y[:, 0] = shift
    g = build_graph(pos, np.zeros(4), target=y)
    g.points = torch.from_numpy(points.astype(np.float32))
    return g


def test_the_term_is_small_for_the_simulated_outcome_and_large_for_another():
    batch = Batch.from_data_list([covering_graph(0.0), covering_graph(2.0)])
    right = coverage_term(batch, batch.y)
    wrong = coverage_term(batch, torch.tensor([1.0, 0.0]).expand_as(batch.y))
    assert right < 0.1 < wrong


def test_the_loss_adds_the_weighted_term_and_its_gradient_reaches_the_network():
    torch.manual_seed(0)
    model = ClothDynamics(ModelConfig(hidden=8, steps=1))
    batch = Batch.from_data_list([covering_graph(0.3)])
    plain = training_loss(model, batch)
    both = training_loss(model, batch, coverage_weight=2.0)
    assert both > plain
    both.backward()
    assert model.decoder.linears[-1].weight.grad.abs().sum() > 0
