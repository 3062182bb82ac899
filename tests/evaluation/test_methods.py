"""The table of evaluated methods: the names, groups and labels that the records, the grid,
the CLI and the workflow's group wildcard read from it."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from helpers import overlay

from robe.evaluation import methods
from robe.evaluation.records import METHODS, label_order, method_label
from robe.evaluation.rollouts import RUNNERS
from robe.planning import methods as planning
from robe.workflow import grid
from robe.workflow.config import effective_config

CONFIG = Path(__file__).resolve().parents[2] / "config"


def test_group_names_round_trip_and_split_at_the_first_dash():
    assert methods.group_name("robe", "gnn2d") == "robe-gnn2d"
    assert methods.group_name("geometric") == "geometric"
    m, key = methods.parse_group("ceiling-fscore-warm")
    assert (m.name, key) == ("ceiling", "fscore-warm")
    assert methods.parse_group("robe_multi-gnn2d")[0].name == "robe_multi"
    with pytest.raises(ValueError, match="unknown method 'nope'; choose one of robe, "):
        methods.parse_group("nope-x")


def test_every_name_the_records_and_the_config_accept_comes_from_the_table():
    assert tuple(m.name for m in methods.METHODS) == METHODS
    assert grid.EVAL_METHODS == (
        "robe",
        "robe_multi",
        "geometric",
        "ppo_sim",
        "ppo_model",
        "ceiling",
        "headroom",
    )
    assert methods.UPPER_BOUNDS == ("ceiling", "headroom")
    # The one-action runner hands its method's name to ``robe plan``'s entry point.
    one_action = [m.name for m in methods.METHODS if m.runner == "one_action"]
    assert set(one_action) <= set(planning.METHODS)
    assert {m.runner for m in methods.METHODS} == set(RUNNERS)


def test_the_group_wildcard_matches_every_group_of_every_overlay_and_nothing_else():
    pattern = re.compile(methods.group_pattern())
    for overlays in ([], ["ceiling_noise.yaml"], ["full.yaml"], ["full.yaml", "closed_loop.yaml"]):
        files = [overlay(n) for n in ("config.yaml", *overlays)]
        cfg = effective_config(files, CONFIG / "schema.yaml")
        for group in grid.eval_groups(cfg):
            assert pattern.fullmatch(group), group
            m, key = methods.parse_group(group)
            assert methods.group_name(m.name, key) == group
    # A ceiling's planner may carry numbered parts (any name the schema's pattern admits).
    for planner in ("fscore-warm-margin10", "fscore-warm-jitter0.03", "fscore-expected0.035"):
        assert pattern.fullmatch(f"ceiling-{planner}"), planner
    for bad in ("ppo-real", "robe", "ceiling", "geometric-x", "robe-a-b"):
        assert not pattern.fullmatch(bad), bad


def test_labels_take_the_tables_names():
    assert method_label("robe", "gnn2d", "fscore-warm", "gnn2d", "fscore-warm") == "RoBE"
    assert method_label("robe_multi", "gnn2d", "fscore-warm", "gnn2d", "fscore-warm") == (
        "RoBE multi-step"
    )
    assert method_label("ppo", "sim", "", "gnn2d", "fscore-warm") == "PPO (sim)"
    assert method_label("geometric", "", "", "gnn2d", "fscore-warm") == "Geometric"
    assert (
        method_label("ceiling", "", "fscore", "gnn2d", "fscore-warm")
        == "Ceiling (simulator, F-score objective)"
    )
    assert method_label("headroom", "gnn2d", "fscore-warm", "gnn2d", "fscore-warm") == (
        "Headroom (gnn2d, F-score objective, warm start)"
    )
    labels = ["Headroom (g, x)", "Geometric", "PPO (sim)", "RoBE", "Ceiling (simulator, x)"]
    assert label_order(labels) == [
        "RoBE",
        "PPO (sim)",
        "Geometric",
        "Ceiling (simulator, x)",
        "Headroom (g, x)",
    ]


def test_a_group_reads_what_its_method_needs():
    assert grid.evaluation_inputs("robe_multi-gnn2d") == {
        "model": "results/models/gnn2d/model.pt",
        "run": "results/models/gnn2d/run.json",
    }
    assert grid.evaluation_inputs("ppo-model")["policies"][0].startswith("results/ppo/model/")
    assert grid.evaluation_inputs("ceiling-fscore") == {}


def test_a_group_loads_each_file_once_and_gives_each_method_what_it_plans_with(monkeypatch):
    from robe.evaluation import rollouts

    loads = []
    monkeypatch.setattr(rollouts, "load_method", lambda kind, path: loads.append(path) or path)
    specs = tuple(rollouts.MethodSpec(m.name) for m in methods.METHODS)
    get = rollouts.load_group(specs, "model.pt", {"right_arm": "arm.pt"})
    got = {s.method: get(s, "right_arm") for s in specs}
    assert got == {
        "robe": "model.pt",
        "robe_multi": "model.pt",
        "geometric": None,
        "ppo": "arm.pt",
        "ceiling": None,
        "headroom": "model.pt",
    }
    assert sorted(loads) == ["arm.pt", "model.pt"]
