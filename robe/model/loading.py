"""``load_model``: a model file of either kind, told apart by its format tag.

``robe-gnn-v1`` (``robe.model.files``) is one ``ClothDynamics``; ``robe-ensemble-v1``
(``robe.model.ensemble``) is an ``Ensemble`` of them; ``robe-pair-v1`` (``robe.model.pair``)
a ``SearchChoose`` of two; ``robe-coverage-v1`` (``robe.model.point_coverage``) a
``CoverageModel`` (a trunk and its coverage head). The top floor of ``robe.model``: it
imports every format, and none imports it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import torch

from robe.model.ensemble import FORMAT as ENSEMBLE_FORMAT
from robe.model.ensemble import Ensemble, ensemble_from_payload
from robe.model.files import model_from_payload, read_payload
from robe.model.network import ClothDynamics
from robe.model.pair import FORMAT as PAIR_FORMAT
from robe.model.pair import SearchChoose, pair_from_payload
from robe.model.point_coverage import FORMAT as COVERAGE_FORMAT
from robe.model.point_coverage import CoverageModel, coverage_from_payload


def is_ensemble_payload(payload: Any) -> bool:
    """Whether a loaded payload is an ensemble's (its ``robe-ensemble-v1`` tag)."""
    return isinstance(payload, dict) and payload.get("format") == ENSEMBLE_FORMAT


def load_model(
    path: str | Path, map_location: str | torch.device = "cpu"
) -> ClothDynamics | Ensemble | SearchChoose | CoverageModel:
    """Read a ``robe.model.files.save_model`` file (a ``ClothDynamics``), an ensemble file
    (``robe.model.ensemble.save_ensemble``: an ``Ensemble``), a search-and-choose file
    (``robe.model.pair.save_pair``: a ``SearchChoose``) or a coverage-model file
    (``robe.model.point_coverage.save_coverage``: a ``CoverageModel``) with
    `torch.load(weights_only=True)`;
    anything else raises ``ModelFileError`` (naming the file), a missing file
    `FileNotFoundError`."""
    path = Path(path)
    payload = read_payload(path, map_location)
    if is_ensemble_payload(payload):
        return ensemble_from_payload(payload, path)
    if isinstance(payload, dict) and payload.get("format") == PAIR_FORMAT:
        return pair_from_payload(payload, path)
    if isinstance(payload, dict) and payload.get("format") == COVERAGE_FORMAT:
        return coverage_from_payload(payload, path)
    return model_from_payload(payload, path).to(map_location)
