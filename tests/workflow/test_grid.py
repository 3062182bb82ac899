"""The evaluation grid's sizes: rollouts per shard per distribution, and the rows that decide
on the first scenes of each shard."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from helpers import overlay

from robe.evaluation.rollouts import EvalParams, MethodSpec, evaluate_shard
from robe.workflow import grid
from robe.workflow.config import ConfigError, effective_config

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = ROOT / "config" / "schema.yaml"
DEFAULT = ROOT / "config" / "config.yaml"


def config(*more: Path | str, extra: dict | None = None, tmp_path: Path | None = None) -> dict:
    files = [DEFAULT, *(overlay(m) if isinstance(m, str) else m for m in more)]
    if extra is not None:
        path = tmp_path / "extra.yaml"
        path.write_text(yaml.safe_dump(extra))
        files.append(path)
    return effective_config(files, SCHEMA)


def rollouts_of(cfg: dict, group: str, distribution: str) -> dict[str, int]:
    """Planner (or method) -> rollouts one job of the group evaluates."""
    n = grid.group_rollouts(cfg, group, distribution)
    return {
        m["planner"] or m["method"]: min(n, m.get("rollouts") or n)
        for m in grid.group_methods(cfg, group)
    }


def test_the_default_sizes_each_row_by_what_it_decides():
    cfg = config()
    # the main rows: 50 paired scenes on training and combo, 30 elsewhere, one job a cell
    for dist, n in {"training": 50, "body": 30, "pose": 30, "blanket": 30, "combo": 50}.items():
        assert grid.group_shards(cfg, "geometric") == 1
        assert rollouts_of(cfg, "geometric", dist) == {"geometric": n}
        main = {"fscore-warm-iterations6": n, "reference-iterations38": 20}
        assert rollouts_of(cfg, "robe-coverage", dist) == main
        assert rollouts_of(cfg, "ppo-sim", dist) == rollouts_of(cfg, "ppo-model", dist)
        assert rollouts_of(cfg, "ppo-sim", dist) == {"ppo": 10}
    # the coverage head's trunk and the paper's cloth-only model, labelled rows
    for row in ("robe-gnn2d_bed", "robe-gnn2d"):
        assert rollouts_of(cfg, row, "combo") == {"fscore-warm-iterations6": 20}
        assert grid.group_distributions(cfg, row) == ["training", "combo"]
    assert "robe-gnn3d" not in grid.eval_groups(cfg)
    # every job's scenes come from the distribution's one settled shard
    assert grid.scene_files(cfg, "body") == ["results/scenes/body/shard-0.npz"]


def test_the_full_grid_evaluates_every_row_on_every_scene():
    cfg = config("full.yaml")
    assert cfg["data"]["shards"]["training"] == 24
    for group in ("geometric", "robe-coverage", "ppo-sim", "ppo-model"):
        assert grid.group_shards(cfg, group) == 10
        assert set(rollouts_of(cfg, group, "pose").values()) == {10}
    for other in ("robe-gnn2d_bed", "robe-gnn2d", "robe-gnn3d", "robe-gnn2d_bed_n100"):
        assert grid.group_shards(cfg, other) == 5
        assert set(rollouts_of(cfg, other, "training").values()) == {10}


def test_a_row_cap_above_the_shard_evaluates_the_whole_shard(tmp_path):
    cfg = config(extra={"evaluate": {"row_rollouts": {"ppo_sim": 80}}}, tmp_path=tmp_path)
    assert grid.group_rollouts(cfg, "ppo-sim", "training") == 50
    assert grid.group_rollouts(cfg, "ppo-sim", "body") == 30


def test_rollouts_per_shard_must_name_every_distribution_of_the_grid(tmp_path):
    # on the full grid's one number, a mapping replaces it (and merges nothing in)
    extra = {"evaluate": {"rollouts_per_shard": {"training": 10, "combo": 10}}}
    with pytest.raises(ConfigError, match=r"rollouts_per_shard: no number for .*'body'"):
        config("full.yaml", extra=extra, tmp_path=tmp_path)
    # a grid of those two distributions only is fine
    extra["evaluate"]["distributions"] = ["training", "combo"]
    extra["evaluate"]["variant_distributions"] = ["training"]
    cfg = config("full.yaml", extra=extra, tmp_path=tmp_path)
    assert grid.shard_rollouts(cfg, "combo") == 10


@pytest.mark.parametrize(
    "bad",
    [{"row_rollouts": {"ppo": 10}}, {"row_rollouts": {"readings": 0}}, {"rollouts_per_shard": 0}],
)
def test_bad_row_sizes_are_rejected(tmp_path, bad):
    with pytest.raises(ConfigError, match=r"evaluate\.r"):
        config(extra={"evaluate": bad}, tmp_path=tmp_path)


@pytest.mark.slow
def test_a_method_with_fewer_rollouts_runs_on_the_first_scenes_only():
    """Two rollouts for the job; the capped method is recorded on the first alone, and its
    record is the one it has when it runs on its own."""
    both = evaluate_shard(
        EvalParams("geometric", (MethodSpec("geometric", rollouts=1),), "training", 0, 2)
    )
    alone = evaluate_shard(EvalParams("geometric", (MethodSpec("geometric"),), "training", 0, 1))
    assert [r["rollout"] for r in both] == [0]
    keep = ("scene_seed", "target", "f1", "action_gx", "action_gy", "action_rx", "action_ry")
    assert [[r[k] for k in keep] for r in both] == [[r[k] for k in keep] for r in alone]


def test_a_variant_trains_on_fresh_shards_of_other_distributions(tmp_path):
    cfg = config("ranking.yaml")
    shards = grid.round_shards(cfg, "gnn2d_combo", "npz")
    # Numbered after combo's held-out shard: ten fresh shards, none held out or evaluated.
    assert shards == [f"results/data/combo/shard-{k}.npz" for k in range(1, 11)]
    assert grid.training_manifest(cfg, "gnn2d_combo") == (
        "results/data/rounds/gnn2d_combo/manifest.json"
    )
    assert grid.training_manifest(cfg, "gnn2d") == "results/data/training/manifest.json"
    mixed = {"models": {"mix": {"mode": "2d", "shards_of": {"training": 2, "blanket": 1}}}}
    cfg = config(extra=mixed, tmp_path=tmp_path)
    assert grid.round_shards(cfg, "mix", "json") == [
        "results/data/training/shard-10.json",
        "results/data/training/shard-11.json",
        "results/data/blanket/shard-1.json",
    ]
    near = {"models": {"x": {"shards_of": {"combo": 2}, "near_rule": 0.5, "near_sigma": 0.1}}}
    cfg = config(extra=near, tmp_path=tmp_path)
    assert grid.near_variants(cfg) == ["x"]
    assert grid.round_shards(cfg, "x", "npz") == [
        "results/data/rounds/x/combo-1.npz",
        "results/data/rounds/x/combo-2.npz",
    ]
    assert grid.near_settings(cfg, "x") == {"near_rule": 0.5, "near_sigma": 0.1}
    assert grid.ranking_outputs(config("ranking.yaml")) == [
        f"results/ranking/models/{v}/{d}.parquet"
        for v in ("gnn2d", "gnn2d_combo", "gnn2d_body", "gnn2d_cover")
        for d in ("training", "combo")
    ]


def test_a_coverage_variant_learns_from_its_trunks_data_or_shards_of_its_own(tmp_path):
    models = {
        "own": {"coverage_of": "gnn2d", "coverage_shards": 2},
        "plain": {"coverage_of": "gnn2d"},
    }
    cfg = config(extra={"models": models}, tmp_path=tmp_path)
    n = cfg["data"]["shards"]["training"]
    assert grid.coverage_shards(cfg, "own", "npz") == [
        f"results/data/training/shard-{k}.npz" for k in (n, n + 1)
    ]
    assert grid.coverage_manifest(cfg, "own") == "results/data/coverage/own/manifest.json"
    cfg["models"]["mix"] = {"coverage_of": "gnn2d", "coverage_shards": {"training": 1, "combo": 2}}
    c = cfg["data"]["shards"]["combo"]
    assert grid.coverage_shards(cfg, "mix", "npz") == [
        f"results/data/training/shard-{n}.npz",
        *(f"results/data/combo/shard-{k}.npz" for k in (c, c + 1)),
    ]
    assert grid.coverage_manifest(cfg, "plain") == "results/data/training/manifest.json"


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        ({"models": {"x": {"shards_of": {"combo": 0}}}}, "no shards"),
        ({"models": {"x": {"shards_of": {"combo": 1}, "extra_shards": 2}}}, "one dataset"),
        ({"models": {"x": {"shards_of": {"nowhere": 1}}}}, "nowhere"),
        ({"models": {"x": {"near_rule": 0.5}}}, "need shards_of"),
        ({"models": {"x": {"shards_of": {"combo": 1}, "near_rule": 2}}}, "near_rule"),
        ({"models": {"x": {"shards_of": {"combo": 1}, "near_sigma": 0.1}}}, "only with near_rule"),
        ({"ranking": {"variants": ["missing"]}}, "ranking.variants"),
        ({"models": {"x": {"search_with": "gnn2d"}}}, "need both search_with and choose_with"),
        ({"models": {"x": {"search_with": "gnn2d", "choose_with": "no"}}}, "x.choose_with: 'no'"),
        (
            {"models": {"x": {"search_with": "gnn2d", "choose_with": "gnn2d", "data_of": "y"}}},
            "trains nothing",
        ),
        ({"models": {"x": {"coverage_of": "no"}}}, "x.coverage_of: 'no' is not a trained"),
        ({"models": {"x": {"coverage_of": "gnn2d", "steps": 2}}}, "does not take steps"),
        ({"models": {"x": {"neighbours": 4}}}, "need coverage_of"),
        (
            {"evaluate": {"protocol": {"recipes": {"a": ["gnn2d"]}, "reference": "b"}}},
            "protocol.reference: 'b' is not one of its recipes",
        ),
        (
            {"evaluate": {"protocol": {"recipes": {"a": ["nowhere"]}, "reference": "a"}}},
            r"protocol.recipes.a: \['nowhere'\] are not in evaluate.variants",
        ),
        (
            {
                "evaluate": {
                    "protocol": {
                        "recipes": {"a": ["gnn2d"]},
                        "reference": "a",
                        "planners": {"a": "fscore-warm-iterations3"},
                    }
                }
            },
            r"protocol.planners.a: \['gnn2d'\] do not plan with fscore-warm-iterations3",
        ),
        ({"models": {"x": {"coverage_of": "gnn2d", "coverage_shards": {"combo": 0}}}}, "no shards"),
        (
            {"models": {"x": {"search_with": "gnn2d", "choose_with": "gnn2d", "file": "m.pt"}}},
            r"models.x: a variant is of one kind, not imported \(file\), pair \(choose_with, ",
        ),
    ],
)
def test_a_bad_dataset_or_ranking_key_is_named(tmp_path, extra, message):
    with pytest.raises(ConfigError, match=message):
        config(extra=extra, tmp_path=tmp_path)
