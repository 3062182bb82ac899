"""PPO policy files and acting with a trained policy.

Policies are saved without pickle: the network's tensors and a JSON description in a
``torch.save`` of plain containers, read back with ``torch.load(weights_only=True)``
(``load_policy``). A saved policy only acts in the action space it was trained in.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from robe.baselines.ppo.config import PPOConfig
from robe.baselines.ppo.spaces import pose_observation, spaces
from robe.files import write_torch
from robe.geometry.bed import action_space_bounds, scale_action

#: File format tag of a saved policy.
POLICY_FORMAT = "robe-ppo-policy/1"


def activation(name: str):
    """The torch activation class of a config name."""
    import torch.nn as nn

    return {"tanh": nn.Tanh, "relu": nn.ReLU}[name]


def save_policy(path: str | Path, meta: dict[str, Any], state_dict: dict[str, Any]) -> Path:
    """Write a policy file: its description (JSON) and the network's CPU tensors."""
    state = {k: v.detach().cpu().clone() for k, v in state_dict.items()}
    return write_torch(
        path, {"format": POLICY_FORMAT, "meta": json.dumps(meta), "state_dict": state}
    )


class PolicyActor:
    """A trained PPO policy, rebuilt from its tensors; acts deterministically (the mean).

    ``target``, ``action_space`` and ``config`` (a ``PPOConfig``) say what it was trained
    for; ``meta`` holds the rest of the saved description (timesteps, history, versions).
    """

    def __init__(self, policy: Any, meta: dict[str, Any]) -> None:
        self.policy = policy
        self.meta = meta
        self.target: str = meta["target"]
        self.action_space: str = meta["action_space"]
        self.config = PPOConfig.from_mapping(meta["config"])

    def normalized_action(self, pose: Any) -> np.ndarray:
        """The policy mean for ``pose``, clipped to [-1, 1]^4 (float64)."""
        import torch

        obs = pose_observation(pose)[None]
        with torch.no_grad():
            action, _ = self.policy.predict(obs, deterministic=True)
        return np.asarray(action, dtype=np.float64).reshape(4)

    def action(self, pose: Any) -> np.ndarray:
        """The metric action (grasp x, grasp y, release x, release y) for ``pose``."""
        return scale_action(self.normalized_action(pose), self.action_space)

    __call__ = action


def load_policy(path: str | Path) -> PolicyActor:
    """Read a policy saved by ``train_policy`` (``torch.load(weights_only=True)``, no pickle)."""
    import torch
    from stable_baselines3.common.policies import ActorCriticPolicy

    path = Path(path)
    try:
        blob = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as err:
        raise ValueError(f"{path}: not a readable PPO policy file: {err}") from err
    if not isinstance(blob, dict) or blob.get("format") != POLICY_FORMAT:
        raise ValueError(f"{path}: not a {POLICY_FORMAT} file")
    meta = json.loads(blob["meta"])
    cfg = PPOConfig.from_mapping(meta["config"])
    obs_space, act_space = spaces()
    policy = ActorCriticPolicy(
        obs_space,
        act_space,
        lambda _: 0.0,
        net_arch=list(cfg.net_arch),
        activation_fn=activation(cfg.activation),
    )
    policy.load_state_dict(blob["state_dict"], strict=True)
    policy.set_training_mode(False)
    return PolicyActor(policy, meta)


def ppo_action(
    policy: PolicyActor | str | Path, pose: Any, action_space: str = "sim"
) -> np.ndarray:
    """The metric action (4,) of a trained policy (or a policy file) for a 28-D pose.

    Deterministic (the policy mean). A policy acts only in the action space it was trained
    in (the paper retrained PPO for the robot's A_RW); another space raises ``ValueError``.
    """
    actor = policy if isinstance(policy, PolicyActor) else load_policy(policy)
    action_space_bounds(action_space)
    if action_space != actor.action_space:
        raise ValueError(
            f"this policy was trained in action space {actor.action_space!r}, not "
            f"{action_space!r}: PPO needs a policy trained in that space"
        )
    return actor.action(pose)
