"""Data collection, shards, the merge step and the graph dataset."""

from __future__ import annotations

import json

import numpy as np
import pytest

from robe.data.collect import CollectParams, ShardError, collect_shard, load_shard, shard_seed
from robe.data.dataset import ClothGraphDataset, GraphSettings, SplitSettings, merge, split_indices


def test_shard_seeds_depend_on_base_distribution_and_shard_only():
    a = shard_seed(0, "training", 3).generate_state(4)
    np.testing.assert_array_equal(a, shard_seed(0, "training", 3).generate_state(4))
    for other in (
        shard_seed(1, "training", 3),
        shard_seed(0, "combo", 3),
        shard_seed(0, "training", 4),
    ):
        assert not np.array_equal(a, other.generate_state(4))


def test_split_is_deterministic_disjoint_and_complete():
    parts = split_indices(103, SplitSettings(seed=5, val_fraction=0.1, test_fraction=0.2))
    again = split_indices(103, SplitSettings(seed=5, val_fraction=0.1, test_fraction=0.2))
    for k in parts:
        np.testing.assert_array_equal(parts[k], again[k])
    joined = np.concatenate(list(parts.values()))
    assert sorted(joined.tolist()) == list(range(103))
    assert (len(parts["val"]), len(parts["test"])) == (10, 21)
    with pytest.raises(ValueError, match="nothing to train"):
        split_indices(2, SplitSettings(val_fraction=0.5, test_fraction=0.5))


def test_corrupted_shard_is_reported_by_name(tmp_path):
    bad = tmp_path / "shard-7.npz"
    bad.write_bytes(b"PK\x03\x04 not really a zip file")
    with pytest.raises(ShardError, match=r"shard-7\.npz"):
        load_shard(bad)


@pytest.fixture(scope="module")
def collected(tmp_path_factory):
    root = tmp_path_factory.mktemp("data")
    params = CollectParams("training", shard=0, samples=3, base_seed=11, actions_per_scene=2)
    meta = collect_shard(params, root / "shard-0.npz", root / "shard-0.json")
    return root, params, meta


@pytest.mark.slow
def test_collection_is_reproducible_and_complete(collected, tmp_path):
    root, params, meta = collected
    first = load_shard(root / "shard-0.npz")
    assert meta["samples"] == 3
    assert first["cloth_initial"].dtype == np.float32
    assert first["cloth_initial"].shape == first["cloth_final"].shape
    # Two actions share the first settled scene (exact re-use), the third gets a new one.
    np.testing.assert_array_equal(first["cloth_initial"][0], first["cloth_initial"][1])
    assert first["scene_seed"][0] == first["scene_seed"][1] != first["scene_seed"][2]
    assert not np.array_equal(first["cloth_final"][0], first["cloth_final"][1])
    collect_shard(params, tmp_path / "again.npz", tmp_path / "again.json")
    again = load_shard(tmp_path / "again.npz")
    for key in first:
        np.testing.assert_array_equal(first[key], again[key])
    assert not list(root.glob(".*tmp"))  # nothing half-written left behind


@pytest.mark.slow
def test_merge_and_dataset_give_pyg_graphs(collected):
    root, _, _ = collected
    manifest = merge(
        [root / "shard-0.npz"],
        [root / "shard-0.json"],
        root / "manifest.json",
        split=SplitSettings(val_fraction=0.34),
    )
    assert manifest["samples"] == 3
    on_disk = json.loads((root / "manifest.json").read_text())
    assert on_disk["mesh"] == {"nx": 28, "ny": 38, "width": 1.25, "length": 1.7, "spacing": 0.02}
    train = ClothGraphDataset(root / "manifest.json", "train")
    val = ClothGraphDataset(root / "manifest.json", "val", GraphSettings(mode="3d"))
    vertices = ClothGraphDataset(
        root / "manifest.json", "train", GraphSettings(observation="vertices")
    )
    assert (len(train), len(val), len(vertices)) == (2, 1, 2)
    g = train[0]
    assert g.x.shape[1] == 6
    assert g.pos.shape == g.y.shape
    assert g.edge_attr.shape == (g.num_edges, 3)
    assert 500 < g.num_nodes < 1500
    assert val[0].x.shape[1] == 7
    # The same sample seen as surface points or as mesh vertices: about as many 5 cm nodes,
    # but the surface's nodes sit where the cloth is, not where the mesh's vertices happen to.
    assert abs(vertices[0].num_nodes - g.num_nodes) < 0.25 * g.num_nodes


@pytest.mark.slow
def test_tampered_shard_fails_merge_by_name(collected, tmp_path):
    root, _, _ = collected
    tampered = tmp_path / "shard-0.npz"
    tampered.write_bytes((root / "shard-0.npz").read_bytes()[:-10])
    with pytest.raises(ShardError, match=r"shard-0\.npz"):
        merge(
            [tampered],
            [root / "shard-0.json"],
            tmp_path / "m.json",
            split=SplitSettings(),
        )


@pytest.mark.slow
def test_near_rule_pulls_lie_near_the_rules_action_on_the_random_shards_scenes(collected, tmp_path):
    from dataclasses import replace

    from robe.baselines.geometric import geometric_action
    from robe.geometry.bed import ACTION_HIGH, ACTION_LOW, unscale_action
    from robe.geometry.body import TARGETS
    from robe.planning.cmaes import rule_action
    from robe.sim.distributions import make_scene

    root, params, _ = collected

    def rule(pose, cloud, target):
        return geometric_action(pose, cloud, target).action

    near = replace(params, near_rule=1.0, near_sigma=0.02)
    with pytest.raises(ValueError, match="needs the geometric rule"):
        collect_shard(near, tmp_path / "near.npz", tmp_path / "near.json")
    meta = collect_shard(near, tmp_path / "near.npz", tmp_path / "near.json", rule=rule)
    assert meta["near_rule_pulls"] == 3
    assert meta["params"]["near_rule"] == 1.0
    drawn, uniform = load_shard(tmp_path / "near.npz"), load_shard(root / "shard-0.npz")
    # The same settled scenes as the random shard of that number, other actions.
    np.testing.assert_array_equal(drawn["scene_seed"], uniform["scene_seed"])
    np.testing.assert_array_equal(drawn["cloth_initial"], uniform["cloth_initial"])
    assert not np.allclose(drawn["action"], uniform["action"])
    with make_scene("training", int(drawn["scene_seed"][0])) as scene:
        rules = np.array(
            [
                unscale_action(rule_action(scene.surface, scene.pose, t, ACTION_LOW, ACTION_HIGH))
                for t in TARGETS
            ]
        )
    for action in drawn["action"][:2]:
        gap = np.linalg.norm(rules - unscale_action(action), axis=1).min()
        assert gap < 0.02 * 5  # within five of its standard deviations of some target's rule
    with pytest.raises(ValueError, match="near_rule"):
        collect_shard(replace(params, near_rule=1.5), tmp_path / "x.npz", tmp_path / "x.json")
