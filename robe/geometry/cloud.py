"""Blanket point-cloud processing: unfold the overhang, voxel-downsample, project.

Bed frame, metres: x across the bed, y along it (head toward -y), z up. The mattress top is
the rectangle |x| <= BED_X, |y| <= BED_Y at height z = BED_Z.

The dynamics model sees the blanket as a 2D graph, so cloth that hangs over the bed's edges
would collapse onto the edge line and its extent would be lost. `unfold_overhang` folds it
back up into the bed plane first; `voxel_downsample` then thins the cloud to one real vertex
per 5 cm voxel, chosen on the initial cloud so that the same vertices can be read off the
final cloud and give a per-node displacement target.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from robe.geometry.bed import BED_X, BED_Y, BED_Z

Mode = Literal["2d", "3d"]
MODES: tuple[str, ...] = ("2d", "3d")

# Points placed on a voxel face by construction (a lattice at a multiple of the voxel size)
# would otherwise fall either side of it by float rounding; a nudge of 1e-9 voxels puts them
# consistently in the upper voxel and moves no real point measurably.
_KEY_NUDGE = 1e-9


def _as_cloud(cloud: np.ndarray, name: str = "cloud", dims: int | None = 3) -> np.ndarray:
    """Return `cloud` as a finite float64 (N, dims) array, or raise ValueError saying why."""
    arr = np.asarray(cloud, dtype=np.float64)
    if arr.ndim != 2 or (dims is not None and arr.shape[1] != dims):
        want = f"(N, {dims})" if dims is not None else "(N, D)"
        raise ValueError(f"{name} must have shape {want}, got {arr.shape}")
    if arr.shape[0] == 0:
        raise ValueError(f"{name} is empty")
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} contains NaN or inf")
    return arr


def _check_mode(mode: str) -> None:
    if mode not in MODES:
        raise ValueError(f"mode must be one of {MODES}, got {mode!r}")


def unfold_overhang(cloud: np.ndarray) -> np.ndarray:
    """Fold blanket points that hang below the mattress top, outside its footprint, into the plane.

    Rule: a point p is overhanging when z < BED_Z and it lies outside the open footprint
    (|x| >= BED_X or |y| >= BED_Y). Let c be the point of the mattress-top rectangle nearest
    to p (the xy clipped to the rectangle, at z = BED_Z) and D = |p - c| its 3D distance. The
    point moves to c + D * u in the plane z = BED_Z, where u is the outward horizontal unit
    vector from c towards p (the side normal where p faces a side or the foot/head end; the
    direction away from the corner in the corner quadrants).

    Why: along a side this is exactly a rotation about the hinge line (the mattress edge) by
    the angle that brings p into the plane, so cloth hanging straight down h below the edge
    lands at |x| = BED_X + h, and a sheet draped over the edge unfolds to the flat sheet it
    was. The foot (y = +BED_Y) and head (y = -BED_Y) ends use the same rule. In a corner
    quadrant p is rotated about the corner point instead, which keeps its distance to the
    mattress and is continuous with the side rules on both neighbouring faces; no rigid
    unfolding is exact there, since the cloth at a corner must fold or stretch. A point lying
    exactly on a side face (|x| == BED_X) uses that face's normal. Points at or above the
    mattress plane, and points below it inside the footprint, are returned unchanged.

    Args:
        cloud: (N, 3) raw blanket vertices in the bed frame.

    Returns:
        (N, 3) float64 copy with the overhanging points moved into the plane z = BED_Z.
    """
    pts = _as_cloud(cloud)
    out = pts.copy()
    x, y, z = pts[:, 0], pts[:, 1], pts[:, 2]
    out_x = np.abs(x) >= BED_X
    out_y = np.abs(y) >= BED_Y
    hang = (z < BED_Z) & (out_x | out_y)
    if not hang.any():
        return out

    p = pts[hang]
    half = np.array([BED_X, BED_Y])
    c = np.clip(p[:, :2], -half, half)
    off = p[:, :2] - c  # outward horizontal offset from the rectangle, zero on a face
    off_norm = np.linalg.norm(off, axis=1)
    # On a face (zero offset) the outward direction is that face's normal.
    face = np.sign(p[:, :2]) * np.stack([out_x[hang], out_y[hang]], axis=1)
    direction = np.where(off_norm[:, None] > 0.0, off, face)
    u = direction / np.linalg.norm(direction, axis=1, keepdims=True)
    dist = np.hypot(off_norm, BED_Z - p[:, 2])
    out[hang, :2] = c + dist[:, None] * u
    out[hang, 2] = BED_Z
    return out


def voxel_downsample(
    cloud: np.ndarray,
    voxel: float = 0.05,
    origin: np.ndarray | None = None,
    dims: int | None = None,
) -> np.ndarray:
    """Indices of one real point per occupied voxel: the point nearest the voxel's centroid.

    A centroid voxel-grid filter that returns indices instead of averaged points, so the same
    indices pick corresponding vertices out of the initial and the final cloud (a training
    target needs that correspondence; centroids of the final cloud would not correspond).

    Args:
        cloud: (N, D) points.
        voxel: voxel edge length in metres.
        origin: (dims,) grid origin; None aligns the grid to the frame origin (voxel faces at
            integer multiples of `voxel`), so a given position maps to the same voxel in
            every cloud.
        dims: voxelise on the first `dims` coordinates (2: x, y; 3: x, y, z); None: all.

    Returns:
        (M,) int64 indices into `cloud`, one per occupied voxel, ordered by voxel key
        (lexicographic in the integer voxel coordinates). Ties in distance go to the lowest
        index, so the result is deterministic.
    """
    pts = _as_cloud(cloud, dims=None)
    dims = pts.shape[1] if dims is None else dims
    if not 1 <= dims <= pts.shape[1]:
        raise ValueError(f"dims must be in [1, {pts.shape[1]}], got {dims}")
    if not (np.isfinite(voxel) and voxel > 0):
        raise ValueError(f"voxel must be a positive finite size, got {voxel}")
    p = pts[:, :dims]
    org = np.zeros(dims) if origin is None else np.asarray(origin, dtype=np.float64)
    if org.shape != (dims,) or not np.isfinite(org).all():
        raise ValueError(f"origin must be a finite ({dims},) array, got {org.shape}")

    inverse, counts = _voxel_index(p, org, voxel)
    centroids = (
        np.stack(
            [np.bincount(inverse, weights=p[:, d], minlength=counts.size) for d in range(dims)],
            axis=1,
        )
        / counts[:, None]
    )
    d2 = np.sum((p - centroids[inverse]) ** 2, axis=1)
    order = np.lexsort((np.arange(p.shape[0]), d2, inverse))  # by voxel, distance, index
    starts = np.concatenate(([0], np.cumsum(counts)[:-1]))
    return order[starts].astype(np.int64)


def _voxel_index(p: np.ndarray, org: np.ndarray, voxel: float) -> tuple[np.ndarray, np.ndarray]:
    """(voxel number of each point, points per voxel), voxels numbered in key order."""
    keys = np.floor((p - org) / voxel + _KEY_NUDGE).astype(np.int64)
    keys -= keys.min(axis=0)
    # One scalar key per voxel; row-major so sorting it sorts the voxel coordinates lexically.
    flat = np.ravel_multi_index(keys.T, tuple(keys.max(axis=0) + 1))
    _, inverse, counts = np.unique(flat, return_inverse=True, return_counts=True)
    return inverse.astype(np.int64), counts


def voxel_groups(cloud: np.ndarray, voxel: float = 0.05, dims: int | None = None):
    """(voxel number of each point (N,), number of occupied voxels): the points' voxels on a
    grid aligned to the frame origin, numbered in the order ``voxel_downsample`` returns."""
    pts = _as_cloud(cloud, dims=None)
    dims = pts.shape[1] if dims is None else dims
    if not (np.isfinite(voxel) and voxel > 0):
        raise ValueError(f"voxel must be a positive finite size, got {voxel}")
    inverse, counts = _voxel_index(pts[:, :dims], np.zeros(dims), voxel)
    return inverse, len(counts)


#: How a voxel becomes a node: ``"nearest"``, the real point nearest the voxel's centroid (the
#: reference's, for mesh vertices: few points per voxel), or ``"centroid"``, the mean of the
#: voxel's points (for a dense surface: ~10 points per voxel, so a node sits at the middle of
#: the cloth in its voxel whatever the mesh's orientation, and the final node is the mean of
#: the same points, so initial and final still correspond).
NODES = ("nearest", "centroid")


@dataclass(frozen=True)
class ProcessedCloud:
    """A downsampled blanket cloud, ready to become graph nodes.

    Attributes:
        indices: (M,) int64 indices of the kept points in the raw clouds (``"nearest"``
            nodes), or None.
        initial: (M, D) node positions; D = 2 (x, y) in mode "2d", 3 in mode "3d".
        final: (M, D) the same nodes in the final cloud, or None at run time.
        groups: (N,) the node each raw point belongs to (``"centroid"`` nodes), or None.
        mode: "2d" or "3d", as processed.
    """

    indices: np.ndarray | None
    initial: np.ndarray
    final: np.ndarray | None = None
    groups: np.ndarray | None = None
    mode: str = "2d"

    @property
    def displacement(self) -> np.ndarray | None:
        """(M, D) final - initial, the dynamics model's target; None without a final cloud."""
        return None if self.final is None else self.final - self.initial

    def read(self, cloud: np.ndarray) -> np.ndarray:
        """(M, D) the nodes of another state of the same raw points (unfolded as processed)."""
        pts = unfold_overhang(cloud) if self.mode == "2d" else _as_cloud(cloud)
        return _nodes(pts, self.indices, self.groups, len(self.initial))[:, : self.initial.shape[1]]


def _nodes(pts: np.ndarray, indices, groups, m: int) -> np.ndarray:
    if indices is not None:
        return pts[indices]
    sums = np.stack([np.bincount(groups, weights=pts[:, d], minlength=m) for d in range(3)], 1)
    return sums / np.bincount(groups, minlength=m)[:, None]


def process_cloud(
    initial: np.ndarray,
    final: np.ndarray | None = None,
    *,
    voxel: float = 0.05,
    mode: Mode = "2d",
    nodes: str = "nearest",
) -> ProcessedCloud:
    """Turn raw (N, 3) blanket clouds into corresponding downsampled node positions.

    Mode "2d" (the paper's main model): unfold the overhang of both clouds, voxelise the
    unfolded initial cloud in 3D, and keep x, y (D = 2). Mode "3d": no unfolding (z keeps
    the hanging geometry), a 3D voxel grid, and x, y, z kept (D = 3). ``nodes`` (``NODES``):
    a voxel's node is its point nearest the centroid, or the mean of its points. The voxels
    are chosen on the initial cloud and read off the final cloud by point, so `final` must be
    the same points in the same order.
    """
    if nodes not in NODES:
        raise ValueError(f"nodes must be one of {NODES}, got {nodes!r}")
    _check_mode(mode)
    init = _as_cloud(initial, "initial")
    fin = None if final is None else _as_cloud(final, "final")
    if fin is not None and fin.shape != init.shape:
        raise ValueError(
            f"final must have the same vertices as initial: {fin.shape} vs {init.shape}"
        )
    if mode == "2d":
        # As the paper (and the reference's 3D voxel filter): voxelise the unfolded cloud in
        # 3D, then project. Layers of a fold stay separate nodes; a 2D grid would merge them
        # and lose ~10% of the nodes and a third of the edges.
        init = unfold_overhang(init)
        fin = None if fin is None else unfold_overhang(fin)
    d = 2 if mode == "2d" else 3
    if nodes == "nearest":
        idx, groups, m = voxel_downsample(init, voxel, dims=3), None, None
    else:
        idx, (groups, m) = None, voxel_groups(init, voxel, dims=3)
    m = len(idx) if m is None else m
    return ProcessedCloud(
        indices=idx,
        initial=_nodes(init, idx, groups, m)[:, :d],
        final=None if fin is None else _nodes(fin, idx, groups, m)[:, :d],
        groups=groups,
        mode=mode,
    )


def process_observation(
    cloud: np.ndarray, voxel: float = 0.05, mode: Mode = "2d", nodes: str = "nearest"
) -> ProcessedCloud:
    """Process a run-time observation (no final cloud): `process_cloud(cloud, None, ...)`."""
    return process_cloud(cloud, None, voxel=voxel, mode=mode, nodes=nodes)
