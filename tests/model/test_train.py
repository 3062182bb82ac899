"""Training loop, seeding, checkpoint choice and evaluation metrics."""

from __future__ import annotations

import math
import random

import numpy as np
import pytest
import torch

from robe.data.dataset import normalisation_stats
from robe.data.graph import build_graph
from robe.model.network import ClothDynamics, ModelConfig
from robe.model.settings import TrainConfig
from robe.model.training import (
    SceneBatches,
    displacement_errors,
    evaluate_loss,
    resolve_device,
    seed_everything,
    train,
)

TINY = ModelConfig(hidden=16, mlp_layers=2, steps=2)


def tiny_graphs(n: int, seed: int) -> list:
    """n graphs of a jittered 5 x 5 sheet; the target carries the cloth near the grasp
    toward the release (a smooth function of position and action)."""
    rng = np.random.default_rng(seed)
    gx, gy = np.meshgrid(0.045 * np.arange(5), 0.045 * np.arange(5))
    base = np.stack([gx.ravel(), gy.ravel()], axis=1)
    out = []
    for _ in range(n):
        pos = base + rng.normal(scale=0.003, size=base.shape)
        grasp = pos[rng.integers(len(pos))]
        release = rng.uniform(-0.2, 0.4, size=2)
        w = np.exp(-((np.linalg.norm(pos - grasp, axis=1) / 0.08) ** 2))
        y = w[:, None] * (release - grasp)[None, :]
        out.append(build_graph(pos, np.concatenate([grasp, release]), target=y))
    return out


def fresh_model(train_set, seed: int = 0) -> ClothDynamics:
    seed_everything(seed)
    model = ClothDynamics(TINY)
    model.set_normalisation(normalisation_stats(train_set))
    return model


CFG = TrainConfig(epochs=40, batch_size=2, lr=3e-3, seed=3, device="cpu")


def test_train_overfits_tiny_set_deterministically():
    train_set = tiny_graphs(4, seed=0)
    records = []
    runs = []
    for _ in range(2):
        model = fresh_model(train_set)
        first = evaluate_loss(model, train_set)
        result = train(model, train_set, train_set, CFG, on_epoch=records.append)
        runs.append((first, result))
    (first, a), (_, b) = runs
    assert a.best_val_loss < first / 20
    assert len(a.history) == CFG.epochs
    assert len(records) == 2 * CFG.epochs
    assert [r["epoch"] for r in a.history] == list(range(1, CFG.epochs + 1))
    for ra, rb in zip(a.history, b.history, strict=True):
        assert ra["train_loss"] == rb["train_loss"]
        assert ra["val_loss"] == rb["val_loss"]
        assert set(ra) >= {"epoch", "train_loss", "val_loss", "seconds"}
    for k, v in a.best_state.items():
        assert torch.equal(v, b.best_state[k]), k


def test_seed_changes_order():
    train_set = tiny_graphs(4, seed=0)
    histories = []
    for seed in (3, 4):
        cfg = TrainConfig(epochs=3, batch_size=2, lr=3e-3, seed=seed, device="cpu")
        result = train(fresh_model(train_set), train_set, train_set, cfg)
        histories.append([r["train_loss"] for r in result.history])
    assert histories[0] != histories[1]


def test_order_does_not_depend_on_workers():
    train_set = tiny_graphs(4, seed=0)
    histories = []
    for workers in (0, 1):
        cfg = TrainConfig(epochs=2, batch_size=2, lr=3e-3, seed=1, device="cpu", workers=workers)
        result = train(fresh_model(train_set), train_set, train_set, cfg)
        histories.append([r["train_loss"] for r in result.history])
    assert histories[0] == histories[1]


def test_best_checkpoint_is_chosen_by_validation_loss():
    train_set, val_set = tiny_graphs(4, seed=0), tiny_graphs(3, seed=1)
    model = fresh_model(train_set)
    cfg = TrainConfig(epochs=8, batch_size=2, lr=3e-2, seed=0, device="cpu")
    result = train(model, train_set, val_set, cfg)
    val = [r["val_loss"] for r in result.history]
    assert result.best_val_loss == min(val)
    assert result.best_epoch == 1 + int(np.argmin(val))
    # the model is left holding the best weights
    assert evaluate_loss(model, val_set) == pytest.approx(result.best_val_loss, rel=1e-5)
    for k, v in model.state_dict().items():
        assert torch.equal(v, result.best_state[k]), k


def test_val_f1_scores_every_epoch_and_select_keeps_its_lowest():
    train_set, val_set = tiny_graphs(4, seed=0), tiny_graphs(3, seed=1)
    errors = iter([0.30, 0.20, 0.25, 0.10, 0.40, 0.15])  # lowest at epoch 4
    states = []

    def scorer(model):
        states.append({k: v.clone() for k, v in model.state_dict().items()})
        return {"f1_abs_error": next(errors), "f1_bias": 0.01}

    cfg = TrainConfig(epochs=6, batch_size=2, lr=3e-2, seed=0, device="cpu", select="val_f1")
    model = fresh_model(train_set)
    result = train(model, train_set, val_set, cfg, val_f1=scorer)
    assert [r["val_f1_error"] for r in result.history] == [0.30, 0.20, 0.25, 0.10, 0.40, 0.15]
    assert all(r["val_f1_bias"] == 0.01 for r in result.history)
    assert result.best_epoch == 4
    assert result.best_val_loss == result.history[3]["val_loss"]
    for k, v in model.state_dict().items():  # the weights scored at epoch 4
        assert torch.equal(v, states[3][k]), k


def test_select_by_val_f1_needs_a_scorer_and_a_known_name():
    train_set = tiny_graphs(2, seed=0)
    cfg = TrainConfig(epochs=1, batch_size=2, device="cpu", select="val_f1")
    with pytest.raises(ValueError, match="needs a val_f1 scorer"):
        train(fresh_model(train_set), train_set, train_set, cfg)
    with pytest.raises(ValueError, match="select must be one of"):
        TrainConfig(select="val_regret")


def test_train_rejects_empty_sets():
    train_set = tiny_graphs(2, seed=0)
    with pytest.raises(ValueError, match="at least one graph"):
        train(fresh_model(train_set), train_set, [], CFG)


def test_scene_batches_keep_each_scenes_pulls_together_in_a_seeded_order():
    scenes = [10, 11, 10, 12, 11, 10, 13, 12, 14, 10]  # scene 10 has 4 pulls, 14 one

    def batches(seed):
        return list(SceneBatches(scenes, 5, torch.Generator().manual_seed(seed)))

    first = batches(0)
    assert sorted(i for b in first for i in b) == list(range(len(scenes)))
    for b in first:
        assert len(b) <= 5
        for scene in {scenes[i] for i in b}:  # a scene in a batch brings all its pulls
            assert {i for i in b if scenes[i] == scene} == {
                i for i, s in enumerate(scenes) if s == scene
            }
    assert batches(0) == first
    assert any(batches(seed) != first for seed in (1, 2, 3))


def test_the_pair_loss_needs_each_graphs_scene():
    train_set = tiny_graphs(2, seed=0)
    cfg = TrainConfig(epochs=1, batch_size=2, seed=0, device="cpu", pair_weight=1.0)
    with pytest.raises(ValueError, match="need each graph's scene"):
        train(fresh_model(train_set), train_set, train_set, cfg)
    with pytest.raises(ValueError, match="pair_weight must be >= 0"):
        TrainConfig(pair_weight=-1.0)


def test_displacement_errors_separate_moved_and_unmoved():
    pos = 0.045 * np.array([[0, 0], [1, 0], [2, 0], [3, 0]], dtype=float)
    y = np.array([[0.1, 0.0], [0.0, -0.05], [0.01, 0.0], [0.0, 0.0]])
    graph = build_graph(pos, [0, 0, 0.1, 0], target=y)
    model = ClothDynamics(TINY)
    last = model.decoder.linears[-1]
    with torch.no_grad():  # the model predicts zero displacement everywhere
        last.weight.zero_()
        last.bias.zero_()
    errors = displacement_errors(model, [graph, graph], moved_threshold=0.02)
    assert errors["moved_nodes"] == 4
    assert errors["unmoved_nodes"] == 4
    assert errors["moved"] == pytest.approx((0.1 + 0.05) / 2)
    assert errors["unmoved"] == pytest.approx(0.01 / 2)
    assert errors["all"] == pytest.approx((0.1 + 0.05 + 0.01) / 4)
    none_moved = displacement_errors(model, [graph], moved_threshold=1.0)
    assert math.isnan(none_moved["moved"])
    assert none_moved["unmoved"] == pytest.approx(none_moved["all"])


def test_evaluate_loss_is_normalised_mse():
    graphs = tiny_graphs(3, seed=2)
    model = fresh_model(graphs)
    with torch.no_grad():
        expected = torch.cat(
            [(model(g) - model.normalise_target(g.y)).square().flatten() for g in graphs]
        ).mean()
    assert evaluate_loss(model, graphs, batch_size=2) == pytest.approx(float(expected), rel=1e-5)


def test_seed_everything():
    seed_everything(5)
    a = (random.random(), np.random.rand(), torch.rand(1).item())  # noqa: NPY002
    seed_everything(5)
    assert a == (random.random(), np.random.rand(), torch.rand(1).item())  # noqa: NPY002


def test_train_config_validation_and_schedule():
    with pytest.raises(ValueError, match="device"):
        TrainConfig(device="tpu")
    with pytest.raises(ValueError, match="schedule"):
        TrainConfig(schedule="step")
    with pytest.raises(ValueError, match="epochs"):
        TrainConfig(epochs=0)
    cfg = TrainConfig(epochs=5, lr=1e-3, schedule="cosine", lr_final_factor=0.1)
    assert cfg.lr_at(1) == pytest.approx(1e-3)
    assert cfg.lr_at(5) == pytest.approx(1e-4)
    assert cfg.lr_at(1) > cfg.lr_at(3) > cfg.lr_at(5)
    assert TrainConfig(lr=2e-4).lr_at(7) == 2e-4
    assert resolve_device("cpu") == torch.device("cpu")


def test_initial_weights_come_from_the_training_seed_not_the_process():
    from robe.workflow.train_model import VariantParams, initial_model

    def weights(seed: int, noise: int) -> dict:
        torch.manual_seed(noise)  # whatever state the global generator is in
        torch.rand(noise + 1)
        params = VariantParams.from_config("v", {"mode": "2d"}, {"seed": seed})
        return initial_model(params).state_dict()

    a, b, other = weights(0, 1), weights(0, 7), weights(1, 1)
    for k, v in a.items():
        assert torch.equal(v, b[k]), k
    assert any(not torch.equal(v, other[k]) for k, v in a.items())


def test_a_variants_graph_keys_reach_both_its_graphs_and_its_network():
    """mode, observation, body and bed configure the graphs; the network's input size follows
    from the same settings, and the rest of the variant goes to training."""
    from robe.workflow.train_model import VariantParams

    spec = {"mode": "2d", "features": "relative", "body": True, "bed": True, "epochs": 3}
    params = VariantParams.from_config("v", spec, {"seed": 0}, {"voxel": 0.04, "radius": 0.05})
    g = params.graph
    assert (g.mode, g.observation, g.body, g.bed, g.voxel) == ("2d", "surface", True, True, 0.04)
    cfg = params.model_config()
    assert (cfg.dim, cfg.features, cfg.graph) == (2, "relative", g)  # one copy of the graph
    assert params.train.epochs == 3
    plain = VariantParams.from_config("w", {"mode": "3d"}, {})
    assert plain.mode == "3d"
    assert plain.model_config().dim == 3
    assert not plain.graph.body
    assert not plain.graph.bed
    assert plain.model_config().graph == plain.graph
    # a variant's own edge radius overrides the workflow's; its voxels stay the workflow's
    wide = VariantParams.from_config(
        "e", {"mode": "2d", "radius": 0.075}, {}, {"voxel": 0.05, "radius": 0.06}
    )
    assert (wide.graph.voxel, wide.graph.radius) == (0.05, 0.075)
    assert params.graph.radius == 0.05
