"""Ensembles: member files, the calibrated interval, and planning with the members' spread."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from helpers import StandInModel, World, carried_off, tiny_model

from robe.model.ensemble import QUANTILES, Ensemble, fit_scale, save_ensemble
from robe.model.files import ModelFileError, save_model
from robe.model.loading import load_model
from robe.model.network import ClothDynamics, ModelConfig
from robe.planning.cmaes import plan
from robe.planning.settings import PlanConfig

CFG = PlanConfig(iterations=3, population=4)


def members(k: int = 3) -> list[ClothDynamics]:
    out = []
    for seed in range(k):
        model = tiny_model()
        torch.manual_seed(seed)
        for p in model.parameters():
            p.data.add_(0.05 * torch.randn_like(p))
        out.append(model)
    return out


def test_ensemble_file_round_trip(tmp_path):
    ens = Ensemble(members(), scale=1.7)
    path = save_ensemble(ens, tmp_path / "model.pt")
    back = load_model(path)
    assert isinstance(back, Ensemble)
    assert len(back) == 3
    assert back.scale == pytest.approx(1.7)
    graph = World().scene.surface
    from robe.data.graph import build_graph
    from robe.geometry.cloud import process_cloud

    g = build_graph(process_cloud(graph).initial, [0.1, 0.2, 0.0, -0.3])
    torch.testing.assert_close(back.predict(g), ens.predict(g))
    assert back.predict(g).shape[0] == 3


def test_a_member_that_is_not_ours_is_refused(tmp_path):
    bad = {"format": "robe-ensemble-v1", "scale": 1.0, "members": [{"weights": torch.zeros(3)}]}
    torch.save(bad, tmp_path / "bad.pt")
    with pytest.raises(ModelFileError, match="not a RoBE model"):
        load_model(tmp_path / "bad.pt")
    torch.save({"format": "robe-ensemble-v1", "members": []}, tmp_path / "empty.pt")
    with pytest.raises(ModelFileError, match="without members"):
        load_model(tmp_path / "empty.pt")
    with pytest.raises(ValueError, match="at least one member"):
        Ensemble([])


def test_interval_is_the_widened_quantile_range_and_the_fit_covers_the_share():
    ens = Ensemble(members(2), scale=2.0)
    values = np.array([[0.2, 0.5], [0.4, 0.5], [0.6, 0.5]])  # 3 members x 2 cases
    lo, hi = ens.interval(values)
    q_lo, q_hi = np.quantile(values, QUANTILES, axis=0)
    mean = values.mean(axis=0)
    np.testing.assert_allclose(lo, np.clip(mean - 2 * (mean - q_lo), 0, 1))
    np.testing.assert_allclose(hi, np.clip(mean + 2 * (q_hi - mean), 0, 1))
    rng = np.random.default_rng(0)
    pred = rng.normal(0.5, 0.05, size=(5, 400))
    sim = pred.mean(axis=0) + rng.normal(0, 0.1, size=400)
    scale = fit_scale(pred, sim, coverage=0.8)
    lo = pred.mean(0) - scale * (pred.mean(0) - np.quantile(pred, 0.1, axis=0))
    hi = pred.mean(0) + scale * (np.quantile(pred, 0.9, axis=0) - pred.mean(0))
    assert np.mean((sim >= lo) & (sim <= hi)) >= 0.8
    assert scale > 1  # the raw members are over-confident here


def cases(widenings, side: float = 0.08, mean: float = 0.5):
    """(members' values (3, n), simulated (n,)) with case i's simulated value exactly
    ``widenings[i]`` times its interval's half-width above the members' mean: three members at
    mean - d, mean, mean + d have their 10-90% range at mean -+ 0.8 d."""
    d = side / 0.8
    w = np.asarray(widenings, dtype=float)
    pred = np.stack([np.full(len(w), mean - d), np.full(len(w), mean), np.full(len(w), mean + d)])
    return pred, mean + w * side


def test_the_fitted_widening_is_the_exact_quantile_of_what_each_case_needs():
    pred, sim = cases([0.3, 1.234, 2.5, 3.3333, 40.0])
    scale = fit_scale(pred, sim, coverage=0.8)  # 4 of 5 cases inside: the 4th smallest
    assert scale == pytest.approx(3.3333, rel=1e-9)
    lo, hi = Ensemble(members(1), scale).interval(pred)
    assert np.mean((sim >= lo) & (sim <= hi)) == pytest.approx(0.8)
    below = Ensemble(members(1), scale * 0.999).interval(pred)
    assert np.mean((sim >= below[0]) & (sim <= below[1])) < 0.8  # the smallest that covers
    pred, sim = cases([0.1, 0.2, 0.3, 0.45, 0.5])
    assert fit_scale(pred, sim, coverage=0.6) == pytest.approx(0.3, rel=1e-9)  # under 0.5 too
    # Below the mean, the lower half-width counts.
    pred, sim = cases([-0.7, 2.0])
    assert fit_scale(pred, sim, coverage=0.5) == pytest.approx(0.7, rel=1e-9)


def test_an_extreme_widening_is_reported_and_an_impossible_one_refused(caplog):
    pred, sim = cases([25.0, 30.0, 31.0, 32.0, 33.0], side=0.008)
    with caplog.at_level("WARNING", logger="robe.model.ensemble"):
        scale = fit_scale(pred, sim, coverage=0.8)
    assert scale == pytest.approx(32.0, rel=1e-9)  # no longer a silent cap at 20
    assert "x32" in caplog.text
    # Members that agree exactly cannot be widened onto a simulated value that differs.
    pred = np.full((3, 4), 0.5)
    with pytest.raises(ValueError, match="agree exactly"):
        fit_scale(pred, np.array([0.5, 0.6, 0.7, 0.8]), coverage=0.5)


def disagreeing(target: str, slopes=(0.4, 0.4, -0.2)) -> Ensemble:
    """Stand-in members that agree at a release x of 0 and disagree more the farther it
    moves to either side: member k carries off a share 0.5 + slope_k x / BED_X of the
    target's own nodes (``helpers.carried_off``). Their mean share rises toward x = +BED_X;
    the mean minus their spread is highest at x = 0."""
    from robe.geometry.bed import BED_X

    return Ensemble(
        [
            StandInModel(carried_off(target, lambda a, s=s: 0.5 + s * a[:, 2] / BED_X))
            for s in slopes
        ]
    )


def test_risk_moves_the_plan_to_where_the_members_agree():
    from robe.geometry.bed import BED_X

    scene, target = World().scene, "right_leg"
    ens = disagreeing(target)
    args = (ens, scene.surface, scene.pose, scene.body, target)
    mean = plan(*args, PlanConfig(seed=0))
    cautious = plan(*args, PlanConfig(seed=0, risk=1.0))
    assert mean.action[2] / BED_X > 0.6  # the members' mean leads to where they disagree
    assert abs(cautious.action[2] / BED_X) < 0.3  # the spread's cost keeps it where they agree
    assert cautious.objective_std < mean.objective_std
    assert cautious.objective < mean.objective  # a lower mean O: the price of agreement
    assert cautious.score > mean.objective - 1.0 * mean.objective_std  # what it maximised


def test_an_ensemble_plan_reports_the_members_means_and_names_the_risk_adjusted_score():
    from robe.geometry.objective import f_score
    from robe.planning.problem import Problem

    scene, target = World().scene, "right_leg"
    ens = disagreeing(target)
    cfg = PlanConfig(iterations=3, population=4, risk=0.5)
    res = plan(ens, scene.surface, scene.pose, scene.body, target, cfg)
    problem = Problem(scene.surface, scene.pose, scene.body, target, cfg, ens.graph)
    members = [m.displace(problem.nodes, res.action[None]) for m in ens.members]
    scored = [problem.score(res.action[None], d) for d in members]
    totals = np.array([float(t[0][0]) for t in scored])
    f1s = np.array(
        [
            f_score(problem.target_mask, problem.before, t[3][0], problem.head_mask).f1
            for t in scored
        ]
    )
    assert totals.std() > 0  # the members disagree on this action
    assert res.objective == pytest.approx(totals.mean())
    assert res.objective_std == pytest.approx(totals.std())
    assert res.score == pytest.approx(totals.mean() - 0.5 * totals.std())
    assert res.terms["total"] == pytest.approx(res.objective)
    assert res.terms["target"] == pytest.approx(np.mean([float(t[1].target[0]) for t in scored]))
    assert res.predicted_f1 == pytest.approx(f1s.mean())
    assert res.predicted_f1_low <= res.predicted_f1 <= res.predicted_f1_high
    # The cloth is one member's prediction, the member whose F1 is nearest the mean.
    k = res.predicted_cloth_member
    assert abs(f1s[k] - f1s.mean()) == pytest.approx(np.min(np.abs(f1s - f1s.mean())))
    np.testing.assert_allclose(res.predicted_cloth, problem.nodes + members[k][0])
    out = res.to_json()
    assert out["objective"] == pytest.approx(totals.mean(), abs=1e-4)
    assert out["score"] == pytest.approx(res.score, abs=1e-4)
    assert out["predicted_f1_interval"] == [
        round(res.predicted_f1_low, 4),
        round(res.predicted_f1_high, 4),
    ]
    single = plan(ens.members[0], scene.surface, scene.pose, scene.body, target, cfg)
    assert np.isnan(single.predicted_f1_low)
    assert single.score == single.objective
    assert "predicted_f1_interval" not in single.to_json()
    assert "score" not in single.to_json()


def test_the_ranking_rates_an_ensembles_actions_by_its_members_mean_f1():
    """The ranking's predicted F1 for an ensemble is what its plan reports: the members'
    mean, each member scored on its own (not the (K, B) stack handed on as one model's)."""
    from robe.evaluation.ranking import predicted_f1
    from robe.planning.problem import Problem

    scene, target = World().scene, "right_leg"
    ens = disagreeing(target)
    cfg = PlanConfig(iterations=3, population=4)
    res = plan(ens, scene.surface, scene.pose, scene.body, target, cfg)
    problem = Problem(scene.surface, scene.pose, scene.body, target, cfg, ens.graph)
    rng = np.random.default_rng(0)
    actions = np.vstack([res.action, res.action + rng.normal(0, 0.05, size=(2, 4))])
    rated = predicted_f1(ens, problem, actions)
    each = np.array([predicted_f1(m, problem, actions) for m in ens.members])
    assert rated.shape == (3,)
    np.testing.assert_allclose(rated, each.mean(axis=0))
    assert each.std(axis=0).max() > 0  # the members disagree, so the mean is not any one's
    assert rated[0] == pytest.approx(res.predicted_f1)


def test_the_plan_command_prints_what_the_ensemble_plan_reports(tmp_path):
    from robe.planning.methods import plan_with

    scene = World().scene
    ens = Ensemble(members(), scale=1.5)
    cfg = PlanConfig(iterations=2, population=4, risk=1.0)
    got = plan_with(
        "robe", ens, scene.surface, scene.pose, scene.body, "right_arm", plan_config=cfg
    )
    res = plan(ens, scene.surface, scene.pose, scene.body, "right_arm", cfg)
    out = got.to_json()
    want = res.to_json()
    for key in ("predicted_f1_interval", "objective_std", "score", "risk", "terms"):
        assert out[key] == want[key]
    assert out["predicted_objective"] == want["objective"]
    assert out["predicted_f1"] == want["predicted_f1"]


def test_single_models_still_load_as_models(tmp_path):
    save_model(members(1)[0], tmp_path / "m.pt")
    assert isinstance(load_model(tmp_path / "m.pt"), ClothDynamics)
    assert ModelConfig().features == "absolute"
