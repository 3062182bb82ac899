"""Shared test helpers: a tiny untrained dynamics model and an in-place paper-fold world."""

from __future__ import annotations

import numpy as np
import torch

from robe.baselines.ppo.standin import PaperFoldScene
from robe.data.cloud import process_cloud
from robe.data.dataset import normalisation_stats
from robe.data.graph import build_graph
from robe.model.network import ClothDynamics, ModelConfig


def tiny_model() -> ClothDynamics:
    torch.manual_seed(0)
    model = ClothDynamics(ModelConfig(hidden=16, edge_hidden=8, steps=2))
    nodes = process_cloud(PaperFoldScene(0).surface).initial
    rng = np.random.default_rng(0)
    graphs = [
        build_graph(nodes, rng.uniform(-0.4, 0.4, 4), target=rng.normal(0, 0.05, nodes.shape))
        for _ in range(3)
    ]
    model.set_normalisation(normalisation_stats(graphs, model.feature_map))
    model.graph = {"voxel": 0.05, "radius": 0.06, "observation": "surface"}
    return model.eval()


class World:
    """A paper-fold scene driven in place: observe its surface, apply actions one by one."""

    def __init__(self) -> None:
        self.scene = PaperFoldScene(3)
        self.applied: list[np.ndarray] = []

    def observe(self) -> np.ndarray:
        return self.scene.surface

    def execute(self, action: np.ndarray) -> None:
        self.applied.append(np.array(action))
        self.scene._cloth = self.scene.apply(action).cloth
