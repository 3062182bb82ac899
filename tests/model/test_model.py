"""The dynamics model: edge updates, gradients, factorised edge input, batched candidate
actions, normalisation buffers and model files."""

from __future__ import annotations

import itertools
import pickle

import numpy as np
import pytest
import torch

from robe.data.graph import GraphSettings, build_graph
from robe.model.files import FORMAT, ModelFileError, save_model
from robe.model.loading import load_model
from robe.model.network import ClothDynamics, ModelConfig

SMALL = {"hidden": 16, "mlp_layers": 2, "steps": 3}


def sheet(dim: int = 2, n: int = 6, seed: int = 0):
    """A jittered n x n sheet at 4.5 cm spacing (3D: with a bump), a random action and a
    random displacement target."""
    rng = np.random.default_rng(seed)
    gx, gy = np.meshgrid(0.045 * np.arange(n), 0.045 * np.arange(n))
    pos = np.stack([gx.ravel(), gy.ravel()], axis=1) + rng.normal(scale=0.003, size=(n * n, 2))
    if dim == 3:
        pos = np.concatenate([pos, 0.58 + 0.05 * np.sin(pos[:, :1] * 20)], axis=1)
    action = rng.uniform(-0.4, 0.4, size=4)
    return build_graph(pos, action, radius=0.06, target=rng.normal(scale=0.05, size=pos.shape))


def random_stats(dim: int, seed: int = 0, features: int | None = None) -> dict:
    rng = np.random.default_rng(seed)

    def moments(k: int) -> dict:
        return {"mean": rng.normal(size=k).tolist(), "std": rng.uniform(0.5, 2, size=k).tolist()}

    return {"x": moments(features or dim + 4), "edge_attr": moments(dim + 1), "y": moments(dim)}


def small_config(**kw) -> ModelConfig:
    """``SMALL`` with ``kw``; dim, body and bed go to the graph settings."""
    graph = dict(kw.pop("graph", {}))
    if "dim" in kw:
        graph["mode"] = f"{kw.pop('dim')}d"
    graph |= {k: kw.pop(k) for k in ("body", "bed") if k in kw}
    return ModelConfig.from_dict(SMALL | kw | {"graph": graph})


def make_model(seed: int = 0, **kw) -> ClothDynamics:
    torch.manual_seed(seed)
    cfg = small_config(**kw)
    model = ClothDynamics(cfg)
    model.set_normalisation(random_stats(cfg.dim, seed, cfg.node_in))
    return model


def two_node_graph():
    pos = np.array([[0.0, 0.0], [0.03, 0.01]])
    return build_graph(pos, [0.0, 0.0, 0.2, 0.1], target=np.array([[0.1, 0.05], [0.02, 0.0]]))


@pytest.mark.parametrize("factorised", [True, False])
@pytest.mark.parametrize("grad", [True, False])
def test_edge_latents_change_every_step(factorised, grad):
    model = make_model(factorised=factorised, steps=4)
    graph = two_node_graph()
    assert graph.num_edges == 2
    with torch.set_grad_enabled(grad):
        trace = model.latents(graph)
    assert len(trace) == 5  # encoders, then 4 steps
    edges = [e for _, e in trace]
    for before, after in itertools.pairwise(edges):
        assert after.shape == (2, model.config.edge_width)
        assert not torch.allclose(before, after, atol=1e-3)
    nodes = [h for h, _ in trace]
    for before, after in itertools.pairwise(nodes):
        assert not torch.allclose(before, after, atol=1e-3)


@pytest.mark.parametrize("config", [{}, {"factorised": False}, {"edge_hidden": 8}, {"dim": 3}])
def test_gradients_reach_every_parameter(config):
    model = make_model(**config)
    graph = sheet(dim=model.config.dim, n=2) if "dim" in config else two_node_graph()
    model.loss(graph).backward()
    for name, p in model.named_parameters():
        assert p.grad is not None, name
        assert p.grad.abs().sum() > 0, name


def test_factorised_equals_concatenated_edge_input():
    graph = sheet()
    a = make_model(factorised=True)
    b = ClothDynamics(small_config(factorised=False))
    b.load_state_dict(a.state_dict())
    torch.testing.assert_close(a(graph), b(graph), atol=1e-5, rtol=1e-5)
    torch.testing.assert_close(a.predict(graph), b.predict(graph), atol=1e-5, rtol=1e-5)


def test_training_and_inference_paths_agree():
    model = make_model(edge_hidden=8)
    graph = sheet()
    with torch.no_grad():
        fast = model(graph)
    torch.testing.assert_close(model(graph).detach(), fast, atol=1e-5, rtol=1e-5)


@pytest.mark.parametrize(
    "config",
    [
        {},
        {"factorised": False},
        {"edge_hidden": None, "mlp_layers": 3},
        {"dim": 3},
        {"features": "relative"},
        {"features": "relative", "dim": 3},
        ModelConfig().to_dict(),
    ],
)
@pytest.mark.parametrize("chunk", [1, 2, 3, 8])
def test_predict_actions_equals_per_action_predict(config, chunk):
    model = make_model(**config)
    graph = sheet(dim=model.config.dim)
    actions = torch.tensor(np.random.default_rng(1).uniform(-0.4, 0.4, size=(5, 4)))
    batched = model.predict_actions(graph, actions, chunk=chunk)
    assert batched.shape == (5, graph.num_nodes, model.config.dim)
    assert batched.dtype == torch.float32
    pos = graph.pos.numpy()
    for k, a in enumerate(actions.numpy()):
        single = model.predict(build_graph(pos, a, radius=0.06))
        torch.testing.assert_close(batched[k], single, atol=1e-5, rtol=1e-5)


@pytest.mark.parametrize("factorised", [True, False])
def test_graph_without_edges(factorised):
    model = make_model(factorised=factorised)
    graph = build_graph(np.array([[0.0, 0.0], [1.0, 1.0]]), [0, 0, 0.5, 0.5])
    assert graph.num_edges == 0
    batched = model.predict_actions(graph, torch.tensor([[0.0, 0.0, 0.5, 0.5]]))
    torch.testing.assert_close(batched[0], model.predict(graph))
    model(graph).sum().backward()


def test_predict_actions_rejects_bad_shapes():
    model = make_model()
    with pytest.raises(ValueError, match="actions must have shape"):
        model.predict_actions(sheet(), torch.zeros(4))


def test_predict_is_in_metres():
    model = make_model()
    graph = sheet()
    expected = model(graph).detach() * model.y_std + model.y_mean
    torch.testing.assert_close(model.predict(graph), expected)
    assert not model.predict(graph).requires_grad


def test_normalisation_buffers_are_state():
    model = make_model()
    state = model.state_dict()
    stats = random_stats(2)
    for name, key in (("x", "x"), ("e", "edge_attr"), ("y", "y")):
        for moment in ("mean", "std"):
            assert f"{name}_{moment}" in state
            np.testing.assert_allclose(
                state[f"{name}_{moment}"].numpy(), stats[key][moment], rtol=1e-6
            )
    assert {n for n, _ in model.named_buffers()} == {
        f"{n}_{m}" for n in "xey" for m in ("mean", "std")
    } | {"feature_map"}
    assert "feature_map" not in state  # derived from the config, not saved
    model.to(torch.float64)
    assert model.x_mean.dtype == torch.float64


def test_set_normalisation_checks_sizes():
    model = make_model()
    with pytest.raises(ValueError, match="dim=2"):
        model.set_normalisation(random_stats(3))


def test_config_round_trip():
    graph = GraphSettings(mode="3d", bed=True)
    cfg = ModelConfig(graph=graph, hidden=32, edge_hidden=16, mlp_layers=3, steps=2)
    assert ModelConfig.from_dict(cfg.to_dict()) == cfg
    assert (cfg.dim, cfg.extra) == (3, graph.context_size)
    ref = ModelConfig.reference()
    assert (ref.hidden, ref.mlp_layers, ref.steps, ref.factorised) == (128, 3, 4, False)
    with pytest.raises(ValueError, match="unknown"):
        ModelConfig.from_dict(cfg.to_dict() | {"colour": "red"})
    with pytest.raises(ValueError, match="mode"):
        GraphSettings(mode="4d")


def test_save_load_round_trip(tmp_path):
    model = make_model(edge_hidden=8)
    path = save_model(model, tmp_path / "sub" / "model.pt")
    assert sorted(p.name for p in path.parent.iterdir()) == ["model.pt"]  # no temp file left
    loaded = load_model(path)
    assert loaded.config == model.config
    for k, v in model.state_dict().items():
        assert torch.equal(loaded.state_dict()[k], v), k
    graph = sheet()
    assert torch.equal(loaded.predict(graph), model.predict(graph))


def test_saved_file_is_plain(tmp_path):
    path = save_model(make_model(), tmp_path / "model.pt")
    payload = torch.load(path, weights_only=True)
    assert payload["format"] == FORMAT
    config = make_model().config.to_dict()
    # The graph settings are stored once, beside the network's config.
    assert payload["graph"] == config.pop("graph") == GraphSettings().to_dict()
    assert payload["config"] == config
    assert all(isinstance(v, torch.Tensor) for v in payload["state_dict"].values())


def test_load_uses_weights_only(tmp_path, monkeypatch):
    path = save_model(make_model(), tmp_path / "model.pt")
    calls = []
    real_load = torch.load

    def spy(*args, **kwargs):
        calls.append(kwargs)
        return real_load(*args, **kwargs)

    monkeypatch.setattr(torch, "load", spy)
    load_model(path)
    assert calls
    assert all(c.get("weights_only") is True for c in calls)


class NotAllowed:
    """A class `torch.load(weights_only=True)` must refuse to unpickle."""


@pytest.mark.parametrize(
    "payload",
    [
        {"format": "something-else", "config": {}, "state_dict": {}},
        {"config": {}, "state_dict": {}},
        {"format": FORMAT, "state_dict": {}},
        {"format": FORMAT, "config": {"dim": 2, "hidden": 8}, "state_dict": {}},
        {"format": FORMAT, "config": {"dim": 7}, "state_dict": {}},
        [1, 2, 3],
        {"format": FORMAT, "config": {}, "state_dict": NotAllowed()},
    ],
)
def test_load_rejects_foreign_torch_files(tmp_path, payload):
    path = tmp_path / "foreign.pt"
    torch.save(payload, path)
    with pytest.raises(ModelFileError):
        load_model(path)


def test_load_rejects_garbage_and_pickles(tmp_path):
    garbage = tmp_path / "garbage.pt"
    garbage.write_bytes(b"this is not a torch file\x00\x01\x02" * 10)
    with pytest.raises(ModelFileError, match="not a loadable torch file"):
        load_model(garbage)
    pickled = tmp_path / "pickled.pt"
    pickled.write_bytes(pickle.dumps({"format": FORMAT}))
    with pytest.raises(ModelFileError):
        load_model(pickled)
    assert issubclass(ModelFileError, ValueError)
    with pytest.raises(FileNotFoundError):
        load_model(tmp_path / "missing.pt")


@pytest.mark.parametrize("dim", [2, 3])
def test_relative_features_do_not_see_where_on_the_bed(dim):
    """Moving the cloth and the action together changes nothing for the relative model (its
    edges were relative already) and changes the absolute model's prediction."""
    graph = sheet(dim=dim)
    shift = np.zeros(dim)
    shift[:2] = (0.31, -0.27)
    moved_pos = graph.pos.numpy() + shift
    moved_action = graph.action.numpy()[0] + np.tile(shift[:2], 2)
    moved = build_graph(moved_pos, moved_action, radius=0.06)
    relative = make_model(features="relative", dim=dim)
    torch.testing.assert_close(relative.predict(moved), relative.predict(graph), atol=1e-5, rtol=0)
    absolute = make_model(dim=dim)
    assert not torch.allclose(absolute.predict(moved), absolute.predict(graph), atol=1e-3)
    assert relative.config.node_in == dim + 2


@pytest.mark.parametrize(
    ("features", "bed"), [("absolute", False), ("relative", False), ("relative", True)]
)
def test_a_body_aware_model_sees_the_body_and_batches_its_candidates(features, bed):
    """The context's columns (the body's, then, for a bed-aware model, the mattress edges')
    join the per-graph term of the batched first layer: the same predictions as one graph
    per action, and other predictions when the body moves."""
    from robe.data.graph import context_size, node_context
    from robe.geometry.body import body_features
    from robe.geometry.pose import DEFAULT_BODY, DEFAULT_POSE

    model = make_model(features=features, body=True, bed=bed)
    assert model.config.node_in == (6 if features == "absolute" else 4) + context_size(True, bed)
    base = sheet()
    pos = base.pos.numpy()
    pose, body = DEFAULT_POSE, DEFAULT_BODY
    extra = node_context(pos, (pose, body), bed)
    graph = build_graph(pos, np.zeros(4), radius=0.06, extra=extra)
    actions = torch.tensor(np.random.default_rng(1).uniform(-0.4, 0.4, size=(3, 4)))
    batched = model.predict_actions(graph, actions)
    for k, a in enumerate(actions.numpy()):
        single = model.predict(build_graph(pos, a, radius=0.06, extra=extra))
        torch.testing.assert_close(batched[k], single, atol=1e-5, rtol=1e-5)
    moved_extra = extra.copy()
    moved_extra[:, :3] = body_features(pos + 0.2, pose, body)
    moved = build_graph(pos, np.zeros(4), radius=0.06, extra=moved_extra)
    assert not torch.allclose(model.predict_actions(moved, actions), batched)
