"""Cloth graphs for the dynamics model: radius edges over processed blanket points.

One node per kept blanket point; an edge joins two nodes closer than d (paper: d = 0.06 m,
|p_i - p_j| < d); the pick-and-place action is a global vector appended to every node.

Edge convention (PyTorch Geometric's default "source_to_target" flow): edge_index[0] is the
source j (message sender) and edge_index[1] the destination i (receiver); both directions of
every pair are present.

``GraphSettings`` is the one record of how a model's graphs are built: the workflow's
``graph`` section and a variant's own keys make it, the model file stores it (``robe.model.
files``), and training, the planner and PPO's model environment read it back.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields
from typing import Any

import numpy as np
import torch
from scipy.spatial import cKDTree
from torch_geometric.data import Data

from robe.geometry.bed import BED_FEATURES, bed_features
from robe.geometry.body import BODY_FEATURES, body_features
from robe.geometry.cloud import MODES, process_cloud

ACTION_DIM = 4  # (grasp x, grasp y, release x, release y), bed frame, metres
OBSERVATIONS = ("surface", "vertices")
#: How a voxel of each observation becomes a node (``robe.geometry.cloud.NODES``): the mean of a
#: dense surface's points in it, or the mesh vertex nearest its centroid (the reference's).
NODES_OF = {"surface": "centroid", "vertices": "nearest"}
__all__ = [
    "ACTION_DIM",
    "BED_FEATURES",
    "BODY_FEATURES",
    "NODES_OF",
    "OBSERVATIONS",
    "GraphSettings",
    "build_graph",
    "context_size",
    "graph_from_sample",
    "node_context",
    "radius_edges",
]


def _as_pos(pos: np.ndarray, name: str = "pos") -> np.ndarray:
    """Return `pos` as a finite float64 (M, D) array with D in {2, 3}, or raise ValueError."""
    arr = np.asarray(pos, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] not in (2, 3):
        raise ValueError(f"{name} must have shape (M, 2) or (M, 3), got {arr.shape}")
    if arr.shape[0] == 0:
        raise ValueError(f"{name} is empty")
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} contains NaN or inf")
    return arr


def radius_edges(pos: np.ndarray, radius: float = 0.06) -> np.ndarray:
    """Directed edges between all node pairs strictly closer than `radius`.

    Strict `<` as in the paper; distances are compared in float64 with no tolerance, so a
    pair lying within rounding (~1e-16 m) of `radius` may fall either way. Real clouds never
    sit there; lattices built at exactly `radius` spacing should not be used to test it.

    Args:
        pos: (M, D) node positions.
        radius: edge threshold d in metres.

    Returns:
        (2, E) int64 edge_index with both directions of each pair, no self loops, sorted by
        source then destination (row 0 = source j, row 1 = destination i).
    """
    p = _as_pos(pos)
    if not (np.isfinite(radius) and radius > 0):
        raise ValueError(f"radius must be a positive finite distance, got {radius}")
    pairs = cKDTree(p).query_pairs(radius, output_type="ndarray").reshape(-1, 2)
    # query_pairs keeps d <= r; drop the pairs at exactly r to make the test strict.
    keep = np.linalg.norm(p[pairs[:, 0]] - p[pairs[:, 1]], axis=1) < radius
    pairs = pairs[keep].astype(np.int64)
    src = np.concatenate([pairs[:, 0], pairs[:, 1]])
    dst = np.concatenate([pairs[:, 1], pairs[:, 0]])
    order = np.lexsort((dst, src))
    return np.stack([src[order], dst[order]])


def build_graph(
    pos: np.ndarray,
    action: np.ndarray,
    radius: float = 0.06,
    target: np.ndarray | None = None,
    extra: np.ndarray | None = None,
) -> Data:
    """Build the dynamics model's input graph for one cloth state and one candidate action.

    Fields of the returned `Data` (M nodes, E directed edges, D = 2 or 3 spatial dims):
        pos: (M, D) float32 node positions.
        x: (M, D + 4) float32 node features, [position (D), action (4)]: the paper's node
            features, position plus the global action (grasp xy, release xy) on every node;
            (M, D + 4 + X) with ``extra`` (M, X) per-node features appended (what each
            node sees of its surroundings, ``node_context``).
        action: (1, 4) float32 the action once per graph (batches stack it to (B, 4)).
        edge_index: (2, E) int64, row 0 = source j (sender), row 1 = destination i
            (receiver), from `radius_edges`.
        edge_attr: (E, D + 1) float32 edge features, [pos[i] - pos[j] (D), |pos[i] - pos[j]|
            (1)] with i = edge_index[1], j = edge_index[0]: relative displacement and distance.
        y: (M, D) float32 target per-node displacement (final - initial), only when `target`
            is given.
    """
    p = _as_pos(pos)
    a = np.asarray(action, dtype=np.float64)
    if a.size != ACTION_DIM or a.ndim > 2 or (a.ndim == 2 and a.shape[0] != 1):
        raise ValueError(f"action must have shape (4,) or (1, 4), got {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError("action contains NaN or inf")
    a = a.reshape(1, ACTION_DIM)
    edge_index = radius_edges(p, radius)
    rel = p[edge_index[1]] - p[edge_index[0]]
    edge_attr = np.concatenate([rel, np.linalg.norm(rel, axis=1, keepdims=True)], axis=1)
    x = np.concatenate([p, np.broadcast_to(a, (p.shape[0], ACTION_DIM))], axis=1)
    if extra is not None:
        extra = np.asarray(extra, dtype=np.float64)
        if extra.ndim != 2 or extra.shape[0] != p.shape[0] or not np.isfinite(extra).all():
            raise ValueError(f"extra must be finite with one row per node, got {extra.shape}")
        x = np.concatenate([x, extra], axis=1)

    fields = {
        "pos": torch.from_numpy(p.astype(np.float32)),
        "x": torch.from_numpy(x.astype(np.float32)),
        "action": torch.from_numpy(a.astype(np.float32)),
        "edge_index": torch.from_numpy(edge_index),
        "edge_attr": torch.from_numpy(edge_attr.astype(np.float32)),
    }
    if target is not None:
        t = np.asarray(target, dtype=np.float64)
        if t.shape != p.shape:
            raise ValueError(f"target must have the shape of pos {p.shape}, got {t.shape}")
        if not np.isfinite(t).all():
            raise ValueError("target contains NaN or inf")
        fields["y"] = torch.from_numpy(t.astype(np.float32))
    return Data(**fields)


def graph_from_sample(
    cloth_initial: np.ndarray,
    cloth_final: np.ndarray,
    action: np.ndarray,
    settings: GraphSettings | None = None,
    person: tuple[np.ndarray, np.ndarray] | None = None,
) -> Data:
    """Training graph from one raw (N, 3) initial/final cloud pair and its action, built as
    ``settings`` says (``GraphSettings()`` by default).

    `process_cloud` chooses the nodes on the initial cloud; `y` is the displacement of the
    same vertices to the final cloud. A body- or bed-aware model's nodes also see the person
    (``person`` = (pose 28, body 9)) or the mattress's edges (``GraphSettings.context``).
    See `build_graph` for the fields.
    """
    s = settings or GraphSettings()
    pc = process_cloud(cloth_initial, cloth_final, voxel=s.voxel, mode=s.mode, nodes=s.nodes)
    extra = s.context(pc.initial[:, :2], person)
    return build_graph(pc.initial, action, radius=s.radius, target=pc.displacement, extra=extra)


def node_context(
    nodes_xy: np.ndarray, person: tuple[np.ndarray, np.ndarray] | None, bed: bool
) -> np.ndarray | None:
    """(M, X) what each node sees beside the cloth, or None for the paper's cloth-only model:
    the person (``robe.geometry.body.body_features``, given (pose, body)), then the
    mattress's edges (``robe.geometry.bed.bed_features``). Training graphs and the planner's
    graph both build it here, so the columns always come in this order."""
    parts = []
    if person is not None:
        parts.append(body_features(nodes_xy, *person))
    if bed:
        parts.append(bed_features(nodes_xy))
    return np.concatenate(parts, axis=1) if parts else None


def context_size(body: bool, bed: bool) -> int:
    """X, the number of ``node_context`` columns."""
    return BODY_FEATURES * bool(body) + BED_FEATURES * bool(bed)


@dataclass(frozen=True)
class GraphSettings:
    """How a cloud becomes a model's graph (paper Sec. III-B): voxel size and edge radius (m),
    2D or 3D (``mode``), what is observed (``observation``: the blanket's surface points or
    its mesh vertices), and whether each node also sees the person under the blanket
    (``body``) and the mattress's edges (``bed``), ``node_context``'s columns."""

    voxel: float = 0.05
    radius: float = 0.06
    mode: str = "2d"
    observation: str = "surface"
    body: bool = False
    bed: bool = False

    def __post_init__(self) -> None:
        for name in ("voxel", "radius"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ValueError(f"graph {name} must be a number, got {value!r}")
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"graph {name} must be a positive distance, got {value}")
            object.__setattr__(self, name, float(value))
        if self.mode not in MODES:
            raise ValueError(f"mode must be one of {MODES}, got {self.mode!r}")
        if self.observation not in OBSERVATIONS:
            raise ValueError(f"observation must be one of {OBSERVATIONS}, got {self.observation!r}")
        for name in ("body", "bed"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"graph {name} must be true or false, got {getattr(self, name)!r}")

    @property
    def nodes(self) -> str:
        """How a voxel becomes a node (``NODES_OF``)."""
        return NODES_OF[self.observation]

    @property
    def dim(self) -> int:
        """D, the spatial dimension of the nodes and their displacements."""
        return 3 if self.mode == "3d" else 2

    @property
    def context_size(self) -> int:
        """X, the number of ``context`` columns."""
        return context_size(self.body, self.bed)

    def context(
        self, nodes_xy: np.ndarray, person: tuple[np.ndarray, np.ndarray] | None = None
    ) -> np.ndarray | None:
        """(M, X) the columns these settings give each node (``node_context``); ``person``
        (pose, body) is read only when ``body`` is set."""
        return node_context(nodes_xy, person if self.body else None, self.bed)

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> GraphSettings:
        """Settings from ``to_dict``'s keys; a key left out takes its default, an unknown one
        raises ``ValueError``."""
        unknown = set(d) - {f.name for f in fields(cls)}
        if unknown:
            raise ValueError(f"unknown graph settings: {sorted(unknown)}")
        return cls(**d)
