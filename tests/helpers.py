"""Shared test helpers: evaluation records, a tiny untrained dynamics model, a stand-in model
with a known answer and an in-place paper-fold world."""

from __future__ import annotations

import importlib.util
import sys
from collections.abc import Callable
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import torch

from robe.baselines.ppo.standin import PaperFoldScene
from robe.data.cloud import process_cloud
from robe.data.dataset import normalisation_stats
from robe.data.graph import build_graph
from robe.evaluation.records import RECORD_DEFAULTS
from robe.geometry.objective import COVER_RADIUS
from robe.geometry.outcome import TargetPoints
from robe.geometry.pose import DEFAULT_BODY, DEFAULT_POSE
from robe.model.network import ClothDynamics, ModelConfig


def tiny_model(dim: int = 2) -> ClothDynamics:
    """An untrained small model (2D, or 3D with ``dim=3``) normalised on paper-fold graphs."""
    torch.manual_seed(0)
    model = ClothDynamics(ModelConfig(dim=dim, hidden=16, edge_hidden=8, steps=2))
    nodes = process_cloud(PaperFoldScene(0).surface, mode=f"{dim}d").initial
    rng = np.random.default_rng(0)
    graphs = [
        build_graph(nodes, rng.uniform(-0.4, 0.4, 4), target=rng.normal(0, 0.05, nodes.shape))
        for _ in range(3)
    ]
    model.set_normalisation(normalisation_stats(graphs, model.feature_map))
    model.graph = {"voxel": 0.05, "radius": 0.06, "observation": "surface"}
    return model.eval()


class StandInModel:
    """A dynamics model whose answer the test knows: ``displace(nodes (M, D), actions (B, 4))
    -> (B, M, D)`` metres, called on each population's graph as the planner calls a trained
    model (``predict_actions``); duck-typed like ``ClothDynamics`` for ``graph_settings`` and
    ``Ensemble``."""

    def __init__(
        self, displace: Callable[[np.ndarray, np.ndarray], np.ndarray], dim: int = 2
    ) -> None:
        self.displace = displace
        self.config = SimpleNamespace(dim=dim)
        self.graph = {"voxel": 0.05, "radius": 0.06, "observation": "surface"}

    def eval(self) -> StandInModel:
        return self

    def predict_actions(self, graph, actions: torch.Tensor) -> torch.Tensor:
        nodes = graph.pos.numpy().astype(float)
        disp = self.displace(nodes, actions.numpy().astype(float))
        return torch.as_tensor(np.asarray(disp), dtype=torch.float32)


def carried_off(
    target: str,
    share: Callable[[np.ndarray], np.ndarray],
    pose: np.ndarray = DEFAULT_POSE,
    body: np.ndarray = DEFAULT_BODY,
) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    """A stand-in's answer that rewards what ``share(actions (B, 4)) -> (B,)`` rewards: the
    nodes that cover only ``target``'s points (no other body point within the cover radius)
    are carried off the bed, the first ``share`` of them (by node order; 90% at share 0.9),
    and no other node moves. Moving such a node bares target points and nothing else, so O
    and F1 grow with the share."""
    from scipy.spatial.distance import cdist

    points = TargetPoints.of(pose, body, target)

    def displace(nodes: np.ndarray, actions: np.ndarray) -> np.ndarray:
        near = cdist(nodes[:, :2], points.points) < COVER_RADIUS
        only = near[:, points.target_mask].any(1) & ~near[:, ~points.target_mask].any(1)
        movable = np.flatnonzero(only)
        thresholds = np.full(len(nodes), np.inf)
        thresholds[movable] = 0.9 * np.arange(1, len(movable) + 1) / len(movable)
        moved = np.asarray(share(actions))[:, None] >= thresholds[None]
        disp = np.zeros((len(actions), *nodes.shape))
        disp[..., 0] = np.where(moved, 3.0, 0.0)
        return disp

    return displace


def still(nodes: np.ndarray, actions: np.ndarray) -> np.ndarray:
    """A stand-in's answer that nothing moves, whatever the action."""
    return np.zeros((len(actions), *nodes.shape))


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


def record(**fields) -> dict:
    """One evaluation record with every column of ``RECORD_COLUMNS``: ``fields`` over
    plain defaults (an ok one-action rollout of the training distribution)."""
    rec = {
        **RECORD_DEFAULTS,
        "method": "geometric",
        "distribution": "training",
        "scene_seed": 1000,
        "target": "right_arm",
        "action_gx": 0.1,
        "action_gy": 0.2,
        "action_rx": 0.3,
        "action_ry": 0.4,
        "grasp_valid": True,
        "tp": 3,
        "fn": 1,
        "fp": 0.5,
        "f1": 0.5,
        "f1_paper": 0.25,
        "objective": -0.5,
        "steps": 1,
        "f1_step1": 0.5,
        "planning_s": 1.5,
    }
    unknown = set(fields) - set(rec)
    if unknown:
        raise KeyError(f"not record columns: {sorted(unknown)}")
    rec.update(fields)
    return rec


ROOT = Path(__file__).resolve().parents[1]
CI_CONFIG = ROOT / "tests" / "config" / "ci.yaml"
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))


def workflow_cmd(work: Path, *args: str) -> list[str]:
    """The snakemake command that runs this checkout's workflow in ``work`` on the CI
    configuration, with ``args`` (more config files first, then options and targets)."""
    cmd = [SNAKEMAKE, "-s", str(ROOT / "Snakefile"), "--directory", str(work)]
    return [*cmd, "--configfile", str(CI_CONFIG), *args]


def load_screenshots():
    """docs/screenshots.py (a script, not a package module): its server, browser and report
    helpers are what the page and server tests drive."""
    spec = importlib.util.spec_from_file_location("screenshots", ROOT / "docs" / "screenshots.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
