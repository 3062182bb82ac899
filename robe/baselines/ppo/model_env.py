"""The learned dynamics model as a gymnasium environment: PPO on the model, not the simulator.

The same one-step episodes, observation (the 28-D pose) and action as ``BeddingEnv``, but the
outcome of an action is the trained dynamics model's prediction on a pooled settled scene's
cloud, and the reward is the objective O of that prediction, scored as the planner scores
it. A step costs one model call (milliseconds) instead of one simulated pick-and-place
(seconds), so a policy can train to a plateau on a workstation. It answers a question the
paper leaves open: given the same learned model, does optimising each scene's action
(CMA-ES, RoBE) beat an amortised policy that sees only the pose?

The pool is settled scenes of the training distribution that the data collection already
simulated (their initial clouds), so building it costs no simulation.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
import torch
from scipy.spatial import cKDTree

from robe.baselines.ppo.env import check_episode, pick_slot
from robe.baselines.ppo.spaces import pose_observation, spaces
from robe.data.graph import build_graph
from robe.geometry.bed import GRASP_RADIUS, scale_action
from robe.geometry.objective import COVER_RADIUS, DEFAULT_READING
from robe.geometry.outcome import Scorer
from robe.model.files import graph_settings
from robe.model.network import ClothDynamics


@dataclass(frozen=True)
class State:
    """A settled scene as the model sees it: ``cloud`` (N, 3) the observed blanket (the
    observation the model was trained on), ``pose`` (28,), ``body`` (9,)."""

    cloud: np.ndarray
    pose: np.ndarray
    body: np.ndarray


@dataclass
class _Slot:
    obs: np.ndarray
    scorer: Scorer
    graph: Any
    cloth_index: cKDTree


class ModelBeddingEnv(gym.Env):
    """One-step episodes whose outcome the dynamics model predicts (see the module docstring).

    ``reset`` picks a pooled state with the env's seeded RNG (``options={"scene": k}`` picks
    state k); ``step`` maps the action in [-1, 1]^4 onto the action space, predicts the
    displacement of the state's graph nodes (nothing moves when no cloth lies under the
    grasp, as in the simulator) and returns O of the predicted outcome as the reward, with
    the predicted F-score in ``info["f1"]``. Deterministic: the same state and action give the
    same reward.
    """

    metadata: ClassVar[dict[str, Any]] = {"render_modes": []}

    def __init__(
        self,
        target: str,
        model: ClothDynamics,
        states: list[State],
        *,
        action_space_name: str = "sim",
        reading: str = DEFAULT_READING,
        cover_radius: float = COVER_RADIUS,
    ) -> None:
        super().__init__()
        check_episode(target, action_space_name, reading)
        if not isinstance(model, ClothDynamics):
            raise ValueError(
                f"the model env needs a RoBE dynamics model, got {type(model).__name__}"
            )
        graph = graph_settings(model)
        if graph.mode != "2d":
            raise ValueError("the model env needs a 2D dynamics model")
        if not states or any(len(st.cloud) == 0 for st in states):
            raise ValueError("the model env needs pooled scenes with cloth in them")
        self.target = target
        self.model = model.eval()
        self.states = list(states)
        self.action_space_name = action_space_name
        self.reading = reading
        self.cover_radius = float(cover_radius)
        self._graph = graph
        self._slots: list[_Slot | None] = [None] * len(self.states)
        self._current: int | None = None
        self.observation_space, self.action_space = spaces()

    @property
    def pool_size(self) -> int:
        return len(self.states)

    def _slot(self, k: int) -> _Slot:
        slot = self._slots[k]
        if slot is None:
            st = self.states[k]
            scorer = Scorer(
                st.cloud,
                st.pose,
                st.body,
                self.target,
                voxel=self._graph.voxel,
                cover_radius=self.cover_radius,
                reading=self.reading,
                nodes=self._graph.nodes,
            )
            nodes = scorer.nodes_before
            # The columns the model was trained with (body, bed), as the planner builds them.
            extra = self._graph.context(nodes[:, :2], (st.pose, st.body))
            graph = build_graph(nodes, np.zeros(4), self._graph.radius, extra=extra)
            slot = _Slot(
                pose_observation(st.pose), scorer, graph, cKDTree(np.asarray(st.cloud)[:, :2])
            )
            self._slots[k] = slot
        return slot

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        k = pick_slot(self, options, self.pool_size)
        self._current = k
        return self._slot(k).obs.copy(), {"scene": k}

    def step(self, action: Any):
        if self._current is None:
            raise RuntimeError("the episode is over (one step each): call reset() first")
        k, self._current = self._current, None
        slot = self._slot(k)
        metric = scale_action(action, self.action_space_name)
        # Cloth under the grasp (the rule of robe.geometry.blanket.on_cloth, on a kept tree).
        valid = bool(slot.cloth_index.query(metric[:2])[0] < GRASP_RADIUS)
        nodes = slot.scorer.nodes_before
        if valid:
            with torch.inference_mode():
                acts = torch.as_tensor(metric[None], dtype=torch.float32)
                disp = self.model.predict_actions(slot.graph, acts)[0].numpy()
            nodes = nodes + disp[:, :2]
        out = slot.scorer.score_nodes(nodes, metric)
        info = {
            "f1": out.f1,
            "grasp_valid": valid,
            "scene": k,
            "action": metric.copy(),
            "tp": out.tp,
            "fn": out.fn,
            "fp": out.fp,
        }
        return slot.obs.copy(), float(out.objective), True, False, info
