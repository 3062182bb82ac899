"""The merge step and split loading on small synthetic shards (no simulator)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from robe.data.collect import SHARD_KEYS, ShardError
from robe.data.dataset import (
    ClothGraphDataset,
    GraphSettings,
    Mesh,
    SplitSettings,
    load_split,
    merge,
    split_indices,
)
from robe.files import sha256, write_json, write_npz
from robe.geometry.body import N_POINTS
from robe.sim.settings import DEFAULT

NX, NY = 28, 38
WIDTH, LENGTH = 1.25, 1.70
SPLIT = SplitSettings(seed=3, val_fraction=0.2, test_fraction=0.1)


def flat_grid() -> np.ndarray:
    """(N, 3) vertices of the flat blanket: vertex j * NX + i at (x_i, y_j, 0.6)."""
    x = np.linspace(-WIDTH / 2, WIDTH / 2, NX)
    y = 0.2 + np.linspace(-LENGTH / 2, LENGTH / 2, NY)
    xx, yy = np.meshgrid(x, y)  # (NY, NX): row j, column i
    return np.stack([xx.ravel(), yy.ravel(), np.full(NX * NY, 0.6)], axis=1)


def shard_arrays(n: int, seed: int) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    grid = flat_grid()
    initial = np.broadcast_to(grid, (n, *grid.shape)).astype(np.float32)
    shift = rng.uniform(-0.1, 0.1, size=(n, 1, 3)) * np.array([1.0, 1.0, 0.0])
    final = (initial + shift).astype(np.float32)
    return {
        "cloth_initial": initial,
        "cloth_final": final,
        "pose": rng.normal(size=(n, 28)).astype(np.float32),
        "body": rng.uniform(0.1, 0.5, size=(n, 9)).astype(np.float32),
        "action": rng.uniform(-0.5, 0.5, size=(n, 4)).astype(np.float32),
        "scene_seed": (1000 * (seed + 1) + np.arange(n)).astype(np.int64),
        "retries": rng.integers(0, 3, size=n).astype(np.int32),
    }


def write_shard(folder, name: str, n: int, seed: int, distribution: str = "training", **settings):
    """(shard path, sidecar path) of a synthetic shard; ``settings`` override DEFAULT's."""
    arrays = shard_arrays(n, seed)
    assert set(arrays) == set(SHARD_KEYS)
    npz = write_npz(folder / f"{name}.npz", **arrays)
    meta = {
        "distribution": distribution,
        "samples": n,
        "sha256": sha256(npz),
        "settings": {**DEFAULT.as_dict(), **settings},
    }
    sidecar = write_json(folder / f"{name}.json", meta)
    return npz, sidecar


@pytest.fixture
def merged(tmp_path):
    """(manifest path, manifest, shard paths, per-shard arrays): 12 + 8 samples."""
    a = write_shard(tmp_path, "shard-0", 12, seed=0)
    b = write_shard(tmp_path, "shard-1", 8, seed=1)
    manifest_path = tmp_path / "manifest.json"
    manifest = merge([a[0], b[0]], [a[1], b[1]], manifest_path, split=SPLIT)
    return manifest_path, manifest, [a[0], b[0]], [shard_arrays(12, 0), shard_arrays(8, 1)]


def test_synthetic_grid_matches_the_simulator_mesh():
    assert DEFAULT.cloth_nx * DEFAULT.cloth_ny == NX * NY == 1064
    grid = flat_grid()
    np.testing.assert_allclose(grid[1] - grid[0], [WIDTH / (NX - 1), 0, 0])
    np.testing.assert_allclose(grid[NX] - grid[0], [0, LENGTH / (NY - 1), 0])


# --------------------------------------------------------------------------- merge


def test_merge_writes_the_manifest(merged):
    path, manifest, shards, _ = merged
    on_disk = json.loads(path.read_text())
    assert on_disk == manifest
    assert [s["file"] for s in manifest["shards"]] == ["shard-0.npz", "shard-1.npz"]
    assert [s["samples"] for s in manifest["shards"]] == [12, 8]
    assert [s["sha256"] for s in manifest["shards"]] == [sha256(p) for p in shards]
    assert {s["distribution"] for s in manifest["shards"]} == {"training"}
    assert manifest["samples"] == 20
    split = manifest["split"]
    assert (split["seed"], split["val_fraction"], split["test_fraction"]) == (3, 0.2, 0.1)
    expected = split_indices(20, SPLIT)
    assert split["counts"] == {k: len(v) for k, v in expected.items()}
    assert split["counts"] == {"val": 4, "test": 2, "train": 14}
    assert manifest["mesh"] == {
        "nx": NX,
        "ny": NY,
        "width": WIDTH,
        "length": LENGTH,
        "spacing": DEFAULT.surface_spacing,
    }


def test_merge_is_deterministic(merged, tmp_path):
    path, _, shards, _ = merged
    again = tmp_path / "again.json"
    merge(shards, [p.with_suffix(".json") for p in shards], again, split=SPLIT)
    assert again.read_bytes() == path.read_bytes()


def test_merge_rejects_a_shard_that_does_not_match_its_sidecar(tmp_path):
    a = write_shard(tmp_path, "shard-0", 4, seed=0)
    b = write_shard(tmp_path, "shard-1", 4, seed=1)
    write_npz(b[0], **shard_arrays(4, seed=2))  # rewritten after its sidecar
    with pytest.raises(ShardError, match=r"shard-1\.npz.*checksum"):
        merge([a[0], b[0]], [a[1], b[1]], tmp_path / "manifest.json", split=SPLIT)
    assert not (tmp_path / "manifest.json").exists()


def test_merge_rejects_shards_with_different_meshes(tmp_path):
    a = write_shard(tmp_path, "shard-0", 4, seed=0)
    b = write_shard(tmp_path, "shard-1", 4, seed=1, cloth_nx=NX + 1)
    with pytest.raises(ShardError, match="different blanket meshes"):
        merge([a[0], b[0]], [a[1], b[1]], tmp_path / "manifest.json", split=SPLIT)
    assert not (tmp_path / "manifest.json").exists()


def test_merge_needs_a_sidecar_per_shard(tmp_path):
    a = write_shard(tmp_path, "shard-0", 4, seed=0)
    with pytest.raises(ValueError, match="shorter"):  # zip(strict=True)
        merge([a[0], a[0]], [a[1]], tmp_path / "manifest.json", split=SPLIT)


# --------------------------------------------------------------------------- load_split


def test_load_split_returns_the_split_rows(merged):
    path, manifest, _, parts = merged
    joined = {k: np.concatenate([p[k] for p in parts]) for k in SHARD_KEYS}
    expected = split_indices(20, SPLIT)
    seen = []
    for split in ("train", "val", "test"):
        arrays, rows, mesh = load_split(path, split)
        np.testing.assert_array_equal(rows, expected[split])
        assert set(arrays) == set(SHARD_KEYS)
        for key in SHARD_KEYS:
            np.testing.assert_array_equal(arrays[key], joined[key][rows])
            assert arrays[key].dtype == joined[key].dtype
        assert mesh == Mesh(**manifest["mesh"])
        seen.extend(rows.tolist())
    assert sorted(seen) == list(range(20))
    arrays, rows, _ = load_split(path, "all")
    np.testing.assert_array_equal(rows, np.arange(20))
    np.testing.assert_array_equal(arrays["scene_seed"], joined["scene_seed"])


def test_load_split_is_deterministic(merged):
    path = merged[0]
    a, rows_a, mesh_a = load_split(path, "train")
    b, rows_b, mesh_b = load_split(path, "train")
    np.testing.assert_array_equal(rows_a, rows_b)
    for key in SHARD_KEYS:
        np.testing.assert_array_equal(a[key], b[key])
    assert mesh_a == mesh_b


def test_load_split_limit_takes_a_prefix(merged):
    path = merged[0]
    full, rows, _ = load_split(path, "train")
    part, prefix, _ = load_split(path, "train", limit=5)
    np.testing.assert_array_equal(prefix, rows[:5])
    for key in SHARD_KEYS:
        np.testing.assert_array_equal(part[key], full[key][:5])
    bigger, _, _ = load_split(path, "train", limit=100)
    assert len(bigger["action"]) == len(rows)


def test_load_split_rejects_an_unknown_split(merged):
    with pytest.raises(ValueError, match="validation"):
        load_split(merged[0], "validation")


def test_load_split_reports_a_shard_changed_after_the_merge(merged):
    path, _, shards, _ = merged
    write_npz(shards[1], **shard_arrays(8, seed=5))
    with pytest.raises(ShardError, match=r"shard-1\.npz.*changed"):
        load_split(path, "train")


def test_load_split_reports_a_missing_shard(merged):
    path, _, shards, _ = merged
    shards[0].unlink()
    with pytest.raises(ShardError, match=r"shard-0\.npz.*missing"):
        load_split(path, "val")


# --------------------------------------------------------------------------- graphs


def test_graph_dataset_for_both_observations(merged):
    path = merged[0]
    surface = ClothGraphDataset(path, "train", GraphSettings(observation="surface"), limit=3)
    vertices = ClothGraphDataset(path, "train", GraphSettings(observation="vertices"), limit=3)
    assert len(surface) == len(vertices) == 3
    np.testing.assert_array_equal(surface.rows, vertices.rows)
    for key in SHARD_KEYS:
        np.testing.assert_array_equal(surface.raw[key], vertices.raw[key])
    for i in range(3):
        gs, gv = surface[i], vertices[i]
        for g in (gs, gv):
            assert g.num_nodes > 0
            assert g.x.shape == (g.num_nodes, 6)  # [x, y] + action (4) in 2D
            assert g.y.shape == (g.num_nodes, 2)
            # A rigid shift of the flat blanket: every node moves by the same xy offset.
            shift = surface.raw["cloth_final"][i, 0, :2] - surface.raw["cloth_initial"][i, 0, :2]
            np.testing.assert_allclose(
                g.y.numpy(), np.broadcast_to(shift, (g.num_nodes, 2)), atol=1e-5
            )
            assert g.edge_index.shape[0] == 2
            np.testing.assert_allclose(
                g.x[:, 2:].numpy(), np.broadcast_to(surface.raw["action"][i], (g.num_nodes, 4))
            )
        # Same flat blanket: the nodes cover the same area.
        lo_s, hi_s = gs.x[:, :2].min(0).values, gs.x[:, :2].max(0).values
        lo_v, hi_v = gv.x[:, :2].min(0).values, gv.x[:, :2].max(0).values
        np.testing.assert_allclose(lo_s.numpy(), lo_v.numpy(), atol=0.06)
        np.testing.assert_allclose(hi_s.numpy(), hi_v.numpy(), atol=0.06)


def test_graphs_for_the_coverage_losses_hold_their_body_points_and_scene(merged):
    path = merged[0]
    data = ClothGraphDataset(path, "train", GraphSettings(), limit=3, points=True)
    for i in range(3):
        assert data[i].points.shape == (N_POINTS, 2)
        assert int(data[i].scene) == int(data.raw["scene_seed"][i])
    assert getattr(ClothGraphDataset(path, "train", limit=1)[0], "scene", None) is None
