"""Point-cloud processing: overhang unfolding, voxel downsampling, processed clouds."""

from __future__ import annotations

import numpy as np
import pytest

from robe.geometry.cloud import (
    BED_X,
    BED_Y,
    BED_Z,
    ProcessedCloud,
    process_cloud,
    process_observation,
    unfold_overhang,
    voxel_downsample,
)

VOXEL = 0.05


def flat_sheet(x0: float, x1: float, y0: float, y1: float, step: float = 0.02) -> np.ndarray:
    """(N, 3) lattice lying flat in the mattress plane over [x0, x1] x [y0, y1]."""
    x, y = np.meshgrid(np.arange(x0, x1 + 1e-9, step), np.arange(y0, y1 + 1e-9, step))
    return np.stack([x.ravel(), y.ravel(), np.full(x.size, BED_Z)], axis=1)


def drape(flat: np.ndarray, margin: float = 0.0) -> np.ndarray:
    """Hang the parts of a flat sheet beyond x = +BED_X or y = +BED_Y straight down the edge.

    Cloth keeps its length: a point `h` past the edge hangs `h` below it. `margin` puts the
    hanging cloth that far out from the mattress face (a collision margin).
    """
    out = flat.copy()
    for axis, edge in ((0, BED_X), (1, BED_Y)):
        past = flat[:, axis] - edge
        hang = past > 0
        out[hang, axis] = edge + margin
        out[hang, 2] = BED_Z - past[hang] + margin
    return out


def test_flat_sheet_in_footprint_is_unchanged():
    sheet = flat_sheet(-BED_X, BED_X, -BED_Y, BED_Y)
    bumped = sheet.copy()
    bumped[:, 2] += 0.1 * np.exp(-(sheet[:, 0] ** 2) / 0.02)  # a body under the sheet
    np.testing.assert_array_equal(unfold_overhang(sheet), sheet)
    np.testing.assert_array_equal(unfold_overhang(bumped), bumped)


def test_points_above_the_plane_outside_the_footprint_are_unchanged():
    pts = np.array([[0.6, 0.0, 0.7], [0.0, 1.2, BED_Z], [-0.5, -1.2, 0.9]])
    np.testing.assert_array_equal(unfold_overhang(pts), pts)


@pytest.mark.parametrize("margin", [0.0, 0.006])
@pytest.mark.parametrize(
    ("x1", "y1"),
    [(0.7, 0.5), (0.3, 1.3)],  # over the side x = +0.44; over the foot end y = +1.05
    ids=["side", "foot"],
)
def test_draped_sheet_unfolds_to_its_flat_footprint(x1, y1, margin):
    flat = flat_sheet(-0.3, x1, -0.5, y1)
    draped = drape(flat, margin)
    assert (draped[:, 2] < BED_Z).sum() > 50
    unfolded = unfold_overhang(draped)
    err = np.linalg.norm(unfolded - flat, axis=1)
    assert err.max() < VOXEL
    if margin == 0.0:
        np.testing.assert_allclose(unfolded, flat, atol=1e-12)


def test_straight_down_at_depth_h_maps_to_edge_plus_h():
    h = np.array([0.05, 0.1, 0.2])
    pts = np.stack([np.full(3, -BED_X), np.zeros(3), BED_Z - h], axis=1)
    out = unfold_overhang(pts)
    np.testing.assert_allclose(out[:, 0], -(BED_X + h))
    np.testing.assert_allclose(out[:, 2], BED_Z)
    head = unfold_overhang(np.array([[0.1, -BED_Y - 0.01, BED_Z - 0.1]]))
    np.testing.assert_allclose(head, [[0.1, -BED_Y - np.hypot(0.01, 0.1), BED_Z]])


def test_corner_points_move_outward_keeping_distance_to_the_mattress():
    rng = np.random.default_rng(1)
    n = 200
    pts = np.stack(
        [
            BED_X + rng.uniform(0, 0.2, n),
            BED_Y + rng.uniform(0, 0.2, n),
            BED_Z - rng.uniform(0, 0.3, n),
        ],
        axis=1,
    )
    pts[:, :2] *= rng.choice([-1, 1], size=(n, 2))
    out = unfold_overhang(pts)
    corner = np.sign(pts[:, :2]) * [BED_X, BED_Y]
    np.testing.assert_allclose(out[:, 2], BED_Z)
    d_before = np.linalg.norm(pts - np.column_stack([corner, np.full(n, BED_Z)]), axis=1)
    np.testing.assert_allclose(np.linalg.norm(out[:, :2] - corner, axis=1), d_before)
    # Same horizontal direction away from the corner.
    a, b = pts[:, :2] - corner, out[:, :2] - corner
    cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    np.testing.assert_allclose(cross, 0.0, atol=1e-12)


def test_unfold_is_continuous_across_the_corner_quadrant_boundary():
    eps = 1e-7
    side = unfold_overhang(np.array([[0.5, BED_Y, 0.4]]))
    corner = unfold_overhang(np.array([[0.5, BED_Y + eps, 0.4]]))
    np.testing.assert_allclose(side, corner, atol=1e-6)


@pytest.mark.parametrize("start", [0.0, 0.005])
def test_lattice_gives_ten_by_ten_voxels(start):
    x, y = np.meshgrid(start + 0.01 * np.arange(50), start + 0.01 * np.arange(50))
    pts = np.stack([x.ravel(), y.ravel()], axis=1)
    idx = voxel_downsample(pts, VOXEL)
    assert idx.shape == (100,)
    assert idx.dtype == np.int64
    keys = np.floor(pts[idx] / VOXEL + 1e-9).astype(int)
    assert len({tuple(k) for k in keys}) == 100
    assert [tuple(k) for k in keys] == sorted(tuple(k) for k in keys)


def test_kept_point_lies_in_its_voxel_and_is_nearest_the_centroid():
    rng = np.random.default_rng(2)
    pts = rng.uniform([-0.5, -1.0, 0.5], [0.5, 1.0, 0.8], size=(1500, 3))
    for dims in (2, 3):
        idx = voxel_downsample(pts, VOXEL, dims=dims)
        keys = np.floor(pts[:, :dims] / VOXEL + 1e-9).astype(int)
        assert len(idx) == len(np.unique(keys, axis=0))
        for i in idx:
            members = np.flatnonzero((keys == keys[i]).all(axis=1))
            centroid = pts[members, :dims].mean(axis=0)
            d = np.linalg.norm(pts[members, :dims] - centroid, axis=1)
            assert i == members[np.argmin(d)]


def test_origin_shifts_the_grid():
    pts = np.array([[0.049, 0.0], [0.051, 0.0]])
    assert len(voxel_downsample(pts, VOXEL)) == 2
    assert len(voxel_downsample(pts, VOXEL, origin=np.array([0.025, 0.0]))) == 1


def test_indices_keep_correspondence_on_a_displaced_copy():
    rng = np.random.default_rng(3)
    initial = flat_sheet(-0.4, 0.4, -0.6, 0.6)
    shift = rng.normal(scale=0.03, size=initial.shape)
    shift[:, 2] = np.abs(shift[:, 2])  # lifted, never below the mattress: nothing unfolds
    final = initial + shift
    pc = process_cloud(initial, final)
    assert isinstance(pc, ProcessedCloud)
    np.testing.assert_allclose(pc.initial, initial[pc.indices, :2])
    np.testing.assert_allclose(pc.final, final[pc.indices, :2])
    np.testing.assert_allclose(pc.displacement, shift[pc.indices, :2])
    # The choice is made on the initial cloud only.
    np.testing.assert_array_equal(pc.indices, process_observation(initial).indices)


def test_process_cloud_modes():
    flat = flat_sheet(-0.3, 0.7, -0.5, 1.3)
    draped = drape(flat)
    pc2 = process_cloud(draped, draped)
    pc3 = process_cloud(draped, draped, mode="3d")
    assert pc2.initial.shape[1] == 2
    assert pc3.initial.shape[1] == 3
    # 2D unfolds: the overhang reappears beyond the edges; 3D keeps it hanging.
    assert pc2.initial[:, 0].max() > BED_X + 0.2
    assert pc2.initial[:, 1].max() > BED_Y + 0.2
    assert pc3.initial[:, 0].max() <= BED_X + 1e-12
    assert pc3.initial[:, 2].min() < BED_Z - 0.2
    np.testing.assert_allclose(pc3.initial, draped[pc3.indices])
    obs = process_observation(draped, VOXEL, "2d")
    assert obs.final is None
    assert obs.displacement is None
    np.testing.assert_array_equal(obs.indices, pc2.indices)


@pytest.mark.parametrize(
    "bad",
    [
        np.zeros((0, 3)),
        np.zeros((5, 2)),
        np.zeros(3),
        np.array([[0.0, 0.0, np.nan]]),
        np.array([[0.0, np.inf, 0.0]]),
    ],
    ids=["empty", "two-cols", "1d", "nan", "inf"],
)
def test_malformed_clouds_raise(bad):
    with pytest.raises(ValueError, match="cloud"):
        unfold_overhang(bad)
    with pytest.raises(ValueError, match="initial"):
        process_cloud(bad)


def test_bad_arguments_raise():
    pts = flat_sheet(0.0, 0.1, 0.0, 0.1)
    with pytest.raises(ValueError, match="mode"):
        process_cloud(pts, mode="2.5d")
    with pytest.raises(ValueError, match="same vertices"):
        process_cloud(pts, pts[:-1])
    with pytest.raises(ValueError, match="final"):
        process_cloud(pts, np.full_like(pts, np.nan))
    with pytest.raises(ValueError, match="voxel"):
        voxel_downsample(pts, 0.0)
    with pytest.raises(ValueError, match="dims"):
        voxel_downsample(pts, VOXEL, dims=4)
    with pytest.raises(ValueError, match="origin"):
        voxel_downsample(pts, VOXEL, origin=np.zeros(2))
    with pytest.raises(ValueError, match="cloud"):
        voxel_downsample(np.array([[np.nan, 0.0]]))
