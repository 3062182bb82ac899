"""The blanket as a surface: its grid mesh, points sampled densely on it, and grasp tests.

A depth camera sees the blanket's surface, not the simulator's mesh vertices, and whether a
gripper holds cloth depends on the cloth under it, not on how far the nearest vertex is. So
the simulated blanket is also described by fixed points on its triangles (barycentric
coordinates chosen once on the flat mesh, at most ``SURFACE_SPACING`` apart): the same points
read off any state of the mesh, so an initial and a final cloud correspond point by point.

Grasp rule (used by the simulator, the data collection, the planner and the evaluation): a
grasp at (x, y) is on the cloth when a surface point lies within ``GRASP_RADIUS`` of it in 2D.
On samples at most 2 cm apart every point of a flat blanket's interior passes (the farthest
interior point is ~1.1 cm from a sample) and a point 3 cm beyond its edge does not. The
gripper takes the top layer: among the points within reach, those within ``LAYER`` of the
highest, and of those the nearest in 2D.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from robe.geometry.bed import GRASP_RADIUS

#: Largest spacing (m) of the surface samples on the flat blanket.
SURFACE_SPACING = 0.02
#: Points up to this far (m) below the highest cloth point within reach count as its layer.
LAYER = 0.01


def grid_faces(nx: int, ny: int) -> np.ndarray:
    """(2 (nx - 1)(ny - 1), 3) vertex indices of the triangles of an nx x ny grid mesh whose
    vertex (i, j) (column i along x, row j along y) has index j * nx + i; each cell is split
    along its diagonal into (i, j)-(i+1, j)-(i+1, j+1) and (i, j)-(i+1, j+1)-(i, j+1)."""
    idx = np.arange(nx * ny).reshape(ny, nx)
    a, b = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel()
    c, d = idx[1:, :-1].ravel(), idx[1:, 1:].ravel()
    return np.concatenate([np.stack([a, b, d], 1), np.stack([a, d, c], 1)])


@dataclass(frozen=True)
class SurfaceSamples:
    """Fixed points on a triangle mesh: point k is ``weights[k] @ cloth[vertices[k]]``.

    vertices: (K, 3) int, the corners of the triangle holding each point;
    weights: (K, 3) float, its barycentric coordinates (rows sum to 1).
    """

    vertices: np.ndarray
    weights: np.ndarray

    def __len__(self) -> int:
        return len(self.vertices)

    def points(self, cloth: np.ndarray) -> np.ndarray:
        """(K, D) the sample points of a mesh state ``cloth`` (N, D) (or a stack (..., N, D))."""
        cloth = np.asarray(cloth)
        corners = cloth[..., self.vertices, :]  # (..., K, 3, D)
        return np.einsum("kc,...kcd->...kd", self.weights, corners)


def grid_surface(
    nx: int, ny: int, width: float, length: float, spacing: float = SURFACE_SPACING
) -> SurfaceSamples:
    """Samples on the grid mesh of ``grid_faces``: a regular lattice s times finer than the
    mesh (s = ceil(cell size / spacing)), vertices and edges included."""
    if nx < 2 or ny < 2 or not spacing > 0:
        raise ValueError(
            f"need a grid of at least 2 x 2 and a positive spacing, got {nx} x {ny}, {spacing}"
        )
    cell = max(width / (nx - 1), length / (ny - 1))
    s = max(1, math.ceil(cell / spacing - 1e-9))
    u = np.arange((nx - 1) * s + 1) / s  # lattice coordinates in units of cells
    v = np.arange((ny - 1) * s + 1) / s
    uu, vv = np.meshgrid(u, v)
    uu, vv = uu.ravel(), vv.ravel()
    i = np.minimum(np.floor(uu).astype(np.int64), nx - 2)
    j = np.minimum(np.floor(vv).astype(np.int64), ny - 2)
    fu, fv = uu - i, vv - j
    a = j * nx + i
    b, c, d = a + 1, a + nx, a + nx + 1
    lower = fu >= fv  # triangle (a, b, d), else (a, d, c)
    vertices = np.where(lower[:, None], np.stack([a, b, d], 1), np.stack([a, d, c], 1))
    weights = np.where(
        lower[:, None],
        np.stack([1 - fu, fu - fv, fv], 1),
        np.stack([1 - fv, fu, fv - fu], 1),
    )
    return SurfaceSamples(vertices.astype(np.int64), weights)


def on_cloth(cloud: np.ndarray, grasps: np.ndarray, radius: float = GRASP_RADIUS) -> np.ndarray:
    """(B,) bool: a cloud point lies strictly within ``radius`` (2D) of each grasp (B, 2).

    ``cloud`` (M, 2 or 3) is a dense observation of the cloth: surface samples of the
    simulated blanket, or a depth camera's points."""
    grasps = np.atleast_2d(np.asarray(grasps, dtype=float))[:, :2]
    if len(cloud) == 0:
        return np.zeros(len(grasps), dtype=bool)
    dist, _ = cKDTree(np.asarray(cloud, dtype=float)[:, :2]).query(grasps)
    return dist < radius


def grasp_point(cloud: np.ndarray, grasp_xy: np.ndarray, radius: float = GRASP_RADIUS) -> int:
    """Index of the cloud point (M, 3) the gripper takes at ``grasp_xy``, or -1 when there is
    no cloth within ``radius``: the nearest point (2D) of the top layer within reach."""
    cloud = np.asarray(cloud, dtype=float)
    g = np.asarray(grasp_xy, dtype=float)[:2]
    d = np.hypot(cloud[:, 0] - g[0], cloud[:, 1] - g[1])
    near = np.flatnonzero(d < radius)
    if near.size == 0:
        return -1
    top = cloud[near, 2] >= cloud[near, 2].max() - LAYER
    layer = near[top]
    return int(layer[np.argmin(d[layer])])
