"""The blanket's surface samples and the grasp rule: mesh-independent, top layer first."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from robe.geometry.bed import GRASP_RADIUS
from robe.geometry.blanket import (
    SURFACE_SPACING,
    grasp_point,
    grid_faces,
    grid_surface,
    on_cloth,
)

NX, NY, W, L = 28, 38, 1.25, 1.70


def flat_mesh(yaw: float = 0.0, z: float = 0.6) -> np.ndarray:
    xs, ys = np.linspace(-W / 2, W / 2, NX), np.linspace(-L / 2, L / 2, NY)
    gx, gy = np.meshgrid(xs, ys)
    c, s = np.cos(yaw), np.sin(yaw)
    x, y = c * gx - s * gy, s * gx + c * gy
    return np.stack([x.ravel(), y.ravel(), np.full(x.size, z)], axis=1)


def test_samples_are_a_fine_lattice_on_the_mesh_triangles() -> None:
    samples = grid_surface(NX, NY, W, L)
    faces = {tuple(f) for f in np.sort(grid_faces(NX, NY), axis=1)}
    assert all(tuple(v) in faces for v in np.sort(samples.vertices, axis=1))
    np.testing.assert_allclose(samples.weights.sum(axis=1), 1.0)
    assert samples.weights.min() >= -1e-12
    pts = samples.points(flat_mesh())
    spacing = cKDTree(pts[:, :2]).query(pts[:, :2], k=2)[0][:, 1]
    assert spacing.max() <= SURFACE_SPACING
    # The mesh's own vertices are among the samples (the lattice includes the grid).
    assert cKDTree(pts).query(flat_mesh())[0].max() < 1e-12


def test_samples_follow_the_mesh_one_to_one() -> None:
    samples = grid_surface(NX, NY, W, L)
    rng = np.random.default_rng(0)
    initial = flat_mesh()
    final = initial + rng.normal(0, 0.05, initial.shape)
    a, b = samples.points(initial), samples.points(final)
    assert a.shape == b.shape == (len(samples), 3)
    # Each sample moves by the barycentric mix of its triangle's vertex motions.
    motion = np.einsum("kc,kcd->kd", samples.weights, (final - initial)[samples.vertices])
    np.testing.assert_allclose(b - a, motion, atol=1e-12)
    np.testing.assert_allclose(samples.points(np.stack([initial, final])), np.stack([a, b]))


@pytest.mark.parametrize("yaw", [0.0, 0.4, np.pi / 4])
def test_a_grasp_anywhere_on_a_flat_blanket_is_valid_and_beyond_its_edge_is_not(yaw) -> None:
    cloud = grid_surface(NX, NY, W, L).points(flat_mesh(yaw))
    rng = np.random.default_rng(1)
    local = rng.uniform([-W / 2, -L / 2], [W / 2, L / 2], size=(5000, 2))
    c, s = np.cos(yaw), np.sin(yaw)
    rot = np.array([[c, -s], [s, c]])
    assert on_cloth(cloud, local @ rot.T).all()
    # Points 3 cm beyond each edge (and beyond the corners) are off the cloth.
    t = rng.uniform(-0.5, 0.5, size=200)
    outside = np.concatenate(
        [
            np.stack([np.full_like(t, W / 2 + 0.03), t * L], 1),
            np.stack([np.full_like(t, -W / 2 - 0.03), t * L], 1),
            np.stack([t * W, np.full_like(t, L / 2 + 0.03)], 1),
            np.stack([t * W, np.full_like(t, -L / 2 - 0.03)], 1),
            [[W / 2 + 0.022, L / 2 + 0.022]],
        ]
    )
    assert not on_cloth(cloud, outside @ rot.T).any()


def test_the_gripper_takes_the_top_layer() -> None:
    bottom = np.array([[0.0, 0.0, 0.60], [0.005, 0.0, 0.60]])
    top = np.array([[0.015, 0.0, 0.64]])  # a fold lying on top, a little farther in 2D
    cloud = np.concatenate([bottom, top])
    assert grasp_point(cloud, [0.0, 0.0]) == 2
    assert grasp_point(cloud, [0.0, GRASP_RADIUS + 0.02]) == -1
    # Within the layer tolerance the nearest point wins.
    flat = np.array([[0.0, 0.0, 0.600], [0.02, 0.0, 0.605]])
    assert grasp_point(flat, [0.001, 0.0]) == 0


def test_bad_grids_are_refused() -> None:
    with pytest.raises(ValueError, match="at least 2 x 2"):
        grid_surface(1, 5, 1.0, 1.0)
