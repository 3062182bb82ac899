"""Datasets of cloth graphs: the merge step (manifest and split) and a PyTorch Geometric
dataset over the shards.

Observation: the shards hold the simulator's mesh vertices; a graph is built from what a depth
camera would see, the blanket's fixed surface points (``robe.geometry.blanket``), computed
from the vertices with the mesh recorded in the manifest (``observation="surface"``), or from
the vertices themselves (``observation="vertices"``, the reference's way).

Split: by sample, deterministic. The samples of a distribution are numbered in manifest
order (shard 0 first); a permutation drawn from ``split_seed`` assigns the first
``val_fraction`` of it to validation, the next ``test_fraction`` to test, the rest to train.
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import torch
from torch_geometric.data import Data
from torch_geometric.data import Dataset as PygDataset

from robe.data.collect import ShardError, load_shard
from robe.data.graph import GraphSettings, graph_from_sample
from robe.files import sha256, write_json
from robe.geometry.blanket import SurfaceSamples, grid_surface
from robe.geometry.body import body_points

SPLITS = ("train", "val", "test")


@dataclass(frozen=True)
class Mesh:
    """The simulated blanket's grid mesh (``robe.sim.SimSettings``' cloth_* fields)."""

    nx: int
    ny: int
    width: float
    length: float
    spacing: float

    @classmethod
    def of_settings(cls, settings: dict) -> Mesh:
        return cls(
            int(settings["cloth_nx"]),
            int(settings["cloth_ny"]),
            float(settings["cloth_width"]),
            float(settings["cloth_length"]),
            float(settings["surface_spacing"]),
        )

    def samples(self) -> SurfaceSamples:
        return grid_surface(self.nx, self.ny, self.width, self.length, self.spacing)


@dataclass(frozen=True)
class SplitSettings:
    seed: int = 0
    val_fraction: float = 0.1
    test_fraction: float = 0.1


def split_indices(n: int, split: SplitSettings) -> dict[str, np.ndarray]:
    """Sample indices of each split (sorted), a function of (n, split) only."""
    if not (0 <= split.val_fraction < 1 and 0 <= split.test_fraction < 1):
        raise ValueError("split fractions must lie in [0, 1)")
    perm = np.random.default_rng(split.seed).permutation(n)
    n_val = round(n * split.val_fraction)
    n_test = round(n * split.test_fraction)
    if n - n_val - n_test < 1:
        raise ValueError(f"{n} samples leave nothing to train on after the split")
    parts = {
        "val": perm[:n_val],
        "test": perm[n_val : n_val + n_test],
        "train": perm[n_val + n_test :],
    }
    return {k: np.sort(v) for k, v in parts.items()}


def observed(cloth: np.ndarray, settings: GraphSettings, mesh: Mesh | None) -> np.ndarray:
    """The cloud a graph is built from: surface points of the mesh state, or the vertices."""
    if settings.observation == "vertices":
        return cloth
    if mesh is None:
        raise ValueError("the surface observation needs the blanket's mesh")
    return mesh.samples().points(cloth)


def _graphs(
    arrays: dict, settings: GraphSettings, rows=None, mesh: Mesh | None = None, points=False
):
    """Graphs of the samples ``rows`` (all by default); with ``points`` each also holds its
    person's body points (``points`` (P, 2)) and its settled scene's seed (``scene`` (1,)),
    for the coverage losses (robe.model.coverage)."""
    rows = range(len(arrays["action"])) if rows is None else rows
    samples = mesh.samples() if settings.observation == "surface" else None
    out = []
    for i in rows:
        initial, final = arrays["cloth_initial"][i], arrays["cloth_final"][i]
        if samples is not None:
            initial, final = samples.points(initial), samples.points(final)
        person = (arrays["pose"][i], arrays["body"][i])
        graph = graph_from_sample(initial, final, arrays["action"][i], settings, person)
        if points:
            bp = body_points(arrays["pose"][i], arrays["body"][i]).points
            graph.points = torch.from_numpy(bp.astype(np.float32))
            graph.scene = torch.tensor([int(arrays["scene_seed"][i])])
        out.append(graph)
    return out


def _moments(x: torch.Tensor) -> dict[str, list[float]]:
    return {"mean": x.mean(0).tolist(), "std": x.std(0).clamp_min(1e-6).tolist()}


def normalisation_stats(
    graphs: list[Data], feature_map: torch.Tensor | None = None
) -> dict[str, dict[str, list[float]]]:
    """Per-feature mean and std of node inputs (``x @ feature_map.T``; ``robe.model.features``),
    edge features and targets."""
    x = torch.cat([g.x for g in graphs])
    return {
        "x": _moments(x if feature_map is None else x @ feature_map.T),
        "edge_attr": _moments(torch.cat([g.edge_attr for g in graphs])),
        "y": _moments(torch.cat([g.y for g in graphs])),
        "nodes_per_graph": float(np.mean([g.num_nodes for g in graphs])),
        "edges_per_graph": float(np.mean([g.num_edges for g in graphs])),
    }


def merge(
    shards: list[str | Path],
    sidecars: list[str | Path],
    manifest_out: str | Path,
    *,
    split: SplitSettings,
) -> dict:
    """Check every shard against its sidecar and write the manifest: the shards (paths
    relative to the manifest's folder) with their checksums, the split and the blanket's
    mesh. A damaged shard raises ``ShardError``."""
    entries, meshes = [], set()
    for shard, sidecar in zip(shards, sidecars, strict=True):
        meta = json.loads(Path(sidecar).read_text())
        digest = sha256(shard)
        if digest != meta["sha256"]:
            raise ShardError(f"shard {shard} does not match its sidecar's checksum")
        data = load_shard(shard)
        meshes.add(Mesh.of_settings(meta["settings"]))
        entries.append(
            {
                # Relative to the manifest's folder: shards of other folders (an aggregation
                # round's dataset lists the random shards too) are found from it.
                "file": os.path.relpath(shard, Path(manifest_out).parent),
                "samples": len(data["action"]),
                "sha256": digest,
                "distribution": meta["distribution"],
            }
        )
    if len(meshes) != 1:
        raise ShardError(f"the shards were simulated with different blanket meshes: {meshes}")
    total = sum(e["samples"] for e in entries)
    parts = split_indices(total, split)
    manifest = {
        "shards": entries,
        "samples": total,
        "mesh": asdict(meshes.pop()),
        "split": {
            "seed": split.seed,
            "val_fraction": split.val_fraction,
            "test_fraction": split.test_fraction,
            "counts": {k: len(v) for k, v in parts.items()},
        },
    }
    write_json(manifest_out, manifest)
    return manifest


def load_split(
    manifest: str | Path, split: str = "train", limit: int | None = None
) -> tuple[dict[str, np.ndarray], np.ndarray, Mesh]:
    """(arrays of the split's samples, their row numbers, the blanket's mesh) of a merged
    dataset; the shards are found beside the manifest and checked against its checksums.
    ``split`` is train, val, test or all; ``limit`` keeps the first n samples."""
    if split not in (*SPLITS, "all"):
        raise ValueError(f"split must be one of {SPLITS} or 'all', got {split!r}")
    manifest = Path(manifest)
    meta = json.loads(manifest.read_text())
    arrays = []
    for entry in meta["shards"]:
        path = manifest.parent / entry["file"]
        if not path.exists():
            raise ShardError(f"shard {path} listed in {manifest} is missing")
        if sha256(path) != entry["sha256"]:
            raise ShardError(f"shard {path} changed since {manifest} was written")
        arrays.append(load_shard(path))
    joined = {k: np.concatenate([a[k] for a in arrays]) for k in arrays[0]}
    s = meta["split"]
    if split == "all":  # a held-out distribution: every sample
        rows = np.arange(meta["samples"])
    else:
        settings = SplitSettings(s["seed"], s["val_fraction"], s["test_fraction"])
        rows = split_indices(meta["samples"], settings)[split]
    if limit is not None:
        rows = rows[:limit]
    return {k: v[rows] for k, v in joined.items()}, rows, Mesh(**meta["mesh"])


class ClothGraphDataset(PygDataset):
    """The graphs of one split of a merged dataset, built in memory from the shards.

    ``manifest`` is the merge step's ``manifest.json``; shards are found beside it and
    verified against its checksums. ``split`` is train, val, test or all (every sample, for
    a held-out distribution). ``limit`` keeps the first n samples of the split (for
    training-set-size variants: a smaller set is a prefix of a larger one).
    """

    def __init__(
        self,
        manifest: str | Path,
        split: str = "train",
        graph: GraphSettings | None = None,
        limit: int | None = None,
        points: bool = False,
    ) -> None:
        super().__init__(root=None)
        graph = graph or GraphSettings()
        self.raw, self.rows, self.mesh = load_split(manifest, split, limit)
        self.settings = graph
        self._graphs = _graphs(self.raw, graph, None, self.mesh, points)

    def len(self) -> int:
        return len(self._graphs)

    def get(self, idx: int) -> Data:
        return self._graphs[idx]
