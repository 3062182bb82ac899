"""An ensemble of dynamics models: K members trained alike from different seeds.

The members' spread says how sure the model is of an outcome: the planner reports the
predicted F1 as the members' mean and an interval (a quantile range of the members, widened
by a factor calibrated on the training distribution's validation split so that it covers
``COVERAGE`` of the simulated outcomes there), and can score candidates by the members' mean
objective minus ``risk`` times their spread, so that CMA-ES does not chase one member's error.

File format ``robe-ensemble-v1``: the members' model payloads (``robe.model.network``'s
format, tensors and plain containers only) and the calibration, in one ``torch.save``, read
back with ``torch.load(weights_only=True)``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch_geometric.data import Data

from robe.files import write_torch
from robe.model.files import ModelFileError, graph_settings, model_from_payload, model_payload
from robe.model.network import ClothDynamics

FORMAT = "robe-ensemble-v1"
#: The interval reported with a prediction: these quantiles of the members' values.
QUANTILES = (0.1, 0.9)
#: What the calibrated interval is meant to cover on held-out outcomes.
COVERAGE = 0.8


class Ensemble:
    """K dynamics models with identical graph settings; ``predict_actions`` stacks theirs.

    ``scale`` widens the members' quantile interval about their mean (1 = uncalibrated).
    """

    def __init__(self, members: list[ClothDynamics], scale: float = 1.0) -> None:
        if not members:
            raise ValueError("an ensemble needs at least one member")
        settings = {repr(graph_settings(m)) for m in members}
        if len(settings) != 1 or len({m.config.dim for m in members}) != 1:
            raise ValueError("ensemble members must share their graph settings and dimension")
        if not (np.isfinite(scale) and scale > 0):
            raise ValueError(f"the interval scale must be positive, got {scale}")
        self.members = list(members)
        self.scale = float(scale)
        self.graph = graph_settings(members[0])

    def __len__(self) -> int:
        return len(self.members)

    @property
    def config(self):
        return self.members[0].config

    def eval(self) -> Ensemble:
        for m in self.members:
            m.eval()
        return self

    def predict(self, graph: Data) -> torch.Tensor:
        """(K, M, D) each member's displacement in metres."""
        return torch.stack([m.predict(graph) for m in self.members])

    def predict_actions(self, graph: Data, actions: torch.Tensor) -> torch.Tensor:
        """(K, B, M, D) each member's displacements for B candidate actions."""
        return torch.stack([m.predict_actions(graph, actions) for m in self.members])

    def interval(self, values: np.ndarray, axis: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """The calibrated interval of member values along ``axis``: the ``QUANTILES`` range
        of the members, widened by ``scale`` about their mean, clipped to [0, 1]."""
        values = np.asarray(values, dtype=float)
        mean = values.mean(axis=axis)
        lo, hi = np.quantile(values, QUANTILES, axis=axis)
        lo = mean - self.scale * (mean - lo)
        hi = mean + self.scale * (hi - mean)
        return np.clip(lo, 0.0, 1.0), np.clip(hi, 0.0, 1.0)


def fit_scale(predicted: np.ndarray, simulated: np.ndarray, coverage: float = COVERAGE) -> float:
    """The smallest widening of the members' quantile interval about their mean that covers
    ``coverage`` of the simulated values: ``predicted`` (K, n) member values, ``simulated``
    (n,). Searched on a grid from 0.5 to 20."""
    predicted = np.asarray(predicted, dtype=float)
    simulated = np.asarray(simulated, dtype=float)
    mean = predicted.mean(axis=0)
    lo, hi = np.quantile(predicted, QUANTILES, axis=0)
    for scale in np.round(np.arange(0.5, 20.0 + 1e-9, 0.05), 2):
        inside = (simulated >= mean - scale * (mean - lo) - 1e-12) & (
            simulated <= mean + scale * (hi - mean) + 1e-12
        )
        if inside.mean() >= coverage:
            return float(scale)
    return 20.0


def save_ensemble(ensemble: Ensemble, path: str | Path) -> Path:
    """Write the members and the calibration atomically (``robe.files.write_torch``)."""
    payload = {
        "format": FORMAT,
        "scale": ensemble.scale,
        "members": [model_payload(m) for m in ensemble.members],
    }
    return write_torch(path, payload)


def ensemble_from_payload(payload: Any, path: Path) -> Ensemble:
    """An ``Ensemble`` from a loaded ``robe-ensemble-v1`` payload (``load_model`` reads it)."""
    if not isinstance(payload.get("members"), list) or not payload["members"]:
        raise ModelFileError(f"{path} is an ensemble file without members")
    members = [model_from_payload(p, path) for p in payload["members"]]
    try:
        return Ensemble(members, float(payload.get("scale", 1.0))).eval()
    except ValueError as err:
        raise ModelFileError(f"{path}: {err}") from err
