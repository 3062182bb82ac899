"""The evaluation shard runner and the grid of example rollouts re-simulated from its records."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from helpers import TRAINED, record

from robe.evaluation.examples import figure_examples, pick_examples
from robe.evaluation.records import load_records
from robe.evaluation.rollouts import (
    EvalParams,
    MethodSpec,
    evaluate_shard,
    rollout_plan,
    write_records,
)
from robe.evaluation.runners import one_action
from robe.geometry.body import TARGETS


def synthetic(rows: list[tuple[str, str, int, str]]) -> pd.DataFrame:
    """Records from (method, variant, scene seed, target) with every column filled."""
    return pd.DataFrame(
        [
            record(
                method=m,
                variant=v,
                planner="reference" if m == "robe" else "",
                distribution="combo",
                rollout=k,
                scene_seed=s,
                target=t,
                f1=1.0,
                f1_paper=1.0,
                tp=1,
                fn=0,
                fp=0.0,
                objective=0.0,
                f1_step1=1.0,
                action_gx=0.0,
                action_gy=0.0,
                action_rx=0.0,
                action_ry=0.0,
                planning_s=0.0,
            )
            for k, (m, v, s, t) in enumerate(rows)
        ]
    )


def test_rollout_plan_is_a_function_of_seed_distribution_and_shard():
    a = rollout_plan(0, "combo", 0, 5)
    assert a == rollout_plan(0, "combo", 0, 5)
    assert a[:3] == rollout_plan(0, "combo", 0, 3)  # more rollouts extend, never reshuffle
    assert a != rollout_plan(0, "combo", 1, 5)
    assert a != rollout_plan(0, "pose", 0, 5)
    assert a != rollout_plan(1, "combo", 0, 5)


def test_targets_are_balanced_and_the_same_in_every_distribution():
    for shard in range(3):
        plans = [rollout_plan(0, d, shard, 20) for d in ("training", "blanket", "combo")]
        targets = [[t for _, t in p] for p in plans]
        assert targets[0] == targets[1] == targets[2] == [*TARGETS, *TARGETS]


def test_pick_examples_takes_scenes_every_row_shares_one_per_target_first():
    rows = []
    for method, variant in (("robe", "gnn2d"), ("geometric", ""), ("robe", "gnn3d")):
        rows += [
            (method, variant, 1, "left_arm"),
            (method, variant, 2, "left_arm"),
            (method, variant, 3, "upper_body"),
        ]
    rows += [("robe", "gnn2d", 4, "entire_body"), ("geometric", "", 5, "entire_body")]
    labels, scenes = pick_examples(synthetic(rows), "gnn2d", columns=3, main_planner="reference")
    assert labels == ["RoBE", "Geometric"]  # other RoBE variants are not drawn
    # scene 4 and 5 are not shared by both rows; distinct targets first, then in order
    assert scenes == [(1, "left_arm"), (3, "upper_body"), (2, "left_arm")]


def test_pick_examples_without_records_of_the_distribution_is_an_error():
    df = synthetic([("geometric", "", 1, "left_arm")])
    with pytest.raises(ValueError, match="no records of distribution 'pose'"):
        pick_examples(df, "gnn2d", distribution="pose", main_planner="reference")


@pytest.mark.slow
def test_methods_of_a_shard_share_scenes_row_for_row_including_failures(monkeypatch):
    """Two methods in one job see the same (scene, target) in the same order; a plan that
    raises is recorded (status, F1 0), not dropped; and a method's records do not depend on
    which others share its job (each action runs on a fork of the same settled scene)."""
    real = one_action.plan_with

    def flaky(method, *args, **kwargs):
        if method == "robe" and args[4] == TARGETS[1]:  # the second rollout's target
            raise RuntimeError("the planner failed")
        return real(method, *args, **kwargs)

    monkeypatch.setattr(one_action, "plan_with", flaky)
    both = EvalParams(
        "robe-gnn2d",
        (MethodSpec("geometric"), MethodSpec("robe", "gnn2d", "reference")),
        "training",
        0,
        2,
        plan={"iterations": 2},
    )
    records = evaluate_shard(both, model_path=str(TRAINED))
    geo = [r for r in records if r["method"] == "geometric"]
    robe = [r for r in records if r["method"] == "robe"]
    key = ["scene_seed", "target", "rollout"]
    assert [[r[k] for k in key] for r in geo] == [[r[k] for k in key] for r in robe]
    assert [r["status"] for r in robe] == ["ok", "plan_failed"]
    assert robe[1]["f1"] == 0.0
    assert np.isnan(robe[1]["action_gx"])
    assert np.isfinite(robe[0]["predicted_f1"])
    alone = evaluate_shard(EvalParams("geometric", (MethodSpec("geometric"),), "training", 0, 2))
    for a, b in zip(alone, geo, strict=True):
        assert {k: a[k] for k in ("scene_seed", "target", "f1", "action_gx")} == {
            k: b[k] for k in ("scene_seed", "target", "f1", "action_gx")
        }


@pytest.mark.slow
def test_shard_records_reproduce_when_resimulated(tmp_path):
    params = EvalParams("geometric", (MethodSpec("geometric"),), "combo", 0, 2)
    records = evaluate_shard(params)
    assert [(r["scene_seed"], r["target"]) for r in records] == rollout_plan(0, "combo", 0, 2)
    for r in records:
        assert 0.0 <= r["f1"] <= 1.0
        assert np.isnan(r["predicted_f1"])
    path = write_records(records, tmp_path / "shard-0.parquet")
    df = load_records([path])
    assert len(df) == 2
    grid = figure_examples(
        df, "gnn2d", tmp_path / "examples.png", columns=2, main_planner="reference"
    )
    assert (tmp_path / "examples.png").stat().st_size > 10_000
    assert not list(tmp_path.glob(".*tmp*"))
    assert [p.label for p in grid[0]] == ["Geometric", "Geometric"]
    # the scene is rebuilt from its seed and the recorded action replayed: same outcome
    recorded = {(r["scene_seed"], r["target"]): r["f1"] for r in records}
    for panel in grid[0]:
        key = (int(panel.record["scene_seed"]), panel.record["target"])
        assert panel.f1 == pytest.approx(recorded[key], abs=1e-9)
