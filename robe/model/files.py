"""The model file format ``robe-gnn-v1``: one dynamics model as a payload of tensors and
plain containers, written atomically and read back with ``torch.load(weights_only=True)``.

A payload is {"format": FORMAT, "config": the network's ``ModelConfig.to_dict()`` less its
graph, "graph": ``GraphSettings.to_dict()``, how the graphs are built, "state_dict": tensors
on the CPU}: the graph settings are stored once. The older layout loads too
(``_legacy_graph``): the mode as the config's "dim", the body and bed flags in both entries,
or no "graph" entry at all (``LEGACY_GRAPH``). An ensemble file (``robe.model.ensemble``)
holds a list of these payloads; ``robe.model.loading.load_model`` reads a file of either kind.

Below the ensemble and above the network: ``robe.model.network`` knows nothing of files,
and ``robe.model.ensemble`` builds its own format from this one.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import torch

from robe.data.graph import GraphSettings
from robe.files import write_torch
from robe.model.network import ClothDynamics, ModelConfig

FORMAT = "robe-gnn-v1"

#: How the graphs of a model file without a "graph" entry were built (the mesh vertices).
LEGACY_GRAPH = GraphSettings(observation="vertices")


class ModelFileError(ValueError):
    """A file that is not a RoBE model (not a torch file, wrong tag, missing or bad keys)."""


def graph_settings(model) -> GraphSettings:
    """How a model's graphs are built (a ``ClothDynamics``, an ensemble or a search-and-choose
    pair: their ``graph``)."""
    graph = model.graph
    if not isinstance(graph, GraphSettings):
        raise TypeError(f"{type(model).__name__}.graph is not GraphSettings: {graph!r}")
    return graph


def model_payload(model: ClothDynamics) -> dict[str, Any]:
    """{"format", "config", "graph", "state_dict"}: a model as tensors and plain containers
    (on the CPU), its graph settings once."""
    config = model.config.to_dict()
    return {
        "format": FORMAT,
        "config": {k: v for k, v in config.items() if k != "graph"},
        "graph": config["graph"],
        "state_dict": {k: v.detach().cpu() for k, v in model.state_dict().items()},
    }


def save_model(model: ClothDynamics, path: str | Path) -> Path:
    """Write ``model_payload(model)`` to `path` atomically (``robe.files.write_torch``)."""
    return write_torch(path, model_payload(model))


def _legacy_graph(config: dict, graph: dict) -> dict:
    """The graph settings of a file whose config holds "dim" (the layout before the graph was
    stored once): what the file's graph entry leaves out is ``LEGACY_GRAPH``'s, the mode is
    the config's dimension, and the body and bed flags the network was built with."""
    merged = {**LEGACY_GRAPH.to_dict(), **graph, "mode": "3d" if config["dim"] == 3 else "2d"}
    for flag in ("body", "bed"):
        if flag in config:
            if flag in graph and bool(graph[flag]) != bool(config[flag]):
                raise ValueError(f"its config and graph disagree on {flag!r}")
            merged[flag] = bool(config[flag])
    return merged


def model_from_payload(payload: Any, path: str | Path) -> ClothDynamics:
    """A model from a ``model_payload`` dict; ``ModelFileError`` naming ``path`` if it is not
    one of ours."""
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise ModelFileError(f"{path} is not a RoBE model file (no {FORMAT!r} format tag)")
    missing = {"config", "state_dict"} - set(payload)
    if missing:
        raise ModelFileError(f"{path} lacks {sorted(missing)}")
    try:
        config = dict(payload["config"])
        graph = dict(payload.get("graph", {}))
        if "dim" in config:
            graph = _legacy_graph(config, graph)
            config = {k: v for k, v in config.items() if k not in ("dim", "body", "bed")}
        model = ClothDynamics(ModelConfig.from_dict({**config, "graph": graph}))
        model.load_state_dict(payload["state_dict"])
    except (TypeError, ValueError, RuntimeError, KeyError) as err:
        raise ModelFileError(f"{path} holds a bad model config or state dict: {err}") from err
    return model.eval()


def read_payload(path: str | Path, map_location: str | torch.device = "cpu") -> Any:
    """What a model file holds, read with `torch.load(weights_only=True)`; a file torch
    cannot read that way raises `ModelFileError` (naming the file), a missing file
    `FileNotFoundError`."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"model file {path} does not exist")
    try:
        return torch.load(path, map_location=map_location, weights_only=True)
    except Exception as err:  # pickle, zip and torch errors all mean "not ours"
        raise ModelFileError(f"{path} is not a loadable torch file: {err}") from err
