"""One model searches, another chooses: a guard against the search's own optimism.

CMA-ES finds the actions its model over-rates: whatever the model gets wrong in the good
direction, the search keeps. The plan's predicted F1 is then biased upward, and the pick is
often not the best of the candidates it nearly chose. A second model trained on other data
errs elsewhere; rating the searcher's best distinct candidates (and the rule's action) by it
removes that bias the way double Q-learning does (van Hasselt, NeurIPS 2010): the search
proposes, an independent estimate chooses and reports.

``SearchChoose`` holds both models; the planner (``robe.planning.cmaes.plan``) searches with
``searcher`` and picks among ``among`` candidates by ``weight`` x the chooser's objective +
(1 - weight) x the searcher's. Anything else that predicts with it (the PPO model
environment, the ranking) uses the searcher.

File format ``robe-pair-v1``: the two models' payloads (``robe.model.files``' format) and
the two choice settings, in one ``torch.save``, read back with ``weights_only=True``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import torch
from torch_geometric.data import Data

from robe.files import write_torch
from robe.model.files import ModelFileError, graph_settings, model_from_payload, model_payload
from robe.model.network import ClothDynamics

FORMAT = "robe-pair-v1"
#: The defaults of a variant's ``choose_among`` and ``choose_weight``.
AMONG = 8
WEIGHT = 1.0


class SearchChoose:
    """A searcher and a chooser (``ClothDynamics`` each), ``among`` >= 1 candidates the
    chooser rates (the searcher's best distinct ones; the rule's action besides, with the
    warm start) and ``weight`` in [0, 1], the chooser's share of the score that picks."""

    def __init__(
        self,
        searcher: ClothDynamics,
        chooser: ClothDynamics,
        among: int = AMONG,
        weight: float = WEIGHT,
    ) -> None:
        if among < 1:
            raise ValueError(f"the chooser needs at least one candidate, got among={among}")
        if not 0.0 <= weight <= 1.0:
            raise ValueError(f"the chooser's weight must lie in [0, 1], got {weight}")
        self.searcher = searcher
        self.chooser = chooser
        self.among = int(among)
        self.weight = float(weight)
        self.graph = graph_settings(searcher)

    @property
    def config(self):
        return self.searcher.config

    def eval(self) -> SearchChoose:
        self.searcher.eval()
        self.chooser.eval()
        return self

    def predict(self, graph: Data) -> torch.Tensor:
        """The searcher's displacement (M, D)."""
        return self.searcher.predict(graph)

    def predict_actions(self, graph: Data, actions: torch.Tensor) -> torch.Tensor:
        """The searcher's displacements (B, M, D) for B candidate actions."""
        return self.searcher.predict_actions(graph, actions)


def save_pair(pair: SearchChoose, path: str | Path) -> Path:
    """Write both models and the choice settings atomically (``robe.files.write_torch``)."""
    payload = {
        "format": FORMAT,
        "among": pair.among,
        "weight": pair.weight,
        "searcher": model_payload(pair.searcher),
        "chooser": model_payload(pair.chooser),
    }
    return write_torch(path, payload)


def pair_from_payload(payload: dict[str, Any], path: Path) -> SearchChoose:
    """A ``SearchChoose`` from a loaded ``robe-pair-v1`` payload (``load_model`` reads it)."""
    missing = [k for k in ("searcher", "chooser") if not isinstance(payload.get(k), dict)]
    if missing:
        raise ModelFileError(f"{path} is a search-and-choose file without its {missing[0]}")
    searcher = model_from_payload(payload["searcher"], path)
    chooser = model_from_payload(payload["chooser"], path)
    try:
        return SearchChoose(
            searcher,
            chooser,
            int(payload.get("among", AMONG)),
            float(payload.get("weight", WEIGHT)),
        ).eval()
    except ValueError as err:
        raise ModelFileError(f"{path}: {err}") from err
