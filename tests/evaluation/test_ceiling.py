"""The ceiling under execution noise: shared offsets, the bed's edge, and one real scene
through the evaluation job's records and the readings table."""

from __future__ import annotations

import numpy as np
import pytest

from robe.evaluation.ceiling import execution_offsets, noise_field, noisy_f1
from robe.evaluation.readings import readings_long, readings_markdown
from robe.evaluation.records import load_records
from robe.evaluation.rollouts import EvalParams, MethodSpec, evaluate_shard, write_records
from robe.evaluation.scenes import load_settled, settle_shard
from robe.geometry.outcome import Scorer
from robe.planning.settings import PlanConfig
from robe.sim.distributions import make_scene


def test_noise_levels_share_their_draws_and_name_their_columns_in_mm():
    small, large = execution_offsets(7, 0.01, 3), execution_offsets(7, 0.02, 3)
    assert small.shape == (3, 4)
    np.testing.assert_allclose(large, 2 * small)  # nested: one draw, scaled per level
    assert not np.allclose(execution_offsets(8, 0.01, 3), small)  # each scene its own
    assert noise_field(0.01) == "noise10mm"
    assert noise_field(0.015) == "noise15mm"


@pytest.mark.slow
def test_a_ceiling_executed_with_noise_is_recorded_beside_the_rule(tmp_path):
    """Through the evaluation job's path: the shard's rollouts, the record file, the table."""
    scenes = tmp_path / "scenes.npz"
    settle_shard("training", 0, 1, scenes, scenes.with_suffix(".json"), base_seed=0)
    params = EvalParams(
        group="ceiling-fscore-warm",
        methods=(MethodSpec("ceiling", "", "fscore-warm"), MethodSpec("geometric")),
        distribution="training",
        shard=0,
        rollouts=1,
        diagnostics={"iterations": 1, "population": 2, "noise": [0.01, 0.03], "noise_samples": 2},
    )
    out = write_records(evaluate_shard(params, scenes=str(scenes)), tmp_path / "r.parquet")
    df = load_records(out)
    ceiling, geometric = (df[df["method"] == m].iloc[0] for m in ("ceiling", "geometric"))
    assert ceiling["status"] == "ok"
    assert ceiling["simulated"] == 1 + 2  # the warm start, then one population
    assert ceiling["rule_f1"] == geometric["f1"]  # the rule's action as its own row executes it
    for level in ("noise10mm", "noise30mm"):
        assert 0.0 <= ceiling[f"f1_{level}"] <= 1.0
        assert 0.0 <= ceiling[f"rule_f1_{level}"] <= 1.0
    long = readings_long(df, "gnn2d", "fscore-warm", n_boot=20)
    assert long.iloc[0]["ceiling_noise30mm"] == ceiling["f1_noise30mm"]
    assert "30 mm" in readings_markdown(long)


@pytest.mark.slow
def test_an_action_pushed_beyond_the_bed_is_executed_at_its_edge(tmp_path):
    scenes = tmp_path / "scenes.npz"
    settle_shard("training", 0, 1, scenes, scenes.with_suffix(".json"), base_seed=0)
    seeds, cloths = load_settled(scenes, "training", 0, 0, 1)
    low, high = PlanConfig().space()
    with make_scene("training", int(seeds[0]), cloth=cloths[0]) as scene:
        scorer = Scorer(scene.surface, scene.pose, scene.body, "left_leg", reading="reference")
        edge = np.array([high[0], 0.0, high[0], 0.5])
        f1 = noisy_f1(scene, scorer, edge, np.full((1, 4), 0.05), low, high)
    assert 0.0 <= f1 <= 1.0  # clipped to the edge, not refused as off the bed
