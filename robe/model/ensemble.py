"""An ensemble of dynamics models: K members trained alike from different seeds.

The members' spread says how sure the model is of an outcome: the planner reports the
predicted F1 as the members' mean and an interval (a quantile range of the members, widened
by a factor calibrated on the training distribution's validation split so that it covers
``COVERAGE`` of the simulated outcomes there), and can score candidates by the members' mean
objective minus ``risk`` times their spread, so that CMA-ES does not chase one member's error.

File format ``robe-ensemble-v1``: the members' model payloads (``robe.model.files``'
format, tensors and plain containers only) and the calibration, in one ``torch.save``, read
back with ``torch.load(weights_only=True)``.
"""

from __future__ import annotations

import logging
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
#: A fitted widening above this is reported: the members' spread then says little.
EXTREME_SCALE = 20.0

log = logging.getLogger(__name__)


class Ensemble:
    """K dynamics models with identical graph settings; ``predict_actions`` stacks theirs.

    ``scale`` widens the members' quantile interval about their mean (1 = uncalibrated).
    """

    def __init__(self, members: list[ClothDynamics], scale: float = 1.0) -> None:
        if not members:
            raise ValueError("an ensemble needs at least one member")
        if len({graph_settings(m) for m in members}) != 1:
            raise ValueError("ensemble members must share their graph settings")
        if not (np.isfinite(scale) and scale >= 0):
            raise ValueError(f"the interval scale must be finite and non-negative, got {scale}")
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


def needed_scale(predicted: np.ndarray, simulated: np.ndarray) -> np.ndarray:
    """(n,) per case, the smallest widening of the members' quantile interval about their
    mean that holds its simulated value: the distance of the simulated value from the mean
    over the interval's half-width on that side; 0 at the mean, inf where that half-width is 0
    (the members agree there) and the simulated value is elsewhere. ``predicted`` (K, n)
    member values, ``simulated`` (n,)."""
    predicted = np.asarray(predicted, dtype=float)
    simulated = np.asarray(simulated, dtype=float)
    mean = predicted.mean(axis=0)
    lo, hi = np.quantile(predicted, QUANTILES, axis=0)
    half = np.where(simulated >= mean, hi - mean, mean - lo)
    gap = np.abs(simulated - mean)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(gap == 0, 0.0, np.where(half > 0, gap / half, np.inf))


def fit_scale(predicted: np.ndarray, simulated: np.ndarray, coverage: float = COVERAGE) -> float:
    """The smallest widening of the members' quantile interval about their mean that covers
    ``coverage`` of the simulated values: ``predicted`` (K, n) member values, ``simulated``
    (n,). Exact: the ``coverage`` quantile (the smallest value at or above that share) of
    ``needed_scale``, times 1 + 1e-12 so that rounding never leaves out the case that sets
    it. A widening above ``EXTREME_SCALE`` is logged as a warning (the members' spread then
    says little about the error); ``ValueError`` where no widening reaches ``coverage`` (too
    many cases where the members agree exactly and the simulated value differs)."""
    need = np.sort(needed_scale(predicted, simulated))
    if not 0 < coverage <= 1 or not len(need):
        raise ValueError(f"coverage must lie in (0, 1] and cases be given, got {coverage}")
    k = min(max(int(np.ceil(coverage * len(need) - 1e-9)) - 1, 0), len(need) - 1)
    scale = float(need[k])
    if not np.isfinite(scale):
        stuck = int(np.isinf(need).sum())
        raise ValueError(
            f"no widening of the members' interval covers {coverage:.0%} of the simulated "
            f"values: in {stuck} of {len(need)} cases the members agree exactly and the "
            "simulated value differs"
        )
    if scale > EXTREME_SCALE:
        log.warning(
            "the members' interval must be widened x%.3g to cover %.0f%% of the simulated "
            "values (more than x%g): their spread says little about their error",
            scale,
            100 * coverage,
            EXTREME_SCALE,
        )
    return scale * (1 + 1e-12)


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
