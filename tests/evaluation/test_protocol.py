"""The comparison protocol: recipes by their seeds' mean, paired by scene."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from helpers import record

from robe.evaluation.protocol import (
    adopted,
    calibrate,
    cross_conformal,
    protocol_markdown,
    protocol_table,
    write_protocol,
)
from robe.geometry.body import TARGETS

PLANNER = "fscore-warm"


def records(gains: dict[str, float], scenes: int = 20) -> pd.DataFrame:
    """Geometric at F1 0.5 (+ noise) on training and combo; each RoBE variant ``v`` at
    geometric + gains[v] on every scene, predicting 0.1 more than it gets."""
    rng = np.random.default_rng(0)
    rows = []
    for dist in ("training", "combo"):
        for k in range(scenes):
            base = 0.5 + rng.normal(0, 0.05)
            common = {"distribution": dist, "scene_seed": k, "target": TARGETS[k % 10]}
            rows.append(record(method="geometric", f1=base, **common))
            for v, gain in gains.items():
                f1 = base + gain + rng.normal(0, 0.005)
                rows.append(
                    record(
                        method="robe",
                        variant=v,
                        planner=PLANNER,
                        f1=f1,
                        predicted_f1=f1 + 0.1,
                        **common,
                    )
                )
    return pd.DataFrame(rows)


RECIPES = {"main": ["m"], "cov": ["c0", "c1", "c2"]}


def test_a_recipe_is_its_seeds_mean_against_geometric_and_the_reference():
    df = records({"m": 0.02, "c0": 0.04, "c1": 0.06, "c2": 0.08})
    table = protocol_table(df, RECIPES, "main", "m", PLANNER, n_boot=200)
    cov = table[(table["recipe"] == "cov") & (table["distribution"] == "combo")].iloc[0]
    assert cov["seeds"] == 3
    assert cov["n"] == 20
    assert cov["vs_geometric"] == pytest.approx(0.06, abs=0.005)
    assert cov["vs_reference"] == pytest.approx(0.04, abs=0.005)
    assert cov["vs_reference_low"] > 0
    assert cov["bias"] == pytest.approx(0.1)
    each = [float(x) for x in cov["each_seed_vs_geometric"].split()]
    assert each == pytest.approx([0.04, 0.06, 0.08], abs=0.005)
    main = table[table["recipe"] == "main"]
    assert main["vs_reference"].isna().all()
    assert adopted(table, "main") == {"cov": True}


def test_a_recipe_below_geometric_anywhere_is_not_adopted(tmp_path):
    df = records({"m": 0.02, "c0": -0.01, "c1": -0.01, "c2": 0.2})
    df.loc[(df["distribution"] == "training") & (df["variant"] == "c2"), "f1"] -= 0.3
    table = write_protocol(
        df, RECIPES, "main", "m", PLANNER, tmp_path / "p.md", tmp_path / "p.csv", n_boot=200
    )
    assert adopted(table, "main") == {"cov": False}
    text = (tmp_path / "p.md").read_text()
    assert "cov: not adopted" in text
    assert text == protocol_markdown(table, "main", 200, 0)


def test_a_recipe_holding_a_seed_of_the_reference_is_not_compared_with_it():
    df = records({"m": 0.02, "m1": 0.03, "c0": 0.04})
    recipes = {"main": ["m", "m1"], "first": ["m"], "cov": ["c0"]}
    table = protocol_table(df, recipes, "main", "m", PLANNER, n_boot=200)
    assert table[table["recipe"] == "first"]["vs_reference"].isna().all()
    assert table[table["recipe"] == "first"]["vs_geometric"].notna().all()
    assert adopted(table, "main") == {"cov": True}
    assert "first: shares seeds with main, not compared" in protocol_markdown(table, "main", 200, 0)


def test_a_recipe_may_be_the_same_trainings_planned_with_another_planner():
    short = "fscore-warm-iterations6"
    df = records({"m": 0.02, "c0": 0.04, "c1": 0.06})
    again = df[df["variant"].isin(["c0", "c1"])].assign(planner=short)
    again["f1"] -= 0.01
    df = pd.concat([df, again], ignore_index=True)
    recipes = {"main": ["m"], "cov": ["c0", "c1"], "short": ["c0", "c1"]}
    table = protocol_table(df, recipes, "cov", "m", PLANNER, n_boot=200, planners={"short": short})
    row = table[(table["recipe"] == "short") & (table["distribution"] == "combo")].iloc[0]
    # its own plans, not the reference's: compared with it, paired by scene
    assert row["vs_reference"] == pytest.approx(-0.01, abs=0.003)
    assert row["vs_geometric"] == pytest.approx(0.04, abs=0.005)
    with pytest.raises(ValueError, match="planners for long, which are not recipes"):
        protocol_table(df, recipes, "cov", "m", PLANNER, planners={"long": short})


def test_a_scene_is_counted_only_where_every_seed_planned_it():
    df = records({"m": 0.0, "c0": 0.0, "c1": 0.0, "c2": 0.0})
    df = df[~((df["variant"] == "c1") & (df["scene_seed"] == 3))]
    table = protocol_table(df, RECIPES, "main", "m", PLANNER, n_boot=50)
    assert set(table.loc[table["recipe"] == "cov", "n"]) == {19}


def test_a_recipe_without_records_is_named():
    with pytest.raises(ValueError, match=r"no records for RoBE \(c2\)"):
        protocol_table(records({"m": 0.0, "c0": 0.0, "c1": 0.0}), RECIPES, "main", "m", PLANNER)


def test_the_calibration_is_fitted_on_other_shards_and_removes_the_bias():
    df = records({"m": 0.02}, scenes=40).assign(shard=lambda d: d["scene_seed"] % 2)
    df = df[df["method"] == "robe"]
    out = cross_conformal(df[df["distribution"] == "combo"])
    assert 0 <= out["calibrated_bias"] <= 0.01
    assert 0.6 <= out["interval_coverage"] <= 1.0
    assert np.isnan(cross_conformal(df[df["shard"] == 0])["interval_coverage"])


def test_a_variants_plans_calibrate_its_predicted_f1():
    df = records({"m": 0.02, "c0": 0.0}).assign(shard=lambda d: d["scene_seed"] % 2)
    cal = calibrate(df, "m", PLANNER)
    assert set(cal.held_out) == {"training", "combo"}
    assert cal.held_out["combo"]["bias"] == pytest.approx(0.0, abs=0.01)
    assert cal.shift == pytest.approx(-0.1, abs=0.01)  # the records predict 0.1 too high
    assert cal.plans == 40
    assert cal.source == "20 combo, 20 training plans"
    with pytest.raises(ValueError, match="no planned records of x"):
        calibrate(df, "x", PLANNER)
