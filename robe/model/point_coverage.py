"""A model of each body point's coverage after a pull: a learned head on a displacement
model's predicted nodes.

The displacement model (the *trunk*, a ``ClothDynamics``) predicts each cloth node's mean
final position. Where a fold may land one way or another, that mean lies between the
outcomes, and the hard test "a predicted node within ``COVER_RADIUS``" is not the chance
that the point ends covered. The head learns that chance from the simulator: for every body
point it reads the K predicted final nodes nearest to it (a bipartite graph from cloth nodes
to body points), their displacements and where they started, plus the point's place on the
bed and relative to the grasp and release, and outputs the probability that the point is
covered. It is trained with binary cross-entropy on the simulated coverage of every body
point under the evaluation's scorer (``robe.model.coverage_training``): on the trunk's own
training data (the trunk barely overfits it), or on samples the trunk never saw, so that it
learns the trunk's error on new scenes (and, with shards of other distributions, where the
trunk is worse: experiments/coverage_model). The planner then scores a candidate by the
F-score of expected counts (``robe.geometry.objective.f1_batch`` with probabilities).

``CoverageModel`` holds the trunk and the head; anything that only predicts displacements
(the PPO model environment, the data-size curves) uses the trunk.

File format ``robe-coverage-v1``: the trunk's payload (``robe.model.files``' format), the
head's settings and weights, in one ``torch.save``, read back with ``weights_only=True``.
"""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np
import torch
from scipy.spatial import cKDTree
from torch import Tensor, nn
from torch_geometric.data import Data

from robe.files import write_torch
from robe.geometry.objective import COVER_RADIUS
from robe.model.files import ModelFileError, graph_settings, model_from_payload, model_payload
from robe.model.network import ClothDynamics
from robe.model.settings import HeadConfig

FORMAT = "robe-coverage-v1"
#: Length scale of the head's inputs (m): distances read in cover radii.
SCALE = COVER_RADIUS
#: Inputs per (point, neighbour) pair and per point; see ``features``.
EDGE_IN = 8
POINT_IN = 7
#: The point inputs that say where it lies on the bed (the first ones).
PLACE_IN = 2


def features(
    points: Tensor, nodes: Tensor, disp: Tensor, actions: Tensor, k: int
) -> tuple[Tensor, Tensor]:
    """The head's inputs for B outcomes of one scene: (B, P, K, EDGE_IN) per point and
    neighbour, (B, P, POINT_IN) per point.

    points (P, 2) body points, nodes (M, 2) initial nodes, disp (B, M, 2) predicted
    displacements, actions (B, 4) metric [grasp xy, release xy]. Per neighbour (the K
    predicted final nodes nearest the point): its offset from the point and distance, its
    displacement and length, its start's offset from the point. Per point: its position on
    the bed (m), its offsets from the grasp and the release, the distance to its nearest
    initial node (whether it starts covered)."""
    final = nodes[None] + disp  # (B, M, 2)
    b, m = final.shape[:2]
    k = min(k, m)
    # The neighbours by a k-d tree per outcome (a dense (P, M) distance matrix and its top k
    # cost about half the trunk's prediction); their distances are recomputed from them.
    query = points.detach().double().numpy()
    idx = torch.from_numpy(
        np.stack(
            [
                cKDTree(f).query(query, k=k)[1].reshape(len(query), k)
                for f in final.detach().double().numpy()
            ]
        )
    )
    flat = idx.reshape(b, -1)  # (B, P * K)

    def gather(x: Tensor) -> Tensor:  # (B, M, 2) -> (B, P, K, 2)
        return torch.gather(x, 1, flat[..., None].expand(-1, -1, 2)).view(b, -1, k, 2)

    p = points[None, :, None, :]
    moved = gather(disp)
    offset = gather(final) - p
    edge = torch.cat(
        [
            offset / SCALE,
            offset.norm(dim=-1, keepdim=True) / SCALE,
            moved / SCALE,
            moved.norm(dim=-1, keepdim=True) / SCALE,
            (gather(nodes[None].expand(b, -1, -1)) - p) / SCALE,
        ],
        dim=-1,
    )
    start = torch.from_numpy(cKDTree(nodes.double().numpy()).query(query)[0]).to(points.dtype)
    grasp, release = actions[:, None, :2], actions[:, None, 2:]
    point = torch.cat(
        [
            points[None].expand(b, -1, -1),
            (points[None] - grasp) / SCALE,
            (points[None] - release) / SCALE,
            (start / SCALE)[None, :, None].expand(b, -1, 1),
        ],
        dim=-1,
    )
    return edge, point


class CoverageHead(nn.Module):
    """(B, P, K, EDGE_IN), (B, P, POINT_IN) -> (B, P) logit of each point being covered:
    an MLP over each neighbour, mean- and max-pooled, then an MLP with the point's inputs."""

    def __init__(self, config: HeadConfig | None = None):
        super().__init__()
        self.config = config = config or HeadConfig()
        h = config.hidden
        self.edge = nn.Sequential(nn.Linear(EDGE_IN, h // 2), nn.ReLU(), nn.Linear(h // 2, h // 2))
        n_point = POINT_IN if config.place else POINT_IN - PLACE_IN
        self.point = nn.Sequential(
            nn.Linear(h + n_point, h), nn.ReLU(), nn.Linear(h, h), nn.ReLU(), nn.Linear(h, 1)
        )

    def forward(self, edge: Tensor, point: Tensor) -> Tensor:
        if not self.config.place:
            point = point[..., PLACE_IN:]
        e = torch.relu(self.edge(edge))
        pooled = torch.cat([e.mean(dim=2), e.amax(dim=2)], dim=-1)
        return self.point(torch.cat([pooled, point], dim=-1)).squeeze(-1)

    def probabilities(self, points: Tensor, nodes: Tensor, disp: Tensor, actions: Tensor) -> Tensor:
        """(B, P) each body point's probability of being covered (``features``' inputs)."""
        return torch.sigmoid(self(*features(points, nodes, disp, actions, self.config.neighbours)))


class CoverageModel:
    """A displacement model (``trunk``) and the coverage head on its predictions."""

    def __init__(self, trunk: ClothDynamics, head: CoverageHead) -> None:
        self.trunk = trunk
        self.head = head
        self.graph = graph_settings(trunk)

    @property
    def config(self):
        return self.trunk.config

    def eval(self) -> CoverageModel:
        self.trunk.eval()
        self.head.eval()
        return self

    def predict(self, graph: Data) -> Tensor:
        """The trunk's displacement (M, D)."""
        return self.trunk.predict(graph)

    def predict_actions(self, graph: Data, actions: Tensor) -> Tensor:
        """The trunk's displacements (B, M, D) for B candidate actions."""
        return self.trunk.predict_actions(graph, actions)

    def coverage(self, points, nodes, disp, actions) -> Any:
        """(B, P) numpy: each body point's probability of being covered after each of B
        metric actions, from the trunk's displacements disp (B, M, D) of nodes (M, D)."""
        as_t = lambda x: torch.as_tensor(x, dtype=torch.float32)  # noqa: E731
        with torch.inference_mode():
            p = self.head.probabilities(
                as_t(points), as_t(nodes)[:, :2], as_t(disp)[..., :2], as_t(actions)
            )
        return p.double().numpy()


def save_coverage(model: CoverageModel, path: str | Path) -> Path:
    """Write the trunk and the head atomically (``robe.files.write_torch``)."""
    payload = {
        "format": FORMAT,
        "trunk": model_payload(model.trunk),
        "head": {
            "config": asdict(model.head.config),
            "state_dict": {k: v.detach().cpu() for k, v in model.head.state_dict().items()},
        },
    }
    return write_torch(path, payload)


def coverage_from_payload(payload: dict[str, Any], path: Path) -> CoverageModel:
    """A ``CoverageModel`` from a loaded ``robe-coverage-v1`` payload (``load_model``)."""
    head = payload.get("head")
    if not isinstance(payload.get("trunk"), dict) or not isinstance(head, dict):
        raise ModelFileError(f"{path} is a coverage-model file without its trunk or head")
    trunk = model_from_payload(payload["trunk"], path)
    try:
        net = CoverageHead(HeadConfig(**head["config"]))
        net.load_state_dict(head["state_dict"])
    except (KeyError, TypeError, ValueError, RuntimeError) as err:
        raise ModelFileError(f"{path}: the coverage head does not load: {err}") from err
    return CoverageModel(trunk, net).eval()
