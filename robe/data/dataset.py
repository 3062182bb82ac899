"""Datasets of cloth graphs: the merge step (manifest, split, normalisation statistics) and
a PyTorch Geometric dataset over the shards.

Split: by sample, deterministic. The samples of a distribution are numbered in manifest
order (shard 0 first); a permutation drawn from ``split_seed`` assigns the first
``val_fraction`` of it to validation, the next ``test_fraction`` to test, the rest to train.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from torch_geometric.data import Data
from torch_geometric.data import Dataset as PygDataset

from robe.data.collect import ShardError, load_shard
from robe.data.graph import graph_from_sample
from robe.files import sha256, write_json

SPLITS = ("train", "val", "test")
MODES = ("2d", "3d")


@dataclass(frozen=True)
class GraphSettings:
    """How raw clouds become graphs (SPEC section 3)."""

    voxel: float = 0.05
    radius: float = 0.06
    mode: str = "2d"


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


def _graphs(arrays: dict, settings: GraphSettings, rows=None) -> list[Data]:
    rows = range(len(arrays["action"])) if rows is None else rows
    return [
        graph_from_sample(
            arrays["cloth_initial"][i],
            arrays["cloth_final"][i],
            arrays["action"][i],
            voxel=settings.voxel,
            radius=settings.radius,
            mode=settings.mode,
        )
        for i in rows
    ]


def _moments(x: torch.Tensor) -> dict[str, list[float]]:
    return {"mean": x.mean(0).tolist(), "std": x.std(0).clamp_min(1e-6).tolist()}


def normalisation_stats(graphs: list[Data]) -> dict[str, dict[str, list[float]]]:
    """Per-feature mean and std of node features, edge features and targets."""
    return {
        "x": _moments(torch.cat([g.x for g in graphs])),
        "edge_attr": _moments(torch.cat([g.edge_attr for g in graphs])),
        "y": _moments(torch.cat([g.y for g in graphs])),
        "nodes_per_graph": float(np.mean([g.num_nodes for g in graphs])),
        "edges_per_graph": float(np.mean([g.num_edges for g in graphs])),
    }


def merge(
    shards: list[str | Path],
    sidecars: list[str | Path],
    manifest_out: str | Path,
    stats_out: str | Path,
    *,
    split: SplitSettings,
    graph: GraphSettings,
) -> dict:
    """Check every shard against its sidecar; write the manifest and the statistics of the
    training split for both graph modes. A damaged shard raises ``ShardError`` by name."""
    entries, arrays = [], []
    for shard, sidecar in zip(shards, sidecars, strict=True):
        meta = json.loads(Path(sidecar).read_text())
        digest = sha256(shard)
        if digest != meta["sha256"]:
            raise ShardError(f"shard {shard} does not match its sidecar's checksum")
        data = load_shard(shard)
        entries.append(
            {
                "file": Path(shard).name,
                "samples": len(data["action"]),
                "sha256": digest,
                "distribution": meta["distribution"],
            }
        )
        arrays.append(data)
    total = sum(e["samples"] for e in entries)
    parts = split_indices(total, split)
    manifest = {
        "shards": entries,
        "samples": total,
        "split": {
            "seed": split.seed,
            "val_fraction": split.val_fraction,
            "test_fraction": split.test_fraction,
            "counts": {k: len(v) for k, v in parts.items()},
        },
    }
    joined = {k: np.concatenate([a[k] for a in arrays]) for k in arrays[0]}
    stats = {}
    for mode in MODES:
        settings = GraphSettings(graph.voxel, graph.radius, mode)
        stats[mode] = normalisation_stats(_graphs(joined, settings, parts["train"]))
    stats["graph"] = {"voxel": graph.voxel, "radius": graph.radius}
    write_json(stats_out, stats)
    write_json(manifest_out, manifest)
    return manifest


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
        graph: GraphSettings = GraphSettings(),
        limit: int | None = None,
    ) -> None:
        super().__init__(root=None)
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
        self.rows = rows
        self.settings = graph
        self.raw = {k: v[rows] for k, v in joined.items()}
        self._graphs = _graphs(joined, graph, rows)

    def len(self) -> int:
        return len(self._graphs)

    def get(self, idx: int) -> Data:
        return self._graphs[idx]
