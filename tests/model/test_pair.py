"""One model searches, another chooses: the pair's file, its plan and its workflow job."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch
from helpers import StandInModel, World, carried_off, tiny_model

from robe.geometry.bed import BED_X
from robe.model.files import ModelFileError, model_payload, save_model
from robe.model.loading import load_model
from robe.model.pair import FORMAT, SearchChoose, save_pair
from robe.planning.cmaes import plan
from robe.planning.problem import Problem, population_objective, predict_population
from robe.planning.settings import PlanConfig

TARGET = "right_leg"


def leaning(slope: float) -> StandInModel:
    """A stand-in that carries off more of the target's nodes the farther the release x lies
    to the right (slope > 0) or to the left (slope < 0)."""
    return StandInModel(carried_off(TARGET, lambda a: 0.5 + slope * a[:, 2] / BED_X))


def test_pair_file_round_trip(tmp_path):
    searcher, chooser = tiny_model(), tiny_model(bed=True)
    path = save_pair(SearchChoose(searcher, chooser, among=5, weight=0.5), tmp_path / "m.pt")
    back = load_model(path)
    assert isinstance(back, SearchChoose)
    assert (back.among, back.weight) == (5, 0.5)
    assert back.chooser.graph.bed
    assert not back.searcher.graph.bed
    for mine, theirs in ((searcher, back.searcher), (chooser, back.chooser)):
        for key, value in mine.state_dict().items():
            torch.testing.assert_close(theirs.state_dict()[key], value)
    assert back.graph == back.searcher.graph  # the searcher's graphs are the plan's


def test_a_broken_pair_is_refused(tmp_path):
    with pytest.raises(ValueError, match="weight must lie in"):
        SearchChoose(tiny_model(), tiny_model(), weight=1.5)
    with pytest.raises(ValueError, match="at least one candidate"):
        SearchChoose(tiny_model(), tiny_model(), among=0)
    path = tmp_path / "half.pt"
    torch.save({"format": FORMAT, "searcher": model_payload(tiny_model())}, path)
    with pytest.raises(ModelFileError, match="without its chooser"):
        load_model(path)


def test_the_chooser_picks_among_the_searchs_best_and_reports_its_own_prediction():
    scene = World().scene
    args = (scene.surface, scene.pose, scene.body, TARGET)
    cfg = PlanConfig(seed=0, start="geometric", iterations=6)
    searcher, chooser = leaning(0.4), leaning(-0.4)
    alone = plan(searcher, *args, cfg, keep_search=True)
    res = plan(SearchChoose(searcher, chooser, among=4), *args, cfg, keep_search=True)
    assert alone.action[2] > 0.5 * BED_X  # the searcher leads to the right

    # The same search; the pick is the chooser's best of the searcher's 4 best and the rule's.
    np.testing.assert_array_equal(res.search.actions, alone.search.actions)
    kept = [*res.search.top(4).tolist(), 0]
    assert res.search.best in kept
    problem = Problem(*args, cfg, chooser.graph)
    actions = res.search.actions[kept]
    theirs = population_objective(
        problem, actions, predict_population(chooser, problem, actions), 0
    )
    assert res.objective == pytest.approx(theirs.max())
    assert res.action[2] < alone.action[2]  # the chooser leans the other way

    # What is reported is the chooser's prediction of the pick, not the searcher's.
    _total, _, finals, after = problem.score(
        res.action[None], chooser.displace(problem.nodes, res.action[None])
    )
    assert res.predicted_f1 == pytest.approx(problem.f1(after[0]))
    np.testing.assert_allclose(res.predicted_cloth, finals[0])


def test_with_no_weight_the_pick_is_the_searchers_and_the_report_the_choosers():
    scene = World().scene
    args = (scene.surface, scene.pose, scene.body, TARGET)
    cfg = PlanConfig(seed=0, start="geometric", iterations=4)
    searcher, chooser = leaning(0.4), leaning(-0.4)
    alone = plan(searcher, *args, cfg)
    res = plan(SearchChoose(searcher, chooser, among=4, weight=0.0), *args, cfg)
    np.testing.assert_array_equal(res.action, alone.action)
    assert res.predicted_f1 < alone.predicted_f1  # the chooser rates it lower
    # A chooser that is the searcher changes nothing.
    same = plan(SearchChoose(searcher, searcher, among=4), *args, cfg)
    np.testing.assert_array_equal(same.action, alone.action)
    assert same.predicted_f1 == pytest.approx(alone.predicted_f1)


def test_the_workflow_job_joins_two_trained_models(tmp_path, isolated_mlflow):
    from robe.workflow.combine_pair import combine_pair
    from robe.workflow.tracking import TrackingConfig, setup_store

    for name, bed in (("a", False), ("b", True)):
        (tmp_path / name).mkdir()
        save_model(tiny_model(bed=bed), tmp_path / name / "model.pt")
    out = tmp_path / "pair"
    out.mkdir()
    tracking = TrackingConfig(
        uri=f"sqlite:///{tmp_path}/mlflow.db",
        artifact_root=str(tmp_path / "artifacts"),
        experiment="robe",
    )
    setup_store(tracking, tmp_path / "experiment.json")
    metrics = combine_pair(
        "pair",
        tmp_path / "a/model.pt",
        tmp_path / "b/model.pt",
        3,
        1.0,
        tracking,
        out / "model.pt",
        out / "run.json",
        out / "metrics.json",
    )
    assert metrics == {"search_with": "a", "choose_with": "b", "among": 3, "weight": 1.0}
    assert json.loads((out / "metrics.json").read_text()) == metrics
    assert len(json.loads((out / "run.json").read_text())["run_id"]) == 32
    pair = load_model(out / "model.pt")
    assert isinstance(pair, SearchChoose)
    assert pair.chooser.graph.bed


def test_a_chooser_with_other_graph_settings_scores_on_its_own_graph():
    scene = World().scene
    args = (scene.surface, scene.pose, scene.body, TARGET)
    cfg = PlanConfig(seed=0, start="geometric", iterations=2, population=4)
    chooser = tiny_model(bed=True)  # its nodes carry the mattress's edges, the searcher's not
    res = plan(SearchChoose(tiny_model(), chooser, among=3), *args, cfg)
    problem = Problem(*args, cfg, chooser.graph)
    disp = predict_population(chooser, problem, res.action[None])
    _, _, _, after = problem.score(res.action[None], disp)
    assert res.predicted_f1 == pytest.approx(problem.f1(after[0]))
