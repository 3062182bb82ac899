"""On-policy data aggregation: a round's shard, its seeds, and a round's merged dataset."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest
from helpers import TRAINED, overlay

from robe.data.aggregate import RoundParams, collect_round_shard, round_seeds
from robe.data.collect import SHARD_KEYS, CollectParams, collect_shard, load_shard
from robe.data.dataset import SplitSettings, load_split, merge
from robe.evaluation.scenes import rollout_plan
from robe.workflow import grid
from robe.workflow.aggregate import round_planner
from robe.workflow.config import cross_key_problems, effective_config

ROOT = Path(__file__).resolve().parents[2]


def test_round_seeds_are_a_stream_of_their_own():
    a = round_seeds(0, 1, 0, 20)
    assert a == round_seeds(0, 1, 0, 20)
    assert a[:5] == round_seeds(0, 1, 0, 5)
    assert set(a).isdisjoint(round_seeds(0, 2, 0, 20))
    assert set(a).isdisjoint(round_seeds(0, 1, 1, 20))
    evaluation = {s for d in ("training", "combo") for s, _ in rollout_plan(0, d, 0, 20)}
    assert set(a).isdisjoint(evaluation)


def test_rounds_train_on_the_random_data_and_every_round_so_far():
    config = effective_config(
        [overlay("config.yaml"), overlay("aggregate.yaml")],
        ROOT / "config" / "schema.yaml",
    )
    assert grid.round_variants(config) == ["gnn2d_r1", "gnn2d_r2"]
    assert grid.control_variant(config) == ["gnn2d_random"]
    assert grid.previous_model(config, "gnn2d_r1") == "gnn2d"
    assert grid.previous_model(config, "gnn2d_r2") == "gnn2d_r1"
    r2 = grid.round_shards(config, "gnn2d_r2", "npz")
    assert r2[:30] == grid.shard_files(config, "training", "npz")
    assert r2[30:] == [
        f"results/data/rounds/gnn2d_r{r}/shard-{k}.npz" for r in (1, 2) for k in range(4)
    ]
    control = grid.round_shards(config, "gnn2d_random", "npz")
    assert control[30:] == [f"results/data/training/shard-{k}.npz" for k in range(30, 38)]
    # The same settings as the base, on all of their data.
    base = config["models"]["gnn2d"]
    for v in ("gnn2d_r1", "gnn2d_r2"):
        assert config["models"][v] == {**base, "train_samples": None}
    assert config["models"]["gnn2d_random"] == {**base, "train_samples": None, "extra_shards": 8}
    assert grid.extra_variants(config) == ["gnn2d_random"]
    for v in ("gnn2d_r1", "gnn2d_r2", "gnn2d_random"):
        assert grid.training_manifest(config, v) == f"results/data/rounds/{v}/manifest.json"
    assert grid.training_manifest(config, "gnn2d") == "results/data/training/manifest.json"


def test_a_variant_can_train_on_a_rounds_dataset_with_its_own_settings():
    files = ["config.yaml", "aggregate.yaml", "aggregate_small.yaml", "datasize_small.yaml"]
    config = effective_config([overlay(f) for f in files], ROOT / "config" / "schema.yaml")
    rounds = "results/data/rounds"
    assert grid.training_manifest(config, "gnn2d_r2_e60") == f"{rounds}/gnn2d_r2/manifest.json"
    assert grid.training_manifest(config, "gnn2d_n1216_e60") == (
        f"{rounds}/gnn2d_n1216_e60/manifest.json"
    )
    assert grid.training_manifest(config, "gnn2d_e60") == "results/data/training/manifest.json"
    assert config["models"]["gnn2d_r2_e60"]["epochs"] == 60
    bad = copy.deepcopy(config)
    bad["models"]["gnn2d_e60"]["data_of"] = "gnn2d"  # random data is no round's dataset
    assert any("models.gnn2d_e60.data_of" in p for p in cross_key_problems(bad))


def test_rounds_on_combo_train_on_the_bases_own_shards_and_the_rounds():
    config = effective_config(
        [overlay(f) for f in ("config.yaml", "bed.yaml", "bed_aggregate.yaml")],
        ROOT / "config" / "schema.yaml",
    )
    base = "gnn2d_combo_bed"
    rounds = grid.round_variants(config)
    assert rounds == [f"{base}_r1", f"{base}_r2"]
    own = grid.own_shards(config, {"combo": 10}, "npz")
    r2 = grid.round_shards(config, rounds[1], "npz")
    assert r2[:10] == own == [f"results/data/combo/shard-{k}.npz" for k in range(1, 11)]
    assert r2[10:] == [f"results/data/rounds/{v}/shard-{k}.npz" for v in rounds for k in range(5)]
    # A round keeps the base's model settings, not where the base's data comes from.
    spec = {k: v for k, v in config["models"][base].items() if k != "shards_of"}
    assert config["models"][rounds[0]] == {**spec, "train_samples": None}
    assert rounds[0] not in grid.extra_variants(config)
    assert config["aggregation"]["distribution"] == "combo"

    # The equal-budget control of a shards_of base: more shards of the rounds' distribution.
    config["aggregation"]["control_shards"] = 4
    config["models"].pop(f"{base}_r1")
    config["models"].pop(f"{base}_r2")
    grid.expand_rounds(config)
    control = config["models"][f"{base}_random"]
    assert control["shards_of"] == {"combo": 14}
    assert grid.round_shards(config, f"{base}_random", "npz")[10:] == [
        f"results/data/combo/shard-{k}.npz" for k in range(11, 15)
    ]
    assert config["models"][base]["shards_of"] == {"combo": 10}  # the base is untouched

    bad = copy.deepcopy(config)
    bad["models"][base]["data_of"] = f"{base}_random"
    assert any("aggregation.base" in p and "data_of" in p for p in cross_key_problems(bad))
    with pytest.raises(ValueError, match="'moon' is not one of"):
        RoundParams(round=1, shard=0, scenes=1, planner="fscore-warm", distribution="moon")


@pytest.mark.slow
def test_a_round_shard_holds_the_plan_and_its_next_best_candidates(tmp_path):
    # On combo's moved blanket, with grasps moved onto the cloth (every candidate holds it).
    params = RoundParams(
        round=1,
        shard=0,
        scenes=1,
        actions_per_scene=3,
        planner="reference-cloth",
        plan={"iterations": 2},
        distribution="combo",
    )
    out = tmp_path / "rounds" / "shard-0.npz"
    meta = collect_round_shard(
        params, round_planner(params, TRAINED), out, out.with_suffix(".json")
    )
    data = load_shard(out)
    assert set(data) == set(SHARD_KEYS)
    assert len(data["action"]) == meta["samples"] == 3
    assert len({tuple(a) for a in data["action"].tolist()}) == 3  # distinct actions
    assert set(data["scene_seed"].tolist()) == {round_seeds(0, 1, 0, 1)[0]}
    assert meta["distribution"] == meta["params"]["distribution"] == "combo"
    (plan,) = meta["planned"]
    assert plan["target"] == "right_arm"
    assert meta["planned_bias"] == pytest.approx(plan["predicted_f1"] - plan["f1"])
    np.testing.assert_array_equal(data["cloth_initial"][0], data["cloth_initial"][2])

    # A round's dataset: random shards of another folder and the round's, one split.
    random = tmp_path / "training" / "shard-0.npz"
    collect_shard(CollectParams("training", 0, 2), random, random.with_suffix(".json"))
    manifest = tmp_path / "rounds" / "manifest.json"
    merge(
        [random, out],
        [random.with_suffix(".json"), out.with_suffix(".json")],
        manifest,
        split=SplitSettings(val_fraction=0.2, test_fraction=0.2),
    )
    files = [s["file"] for s in json.loads(manifest.read_text())["shards"]]
    assert files == ["../training/shard-0.npz", "shard-0.npz"]
    arrays, rows, _ = load_split(manifest, "all")
    assert len(rows) == 5
    np.testing.assert_array_equal(arrays["action"][2:], data["action"])

    # Scored on the round: the plan (rank 0) and its next-best candidates, for its target.
    from robe.evaluation.round_bias import main as round_bias
    from robe.evaluation.round_bias import round_samples

    arrays, targets, ranks, _ = round_samples(tmp_path / "rounds")
    assert targets == ["right_arm"] * 3
    assert ranks == [0, 1, 2]
    result = round_bias(["--round", str(tmp_path / "rounds"), "--model", str(TRAINED)])
    plan = result[f"rounds/{TRAINED.parent.name}/plan"]
    assert plan["n"] == 1
    assert result[f"rounds/{TRAINED.parent.name}/next-best"]["n"] == 2
    assert 0.0 <= plan["simulated"] <= 1.0
    assert plan["bias"] == pytest.approx(plan["predicted"] - plan["simulated"], abs=2e-4)
