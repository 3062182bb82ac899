"""The ranking measurement: its figures on made-up rows, and one scene end to end."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from helpers import TRAINED

from robe.evaluation.ranking import (
    RankingError,
    RankingParams,
    figures,
    rank_variant,
    scene_figures,
    simulate_fixed,
)
from robe.evaluation.scenes import rollout_plan, settle_shard


def scene(sim, pred, kinds=None, k=0, distribution="combo") -> pd.DataFrame:
    kinds = kinds or ["rule"] + ["move"] * (len(sim) - 1)
    return pd.DataFrame(
        {"distribution": distribution, "scene": k, "kind": kinds, "sim_f1": sim, "pred_f1": pred}
    )


def test_scene_figures_count_ordered_pairs_regret_and_the_picks_bias():
    # Simulated 0.9 > 0.8 > 0.5 > 0.1; the model rates the 0.8 action highest.
    got = scene_figures(scene([0.5, 0.9, 0.8, 0.1], [0.4, 0.7, 0.95, 0.2]))
    assert got["actions"] == 4
    # Pairs >= 0.1 apart: all but (0.9, 0.8): five, of which the model orders all right.
    assert (got["right"], got["pairs"]) == (5, 5)
    # Good actions (within 0.15 of 0.9): 0.9 and 0.8, ordered wrong.
    assert (got["good_right"], got["good_pairs"]) == (0, 1)
    assert got["regret"] == pytest.approx(0.1)
    assert got["pick_bias"] == pytest.approx(0.15)
    assert got["pick_gain"] == pytest.approx(0.3)  # 0.8 over the rule's 0.5
    assert got["spearman"] == pytest.approx(0.8)


def test_an_exploded_action_is_left_out_and_a_perfect_model_has_no_regret():
    got = scene_figures(scene([0.2, np.nan, 0.6], [0.1, 0.9, 0.5]))
    assert got["actions"] == 2
    assert got["regret"] == 0
    assert got["spearman"] == pytest.approx(1)


def test_figures_pool_pairs_over_scenes_with_seeded_intervals():
    df = pd.concat(
        [scene([0.5, 0.9, 0.1], [0.4, 0.7, 0.2], k=0), scene([0.5, 0.2, 0.9], [0.6, 0.1, 0.3], k=1)]
    )
    a, b = figures(df, seed=3), figures(df, seed=3)
    pd.testing.assert_frame_equal(a, b)
    (row,) = a.itertuples()
    assert row.scenes == 2
    assert row.pairs == 6
    assert row.order == pytest.approx(5 / 6)  # scene 1 orders (0.5, 0.9) wrong
    assert row.regret == pytest.approx(0.2)  # 0 and 0.4
    assert row.regret_low <= row.regret <= row.regret_high


@pytest.mark.slow
def test_one_scene_ranked_end_to_end_from_its_own_stream(tmp_path):
    scenes = tmp_path / "scenes.npz"
    meta = settle_shard(
        "combo", 0, 1, scenes, scenes.with_suffix(".json"), base_seed=0, stream="ranking"
    )
    assert meta["scene_seeds"][0] != rollout_plan(0, "combo", 0, 1)[0][0]  # not an eval scene
    params = RankingParams(
        "combo", 1, radii=(0.1,), directions=1, random=1, candidates=2, plan={"iterations": 2}
    )
    fixed = simulate_fixed(params, scenes, tmp_path / "fixed.parquet")
    assert fixed["kind"].tolist() == ["rule", "move", "random"]
    assert fixed["sim_f1"].between(0, 1).all()
    again = simulate_fixed(params, scenes, tmp_path / "again.parquet")
    pd.testing.assert_frame_equal(fixed, again)  # the same actions, the same outcomes
    ranked = rank_variant(
        params, TRAINED, scenes, tmp_path / "fixed.parquet", tmp_path / "r.parquet"
    )
    assert ranked["kind"].tolist() == ["rule", "move", "random", "plan", "runner_up"]
    assert ranked["pred_f1"].between(0, 1).all()
    pd.testing.assert_frame_equal(ranked.iloc[:3][fixed.columns], fixed)
    other = RankingParams("training", 1)
    with pytest.raises(Exception, match="ranking"):
        rank_variant(other, TRAINED, scenes, tmp_path / "fixed.parquet", tmp_path / "x.parquet")
    fixed.assign(scene_seed=1).to_parquet(tmp_path / "foreign.parquet")
    with pytest.raises(RankingError, match="rebuild"):
        rank_variant(params, TRAINED, scenes, tmp_path / "foreign.parquet", tmp_path / "y.parquet")


def test_the_fixed_set_alone_leaves_out_what_the_search_found():
    df = scene(
        [0.5, 0.6, 0.3, 0.55], [0.5, 0.55, 0.3, 0.9], kinds=["rule", "move", "random", "plan"]
    )
    (row,) = figures(df).itertuples()
    assert row.regret == pytest.approx(0.05)  # the plan, rated 0.9, is not the best
    assert row.pick_bias == pytest.approx(0.35)
    assert row.fixed_regret == pytest.approx(0.0)  # among the rest the model picks right
    assert row.fixed_pick_bias == pytest.approx(-0.05)
