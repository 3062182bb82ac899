"""The model file format ``robe-gnn-v1``: one dynamics model as a payload of tensors and
plain containers, written atomically and read back with ``torch.load(weights_only=True)``.

A payload is {"format": FORMAT, "config": ``ModelConfig.to_dict()``, "graph": how the
training graphs were built, "state_dict": tensors on the CPU}. ``graph_settings`` reads the
graph settings back from a model (or an ensemble), with ``LEGACY_GRAPH`` for files written
before they were recorded. An ensemble file (``robe.model.ensemble``) holds a list of these
payloads; ``robe.model.loading.load_model`` reads a file of either kind.

Below the ensemble and above the network: ``robe.model.network`` knows nothing of files,
and ``robe.model.ensemble`` builds its own format from this one.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import torch

from robe.files import write_torch
from robe.model.network import ClothDynamics, ModelConfig

FORMAT = "robe-gnn-v1"

#: How the graphs of a model file without a "graph" entry were built (the mesh vertices).
LEGACY_GRAPH = {"voxel": 0.05, "radius": 0.06, "observation": "vertices"}


class ModelFileError(ValueError):
    """A file that is not a RoBE model (not a torch file, wrong tag, missing or bad keys)."""


def graph_settings(model: ClothDynamics) -> dict[str, Any]:
    """How the model's graphs are built: voxel and radius (m), mode ("2d"/"3d") and the
    observation it was trained on ("surface" points or mesh "vertices")."""
    mode = "3d" if model.config.dim == 3 else "2d"
    return {**LEGACY_GRAPH, **getattr(model, "graph", {}), "mode": mode}


def model_payload(model: ClothDynamics, graph: dict | None = None) -> dict[str, Any]:
    """{"format", "config", "graph", "state_dict"}: a model as tensors and plain containers
    (on the CPU); ``graph`` records how the training graphs were built
    (``robe.data.dataset.GraphSettings`` as a dict)."""
    return {
        "format": FORMAT,
        "config": model.config.to_dict(),
        "graph": dict(graph if graph is not None else graph_settings(model)),
        "state_dict": {k: v.detach().cpu() for k, v in model.state_dict().items()},
    }


def save_model(model: ClothDynamics, path: str | Path, graph: dict | None = None) -> Path:
    """Write ``model_payload(model, graph)`` to `path` atomically (``robe.files.write_torch``)."""
    return write_torch(path, model_payload(model, graph))


def model_from_payload(payload: Any, path: str | Path) -> ClothDynamics:
    """A model from a ``model_payload`` dict; ``ModelFileError`` naming ``path`` if it is not
    one of ours."""
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise ModelFileError(f"{path} is not a RoBE model file (no {FORMAT!r} format tag)")
    missing = {"config", "state_dict"} - set(payload)
    if missing:
        raise ModelFileError(f"{path} lacks {sorted(missing)}")
    try:
        model = ClothDynamics(ModelConfig.from_dict(payload["config"]))
        model.load_state_dict(payload["state_dict"])
        model.graph = {**LEGACY_GRAPH, **dict(payload.get("graph", {}))}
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
