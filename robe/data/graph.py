"""Cloth graphs for the dynamics model: radius edges over processed blanket points.

One node per kept blanket point; an edge joins two nodes closer than d (paper: d = 0.06 m,
|p_i - p_j| < d); the pick-and-place action is a global vector appended to every node.

Edge convention (PyTorch Geometric's default "source_to_target" flow): edge_index[0] is the
source j (message sender) and edge_index[1] the destination i (receiver); both directions of
every pair are present.
"""

from __future__ import annotations

import numpy as np
import torch
from scipy.spatial import cKDTree
from torch_geometric.data import Data

from robe.geometry.bed import BED_FEATURES, bed_features
from robe.geometry.body import BODY_FEATURES, body_features
from robe.geometry.cloud import Mode, process_cloud

ACTION_DIM = 4  # (grasp x, grasp y, release x, release y), bed frame, metres
__all__ = [
    "ACTION_DIM",
    "BED_FEATURES",
    "BODY_FEATURES",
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
    *,
    voxel: float = 0.05,
    radius: float = 0.06,
    mode: Mode = "2d",
    nodes: str = "nearest",
    person: tuple[np.ndarray, np.ndarray] | None = None,
    bed: bool = False,
) -> Data:
    """Training graph from one raw (N, 3) initial/final cloud pair and its action.

    `process_cloud` chooses the nodes on the initial cloud; `y` is the displacement of the
    same vertices to the final cloud. With ``person`` (pose 28, body 9) and/or ``bed`` every
    node also sees the body and/or the mattress's edges (``node_context``). See `build_graph`
    for the fields.
    """
    pc = process_cloud(cloth_initial, cloth_final, voxel=voxel, mode=mode, nodes=nodes)
    extra = node_context(pc.initial[:, :2], person, bed)
    return build_graph(pc.initial, action, radius=radius, target=pc.displacement, extra=extra)


def node_context(
    nodes_xy: np.ndarray, person: tuple[np.ndarray, np.ndarray] | None = None, bed: bool = False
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


def context_size(body: bool = False, bed: bool = False) -> int:
    """X, the number of ``node_context`` columns."""
    return BODY_FEATURES * bool(body) + BED_FEATURES * bool(bed)
