"""Ensembles: member files, the calibrated interval, and planning with the members' spread."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from helpers import World, tiny_model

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
    from robe.data.cloud import process_cloud
    from robe.data.graph import build_graph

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


def test_planning_with_an_ensemble_reports_an_interval_and_risk_changes_the_score():
    scene = World().scene
    ens = Ensemble(members(), scale=1.0)
    res = plan(ens, scene.surface, scene.pose, scene.body, "right_leg", CFG)
    assert res.predicted_f1_low <= res.predicted_f1 <= res.predicted_f1_high
    assert "predicted_f1_interval" in res.to_json()
    cautious = plan(
        ens,
        scene.surface,
        scene.pose,
        scene.body,
        "right_leg",
        PlanConfig(iterations=3, population=4, risk=5.0),
    )
    assert cautious.objective <= res.objective + 1e-9  # the spread only ever costs
    single = plan(members(1)[0], scene.surface, scene.pose, scene.body, "right_leg", CFG)
    assert np.isnan(single.predicted_f1_low)
    assert "predicted_f1_interval" not in single.to_json()


def test_single_models_still_load_as_models(tmp_path):
    save_model(members(1)[0], tmp_path / "m.pt")
    assert isinstance(load_model(tmp_path / "m.pt"), ClothDynamics)
    assert ModelConfig().features == "absolute"
