"""The model file's graph settings: stored once, and the older layout (the mode as the
config's "dim", the body and bed flags in both entries, or no graph entry) still loads, the
example model among them, with the same predictions."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import torch
from helpers import tiny_model

from robe.data.graph import GraphSettings
from robe.model.files import LEGACY_GRAPH, ModelFileError, read_payload, save_model
from robe.model.loading import load_model
from robe.planning.inputs import load_cloud, load_person
from robe.planning.problem import Problem, predict_population
from robe.planning.settings import PlanConfig

ROOT = Path(__file__).resolve().parents[2]
#: The files kept in the older layout, and the settings they were trained with (the test
#: model has no graph entry: it was trained on the mesh vertices).
SHIPPED = {
    **{p: GraphSettings() for p in sorted((ROOT / "examples" / "models").glob("gnn2d-*.pt"))},
    **{
        p: GraphSettings(bed=True)
        for p in sorted((ROOT / "examples" / "models").glob("gnn2d_bed-*.pt"))
    },
    ROOT / "tests" / "fixtures" / "gnn2d-500.pt": LEGACY_GRAPH,
}


def older_layout(model, graph_keys: tuple[str, ...] | None = None) -> dict:
    """``model``'s payload as the older layout wrote it: "dim", "body" and "bed" in the
    config, the graph entry with ``graph_keys`` (all by default; () for none)."""
    config = model.config.to_dict()
    graph = config.pop("graph")
    config |= {"dim": model.config.dim, "body": graph["body"], "bed": graph["bed"]}
    keys = graph if graph_keys is None else graph_keys
    payload = {"format": "robe-gnn-v1", "config": config, "state_dict": model.state_dict()}
    if keys:
        payload["graph"] = {k: graph[k] for k in keys}
    return payload


def predictions(model, graph: GraphSettings | None = None) -> np.ndarray:
    """The example scene's graph under 8 fixed actions, as the planner predicts them."""
    cloud = load_cloud(ROOT / "examples" / "cloud.npy")
    pose, body = load_person(ROOT / "examples" / "person.json")
    problem = Problem(cloud, pose, body, "right_arm", PlanConfig(), graph or model.graph)
    actions = np.random.default_rng(0).uniform(-0.5, 0.5, (8, 4))
    return predict_population(model, problem, actions)


def test_the_older_files_are_all_found():
    assert len(SHIPPED) == 3
    assert all(path.is_file() for path in SHIPPED)


def test_graph_settings_round_trip_and_reject_unknown_keys_and_bad_values():
    settings = GraphSettings(radius=0.075, mode="3d", body=True, bed=True)
    assert GraphSettings.from_dict(settings.to_dict()) == settings
    assert GraphSettings.from_dict({}) == GraphSettings()
    assert (settings.dim, settings.context_size, GraphSettings().context_size) == (3, 7, 0)
    with pytest.raises(ValueError, match="unknown graph settings"):
        GraphSettings.from_dict({"colour": "red"})
    for bad in ({"mode": "4d"}, {"observation": "x"}, {"voxel": 0}, {"bed": "yes"}):
        with pytest.raises(ValueError, match=next(iter(bad))):
            GraphSettings(**bad)


@pytest.mark.parametrize("path", list(SHIPPED), ids=lambda p: p.name)
def test_shipped_models_load_from_the_older_layout_and_predict_the_same_saved_anew(path, tmp_path):
    payload = read_payload(path)
    assert "dim" in payload["config"]  # the file itself keeps its layout
    model = load_model(path)
    assert model.graph == SHIPPED[path]
    again = load_model(save_model(model, tmp_path / "model.pt"))
    written = read_payload(tmp_path / "model.pt")
    assert written["graph"] == SHIPPED[path].to_dict()
    assert not {"dim", "body", "bed", "graph"} & set(written["config"])  # once, in "graph"
    assert again.config == model.config
    np.testing.assert_array_equal(predictions(again), predictions(model))


@pytest.mark.parametrize(
    ("keys", "dim", "expected"),
    [
        (None, 2, GraphSettings(bed=True)),
        (("voxel", "radius", "mode", "observation"), 2, GraphSettings(bed=True)),
        ((), 2, replace(LEGACY_GRAPH, bed=True)),  # no graph entry: the mesh vertices
        (("voxel", "radius", "observation"), 3, GraphSettings(mode="3d", bed=True)),
    ],
)
def test_the_older_layout_takes_the_mode_from_dim_and_the_flags_from_the_config(
    keys, dim, expected, tmp_path
):
    model = tiny_model(dim=dim, bed=True)
    path = tmp_path / "old.pt"
    torch.save(older_layout(model, keys), path)
    loaded = load_model(path)
    assert loaded.graph == expected
    np.testing.assert_array_equal(predictions(loaded, model.graph), predictions(model, model.graph))


def test_an_older_file_whose_config_and_graph_disagree_is_refused(tmp_path):
    payload = older_layout(tiny_model(bed=True))
    payload["graph"]["bed"] = False
    torch.save(payload, tmp_path / "bad.pt")
    with pytest.raises(ModelFileError, match="disagree on 'bed'"):
        load_model(tmp_path / "bad.pt")
