"""The planner's objective readings and options, and the table judging them by their ceiling."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pandas as pd
import pytest
import torch
from helpers import overlay, record

from robe.baselines.geometric import geometric_action
from robe.evaluation.readings import readings_long, readings_markdown
from robe.evaluation.records import method_label
from robe.geometry.bed import unscale_action
from robe.geometry.body import body_points, head_mask, target_mask
from robe.geometry.objective import f1_batch, f_score, objective_terms_batch
from robe.geometry.pose import DEFAULT_BODY, DEFAULT_POSE
from robe.model.files import graph_settings
from robe.model.network import ClothDynamics, ModelConfig
from robe.planning.cmaes import Search, jitter_offsets, plan, start_point
from robe.planning.problem import Problem, predict_population
from robe.planning.settings import NAMED, PlanConfig, planner_settings
from robe.planning.spec import planner_name
from robe.workflow import grid
from robe.workflow.config import ConfigError, effective_config

ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]


def sheet(z: float = 0.75) -> np.ndarray:
    xs, ys = np.arange(-0.62, 0.63, 0.045), np.arange(-0.6, 1.05, 0.045)
    gx, gy = np.meshgrid(xs, ys)
    return np.stack([gx.ravel(), gy.ravel(), np.full(gx.size, z)], 1)


def test_f1_batch_is_the_tables_f_score_outcome_by_outcome():
    bp = body_points(DEFAULT_POSE, DEFAULT_BODY)
    t, h = target_mask("right_leg", bp.segments), head_mask(bp.segments)
    rng = np.random.default_rng(0)
    before = rng.random(len(t)) < 0.9
    after = rng.random((20, len(t))) < rng.random((20, 1))
    batch = f1_batch(t, before, after, h)
    for b in range(20):
        assert batch[b] == pytest.approx(f_score(t, before, after[b], h).f1, abs=1e-12)


def test_the_fscore_reading_is_100_f1_with_the_head_and_length_terms():
    bp = body_points(DEFAULT_POSE, DEFAULT_BODY)
    t, h = target_mask("left_arm", bp.segments), head_mask(bp.segments)
    before = np.ones(len(t), bool)
    before[h] = False  # the head starts bare: covering it is penalised
    after = before.copy()
    after[t] = False
    after[np.flatnonzero(h)[:3]] = True
    actions = np.array([[0.0, 0.0, 0.0, 0.5], [-0.4, -1.0, 0.4, 1.0]])  # short, too long
    terms = objective_terms_batch(
        bp.points,
        bp.segments,
        "left_arm",
        before,
        np.stack([after, after]),
        actions,
        reading="fscore",
    )
    f1 = f_score(t, before, after, h).f1
    assert terms.target[0] == pytest.approx(100 * f1)
    assert np.all(terms.nontarget == 0)
    assert terms.head[0] == pytest.approx(-200 * 3 / h.sum())
    assert terms.distance.tolist() == [0.0, -150.0]
    assert terms.total[0] == pytest.approx(terms.target[0] + terms.head[0])


def test_planner_names_round_trip_and_label_what_differs():
    for kwargs in ({}, {"start": "geometric"}, {"grasp": "cloth"}, {"risk": 1.0}):
        name = planner_name("fscore", **kwargs)
        assert planner_settings(name) == {"reading": "fscore", **NAMED, **kwargs}
    assert planner_name("paper", 1.0, "geometric", "cloth") == "paper-risk1-warm-cloth"
    with pytest.raises(ValueError, match="unknown part"):
        planner_settings("fscore-hot")
    label = method_label("robe", "gnn2d", "fscore-warm", "gnn2d", "reference")
    assert label == "RoBE (F-score objective, warm start)"
    assert method_label("robe", "gnn2d", "reference", "gnn2d", "fscore-warm") == (
        "RoBE (reference objective, reference start)"
    )
    assert method_label("robe", "gnn2d", "fscore-warm", "gnn2d", "fscore-warm") == "RoBE"
    assert method_label("ceiling", "", "fscore-cloth", "gnn2d", "reference") == (
        "Ceiling (simulator, F-score objective, grasps on cloth)"
    )
    with pytest.raises(ValueError, match="start"):
        PlanConfig(start="middle")


def test_search_top_keeps_the_best_distinct_candidates():
    zs = np.array([[0, 0, 0, 0], [0.01, 0, 0, 0], [0.5, 0, 0, 0], [0.9, 0, 0, 0]], float)
    found = Search(zs, zs, np.array([3.0, 2.9, 1.0, 2.0]), 0, 1, False)
    assert found.top(3).tolist() == [0, 3, 2]  # 1 is within 0.05 of the best
    assert found.top(1).tolist() == [0]


def test_grasps_on_cloth_are_moved_to_observed_points_inside_the_space():
    cloud = sheet()
    cfg = PlanConfig(grasp="cloth")
    problem = Problem(cloud, DEFAULT_POSE, DEFAULT_BODY, "right_arm", cfg)
    z = np.array([[-1.0, -1.0, 0.0, 0.0], [0.2, 0.8, 0.1, 0.1]])  # a corner off the sheet
    actions = problem.to_metric(z)
    assert problem.grasp_valid(actions).all()
    assert np.all(np.abs(actions[:, 0]) <= 0.44)
    free = Problem(cloud, DEFAULT_POSE, DEFAULT_BODY, "right_arm", PlanConfig())
    assert not free.grasp_valid(free.to_metric(z)).all()
    np.testing.assert_array_equal(actions[:, 2:], free.to_metric(z)[:, 2:])  # releases as drawn


def test_a_warm_start_begins_at_the_geometric_action_and_never_predicts_worse():
    torch.manual_seed(0)
    model = ClothDynamics(ModelConfig(hidden=16, steps=2)).eval()
    cloud = sheet()
    cfg = PlanConfig(iterations=2, start="geometric", reading="fscore")
    problem = Problem(cloud, DEFAULT_POSE, DEFAULT_BODY, "left_leg", cfg)
    z0 = start_point(problem, cloud, DEFAULT_POSE, "left_leg", cfg)
    rule = geometric_action(DEFAULT_POSE, cloud, "left_leg").action
    np.testing.assert_allclose(problem.to_metric(z0), rule, atol=1e-9)
    np.testing.assert_allclose(z0, unscale_action(rule), atol=1e-9)
    res = plan(model, cloud, DEFAULT_POSE, DEFAULT_BODY, "left_leg", cfg, keep_search=True)
    assert res.evaluations == 1 + 2 * cfg.population
    np.testing.assert_allclose(res.search.actions[0], rule, atol=1e-9)
    assert res.objective >= res.search.values[0]  # the start itself was a candidate


def _records():
    rows = []
    for k, (seed, target) in enumerate(
        [(1, "right_arm"), (2, "left_arm"), (3, "right_arm"), (4, "left_arm")]
    ):
        common = {"distribution": "training", "scene_seed": seed, "target": target, "rollout": k}
        rows.append(record(**common, method="geometric", f1=0.5))
        rows.append(
            record(**common, method="robe", variant="m", planner="fscore", f1=0.6, predicted_f1=0.8)
        )
        rows.append(record(**common, method="ceiling", planner="fscore", f1=0.7, f1_best_seen=0.9))
    return pd.DataFrame(rows)


def test_readings_table_sets_each_row_against_geometric_on_the_same_scenes():
    long = readings_long(_records(), "m", "fscore", n_boot=200)
    assert len(long) == 1
    row = long.iloc[0]
    assert (row["planner"], row["n"]) == ("fscore", 4)
    assert row["planned"] == pytest.approx(0.6)
    assert row["bias"] == pytest.approx(0.2)
    assert row["ceiling"] == pytest.approx(0.7)
    assert row["best_seen"] == pytest.approx(0.9)
    assert row["ceiling_minus_geometric"] == pytest.approx(0.2)
    assert row["planned_minus_geometric"] == pytest.approx(0.1)
    assert np.isnan(row["headroom"])
    text = readings_markdown(long)
    assert "+0.200 [+0.200, +0.200]" in text


def test_the_ceiling_under_noise_is_set_against_the_rule_on_the_same_offsets():
    df = _records()
    ceiling = df["method"] == "ceiling"
    df.loc[ceiling, "rule_f1"] = 0.5
    df.loc[ceiling, "f1_noise10mm"] = [0.6, 0.6, 0.5, 0.5]
    df.loc[ceiling, "rule_f1_noise10mm"] = [0.5, 0.5, 0.5, 0.5]
    df.loc[ceiling, "f1_noise20mm"] = 0.4
    df.loc[ceiling, "rule_f1_noise20mm"] = 0.45
    long = readings_long(df, "m", "fscore", n_boot=200)
    row = long.iloc[0]
    assert row["rule"] == pytest.approx(0.5)
    assert row["ceiling_noise10mm"] == pytest.approx(0.55)
    assert row["ceiling_minus_rule_noise10mm"] == pytest.approx(0.05)
    assert row["ceiling_minus_rule_noise20mm"] == pytest.approx(-0.05)
    assert list(long.columns).index("ceiling_noise10mm") < list(long.columns).index(
        "ceiling_noise20mm"
    )
    text = readings_markdown(long)
    assert "10 mm" in text
    assert "20 mm" in text
    assert "-0.050 [-0.050, -0.050]" in text
    assert "noise" not in readings_markdown(readings_long(_records(), "m", "fscore", n_boot=20))


def test_the_objective_experiment_plans_ceilings_on_the_main_rows_scenes():
    config = effective_config(
        [ROOT / "config" / "config.yaml", overlay("objective.yaml")],
        ROOT / "config" / "schema.yaml",
    )
    groups = grid.eval_groups(config)
    assert [g for g in groups if g.startswith("ceiling-")] == [
        f"ceiling-{p}" for p in config["evaluate"]["ceiling"]["readings"]
    ]
    files = grid.readings_inputs(config)
    ceiling = [f for f in files if "/ceiling-" in f]
    assert all(f.split("/")[3] in config["evaluate"]["ceiling"]["distributions"] for f in ceiling)
    assert not [f for f in grid.method_outputs(config) if "/ceiling-" in f]
    assert grid.diagnostics(config) == {
        "iterations": 6,
        "population": 8,
        "noise": [],
        "noise_samples": 4,
        "candidates": 8,
    }
    assert grid.group_methods(config, "ceiling-fscore-warm") == [
        {"method": "ceiling", "variant": "", "planner": "fscore-warm"}
    ]


def test_a_margin_keeps_the_rule_unless_the_model_predicts_a_bigger_gain():
    torch.manual_seed(0)
    model = ClothDynamics(ModelConfig(hidden=16, steps=2)).eval()
    cloud = sheet()
    rule = geometric_action(DEFAULT_POSE, cloud, "left_leg").action
    free = PlanConfig(iterations=2, start="geometric", reading="fscore")
    kept = PlanConfig(iterations=2, start="geometric", reading="fscore", margin=1000.0)
    a = plan(model, cloud, DEFAULT_POSE, DEFAULT_BODY, "left_leg", free, keep_search=True)
    b = plan(model, cloud, DEFAULT_POSE, DEFAULT_BODY, "left_leg", kept, keep_search=True)
    np.testing.assert_allclose(b.action, rule, atol=1e-9)
    assert b.objective == pytest.approx(a.search.values[0])  # the rule's predicted objective
    assert b.evaluations == a.evaluations  # the search ran; its result was not trusted


@pytest.mark.parametrize(
    ("name", "value", "label"),
    [
        ("margin", 5.0, "RoBE (margin 5)"),
        ("trust", 0.1, "RoBE (trust 0.1 m)"),
        ("jitter", 0.03, "RoBE (jitter 0.03 m)"),
        ("iterations", 6, "RoBE (iterations 6)"),
    ],
)
def test_a_numbered_planner_setting_round_trips_through_its_name(name, value, label):
    planner = f"fscore-warm-{name}{value:g}"
    want = {"reading": "fscore", **NAMED, "start": "geometric", name: value}
    assert planner_settings(planner) == want
    assert planner_name("fscore", start="geometric", **{name: value}) == planner
    assert method_label("robe", "g", planner, "g", "fscore-warm") == label
    off = "base iterations" if name == "iterations" else f"no {name}"
    assert method_label("robe", "g", "fscore-warm", "g", planner) == f"RoBE ({off})"


def test_a_trust_region_searches_only_near_the_rule():
    torch.manual_seed(0)
    model = ClothDynamics(ModelConfig(hidden=16, steps=2)).eval()
    cloud = sheet()
    rule = geometric_action(DEFAULT_POSE, cloud, "left_leg").action
    cfg = PlanConfig(iterations=3, start="geometric", reading="fscore", trust=0.05)
    res = plan(model, cloud, DEFAULT_POSE, DEFAULT_BODY, "left_leg", cfg, keep_search=True)
    tried = res.search.actions
    assert len(tried) == res.evaluations > 1
    np.testing.assert_allclose(tried[0], rule, atol=1e-9)  # the rule is scored first
    assert np.abs(tried - rule).max() <= 0.05 + 1e-9  # and nothing farther is tried
    assert np.abs(res.action - rule).max() <= 0.05 + 1e-9
    with pytest.raises(ValueError, match="trust"):
        PlanConfig(trust=0.05)  # a box around the rule needs the rule's start
    with pytest.raises(ValueError, match="trust"):
        PlanConfig(start="geometric", trust=-0.1)


def test_jitter_scores_each_candidate_as_its_mean_over_the_same_offsets():
    torch.manual_seed(0)
    model = ClothDynamics(ModelConfig(hidden=16, steps=2)).eval()
    cloud = sheet()
    cfg = PlanConfig(iterations=2, start="geometric", reading="fscore", jitter=0.03)
    offsets = jitter_offsets(cfg)
    assert offsets.shape == (4, 4)
    assert not offsets[0].any()
    assert offsets[1:].any()
    np.testing.assert_array_equal(offsets, jitter_offsets(cfg))  # from the plan's seed
    assert jitter_offsets(PlanConfig()).shape == (1, 4)
    res = plan(model, cloud, DEFAULT_POSE, DEFAULT_BODY, "left_leg", cfg, keep_search=True)
    problem = Problem(cloud, DEFAULT_POSE, DEFAULT_BODY, "left_leg", cfg, graph_settings(model))
    for i in (0, len(res.search.values) - 1):
        copies = np.clip(res.search.actions[i] + offsets, problem.low, problem.high)
        own = problem.score(copies, predict_population(model, problem, copies))[0]
        assert res.search.values[i] == pytest.approx(own.mean(), rel=1e-5)
    # The plan reports the chosen action's own prediction, not the neighbourhood's mean.
    alone = problem.score(res.action[None], predict_population(model, problem, res.action[None]))
    assert res.objective == pytest.approx(float(alone[0][0]), rel=1e-5)
    with pytest.raises(ValueError, match="jitter"):
        PlanConfig(jitter=-0.01)


def test_a_planner_is_planned_as_named_whatever_the_base_settings(tmp_path):
    # A row named "reference" must not be warm-started (or kept on the cloth) by a base
    # PlanConfig that says otherwise: the name sets every field it can name.
    base = PlanConfig(start="geometric", trust=0.1, grasp="cloth", margin=5.0)
    cfg = replace(base, **planner_settings("reference"))
    assert (cfg.start, cfg.trust, cfg.grasp, cfg.margin) == ("reference", 0.0, "any", 0.0)
    assert cfg.iterations == base.iterations
    # The search's budget is set only where the name gives it.
    assert replace(base, **planner_settings("fscore-warm-iterations6")).iterations == 6
    with pytest.raises(ValueError, match="1 iteration"):
        planner_settings("fscore-warm-iterations0")
    # A ceiling's search has a budget of its own; a name may not pretend to set it.
    ceiling = tmp_path / "ceiling.yaml"
    ceiling.write_text("evaluate: {ceiling: {readings: [fscore-warm-iterations3]}}\n")
    with pytest.raises(ConfigError, match=r"evaluate\.ceiling\.readings: .*ceiling\.iterations"):
        effective_config(
            [ROOT / "config" / "config.yaml", ceiling], ROOT / "config" / "schema.yaml"
        )
    # ... so the config's plan section may not set them: they would be overridden silently.
    config = tmp_path / "warm.yaml"
    config.write_text("plan: {start: geometric}\n")
    with pytest.raises(ConfigError, match=r"plan\.start: set by the planner's name"):
        effective_config([ROOT / "config" / "config.yaml", config], ROOT / "config" / "schema.yaml")


def test_a_variant_can_be_planned_with_its_own_readings():
    config = effective_config(
        [ROOT / "config" / "config.yaml", overlay("aggregate.yaml")],
        ROOT / "config" / "schema.yaml",
    )
    config["evaluate"]["variant_readings"] = {"gnn2d_r2": ["reference", "fscore"]}
    assert [m["planner"] for m in grid.group_methods(config, "robe-gnn2d_r2")] == [
        "reference",
        "fscore",
    ]
    assert [m["planner"] for m in grid.group_methods(config, "robe-gnn2d_r1")] == ["fscore-warm"]


def test_the_other_variants_can_be_evaluated_on_fewer_distributions():
    config = effective_config(
        [ROOT / "config" / "config.yaml"],
        ROOT / "config" / "schema.yaml",
    )
    ev = config["evaluate"]
    ev["variant_distributions"] = ["combo", "training"]
    main, other = f"robe-{ev['main_variant']}", f"robe-{ev['variants'][-1]}"
    assert grid.group_distributions(config, main) == ev["distributions"]
    assert grid.group_distributions(config, "geometric") == ev["distributions"]
    assert grid.group_distributions(config, other) == ["training", "combo"]  # the grid's order
    files = grid.evaluation_outputs(config)
    assert {f.split("/")[3] for f in files if f.split("/")[2] == other} == {"training", "combo"}


def test_the_noise_experiment_runs_the_main_planners_ceiling_on_twenty_scenes_at_two_levels(
    tmp_path,
):
    config = effective_config(
        [ROOT / "config" / "config.yaml", overlay("ceiling_noise.yaml")],
        ROOT / "config" / "schema.yaml",
    )
    assert [g for g in grid.eval_groups(config) if g.startswith("ceiling-")] == [
        "ceiling-fscore-warm"
    ]
    assert grid.diagnostics(config)["noise"] == [0.01, 0.02]
    assert grid.group_rollouts(config, "ceiling-fscore-warm", "combo") == 20
    assert grid.group_rollouts(config, "geometric", "combo") == 50  # the main rows keep theirs
    same_mm = tmp_path / "same_mm.yaml"
    same_mm.write_text("evaluate: {ceiling: {noise: [0.01, 0.0104]}}\n")
    with pytest.raises(ConfigError, match="whole mm"):
        effective_config(
            [ROOT / "config" / "config.yaml", same_mm], ROOT / "config" / "schema.yaml"
        )
