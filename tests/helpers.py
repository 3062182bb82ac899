"""Shared test helpers: evaluation records, a tiny untrained dynamics model, a stand-in model
with a known answer and an in-place paper-fold world."""

from __future__ import annotations

import copy
import importlib.util
import io
import sys
from collections.abc import Callable
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import torch

from robe.baselines.ppo.standin import PaperFoldScene
from robe.data.dataset import normalisation_stats
from robe.data.graph import GraphSettings, build_graph, node_context
from robe.evaluation.records import RECORD_DEFAULTS
from robe.geometry.bed import BED_X, BED_Z
from robe.geometry.cloud import process_cloud
from robe.geometry.objective import COVER_RADIUS
from robe.geometry.outcome import TargetPoints
from robe.geometry.pose import DEFAULT_BODY, DEFAULT_POSE, JOINTS
from robe.model.network import ClothDynamics, ModelConfig
from robe.sim.scene import ClothExplodedError, SimulationError


def tiny_model(dim: int = 2, bed: bool = False) -> ClothDynamics:
    """An untrained small model (2D, or 3D with ``dim=3``) normalised on paper-fold graphs;
    with ``bed`` its nodes also see the mattress's edges."""
    torch.manual_seed(0)
    graph = GraphSettings(mode=f"{dim}d", bed=bed)
    model = ClothDynamics(ModelConfig(graph=graph, hidden=16, edge_hidden=8, steps=2))
    nodes = process_cloud(PaperFoldScene(0).surface, mode=f"{dim}d").initial
    extra = node_context(nodes[:, :2], None, bed)
    rng = np.random.default_rng(0)
    graphs = [
        build_graph(
            nodes,
            rng.uniform(-0.4, 0.4, 4),
            target=rng.normal(0, 0.05, nodes.shape),
            extra=extra,
        )
        for _ in range(3)
    ]
    model.set_normalisation(normalisation_stats(graphs, model.feature_map))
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
        self.graph = GraphSettings(mode=f"{dim}d")
        self.config = SimpleNamespace(dim=dim, graph=self.graph)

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


class FoldScene(PaperFoldScene):
    """A paper-fold scene with the simulator scene's interface where the evaluation uses it:
    ``apply(action, fork=)`` (in place with ``fork=False``) and ``run_forked(fn)`` (on a copy,
    the arrays back through ``np.savez`` and the errors mapped as from the child process).

    ``drape``: the sheet beyond the mattress's sides hangs straight down (a 2D model unfolds
    it back out, a 3D model sees it at the edge). ``pose``: the person's pose instead of the
    default's. ``explode_at``: the k-th in-place action (1 = the first) explodes the cloth."""

    def __init__(
        self,
        seed: int = 3,
        *,
        drape: bool = False,
        pose: np.ndarray | None = None,
        explode_at: int | None = None,
    ) -> None:
        super().__init__(seed)
        if pose is not None:
            self._pose = np.asarray(pose, dtype=float).copy()
        if drape:
            side = np.abs(self._cloth[:, 0]) - BED_X
            hang = side > 0
            self._cloth[hang, 0] = np.sign(self._cloth[hang, 0]) * (BED_X + 0.002)
            self._cloth[hang, 2] = BED_Z - 0.002 - side[hang]
        self.explode_at, self.in_place = explode_at, 0

    def apply(self, action, *, fork: bool = True):
        if not fork:
            self.in_place += 1
            if self.in_place == self.explode_at:
                raise ClothExplodedError(f"the test's explosion at action {self.in_place}")
        out = super().apply(action)
        if not fork:
            self._cloth = out.cloth
        return out

    def run_forked(self, fn) -> dict[str, np.ndarray]:
        buf = io.BytesIO()
        try:
            np.savez(buf, **fn(copy.deepcopy(self)))
        except ClothExplodedError:
            raise
        except Exception as err:
            raise SimulationError(f"{type(err).__name__}: {err}") from None
        buf.seek(0)
        with np.load(buf, allow_pickle=False) as data:
            return {k: data[k] for k in data.files}


def hand_off_the_bed(pose: np.ndarray = DEFAULT_POSE) -> np.ndarray:
    """``pose`` with the right arm stretched out over the mattress's side, the wrist 8 cm
    beyond it: body points under a draped sheet's hanging part."""
    joints = np.asarray(pose, dtype=float).reshape(14, 2).copy()
    joints[JOINTS.index("right_wrist")] = [BED_X + 0.08, -0.3]
    joints[JOINTS.index("right_elbow")] = [BED_X - 0.05, -0.4]
    return joints.ravel()


class World:
    """A paper-fold scene driven in place: observe its surface, apply actions one by one."""

    def __init__(self, scene: PaperFoldScene | None = None) -> None:
        self.scene = PaperFoldScene(3) if scene is None else scene
        self.applied: list[np.ndarray] = []
        self.observed: list[np.ndarray] = []

    def observe(self) -> np.ndarray:
        self.observed.append(self.scene.surface)
        return self.observed[-1]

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
        "grasp_valid_step1": True,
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
#: Files the tests read: the small trained model and the example scene.
TRAINED = ROOT / "tests" / "fixtures" / "gnn2d-500.pt"
EXAMPLES = ROOT / "examples"
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))


def workflow_cmd(work: Path, *args: str) -> list[str]:
    """The snakemake command that runs this checkout's workflow in ``work`` on the CI
    configuration, with ``args`` (more config files first, then options and targets)."""
    cmd = [SNAKEMAKE, "-s", str(ROOT / "Snakefile"), "--directory", str(work)]
    return [*cmd, "--configfile", str(CI_CONFIG), *args]


def load_script(path: Path):
    """A script (docs/*.py, experiments/*.py) as a module: scripts, not package modules."""
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def load_docs_script(name: str):
    """docs/<name>.py as a module."""
    return load_script(ROOT / "docs" / f"{name}.py")


def overlay(name: str) -> Path:
    """A configuration file by name: config/<name>, or an experiment's overlay
    experiments/<experiment>/<name> (overlay names are unique across experiments)."""
    found = [p for p in (ROOT / "config" / name, *ROOT.glob(f"experiments/*/{name}")) if p.exists()]
    if len(found) != 1:
        raise FileNotFoundError(f"{name}: {len(found)} configuration files of that name")
    return found[0]


def load_screenshots():
    """docs/screenshots.py: its server, browser and report helpers are what the page and
    server tests drive."""
    return load_docs_script("screenshots")
