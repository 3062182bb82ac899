"""The coverage loss: low where the predicted nodes cover the body points as the simulated
ones do, and a gradient that reaches the network."""

from __future__ import annotations

import numpy as np
import torch
from torch_geometric.data import Batch

from robe.data.dataset import normalisation_stats
from robe.data.graph import build_graph
from robe.geometry.body import body_points
from robe.geometry.pose import DEFAULT_BODY, DEFAULT_POSE
from robe.model.coverage import coverage_term, pair_term, training_loss
from robe.model.network import ClothDynamics, ModelConfig
from robe.model.settings import TrainConfig
from robe.model.training import train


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


def pulled(scene: int, shift: float):
    g = covering_graph(shift)
    g.scene = torch.tensor([scene])
    return g


def test_the_pair_term_asks_only_for_the_change_between_pulls_of_one_scene():
    # Two pulls of one scene, both predicted as not moving the sheet: the one that uncovers
    # everything is mispredicted, so their coverage errors differ.
    batch = Batch.from_data_list([pulled(7, 0.0), pulled(7, 2.0)])
    unmoved = torch.zeros_like(batch.y)
    assert pair_term(batch, unmoved) > 0.5
    assert pair_term(batch, batch.y) < 0.01
    # Two pulls that both left the body bare, both predicted as not moving: the same error.
    shared = Batch.from_data_list([pulled(3, 2.0), pulled(3, 2.5)])
    assert pair_term(shared, torch.zeros_like(shared.y)) < 0.01  # the same error twice
    # Pulls of different scenes are never compared.
    apart = Batch.from_data_list([pulled(1, 0.0), pulled(2, 2.0)])
    assert pair_term(apart, torch.zeros_like(apart.y)) == 0.0


def test_the_pair_weight_adds_the_term_to_the_loss():
    torch.manual_seed(0)
    model = ClothDynamics(ModelConfig(hidden=8, steps=1))
    batch = Batch.from_data_list([pulled(5, 0.0), pulled(5, 2.0)])
    plain = training_loss(model, batch)
    both = training_loss(model, batch, pair_weight=2.0)
    assert both > plain
    both.backward()
    assert model.decoder.linears[-1].weight.grad.abs().sum() > 0


def test_training_with_the_pair_loss_batches_whole_scenes_and_repeats():
    graphs = [pulled(1, 0.0), pulled(2, 0.5), pulled(1, 2.0), pulled(2, 0.1)]
    cfg = TrainConfig(epochs=2, batch_size=2, lr=1e-3, seed=0, device="cpu", pair_weight=1.0)
    histories = []
    for _ in range(2):
        torch.manual_seed(0)
        model = ClothDynamics(ModelConfig(hidden=8, steps=1))
        model.set_normalisation(normalisation_stats(graphs))
        result = train(model, graphs, graphs, cfg)
        histories.append([r["train_loss"] for r in result.history])
    assert histories[0] == histories[1]
    assert all(np.isfinite(histories[0]))
