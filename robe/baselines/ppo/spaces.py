"""What a PPO policy observes and does: the 28-D pose in, a normalised pick-and-place out."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from robe.geometry.bed import BED_X, BED_Y

#: Observation bounds: the 14 joints' (x, y) on the mattress top, in ``JOINTS`` order.
OBS_LOW = np.tile(np.array([-BED_X, -BED_Y], dtype=np.float32), 14)
OBS_HIGH = -OBS_LOW


def pose_observation(pose: Any) -> np.ndarray:
    """The policy's observation of a 28-D pose (or (14, 2)): float32, clipped to the bed."""
    p = np.asarray(pose, dtype=np.float64).reshape(-1)
    if p.shape != (28,):
        raise ValueError(f"pose must have 28 values (14 joints x (x, y)), got {p.size}")
    if not np.all(np.isfinite(p)):
        raise ValueError("pose contains NaN or inf")
    return np.clip(p, OBS_LOW, OBS_HIGH).astype(np.float32)


def spaces() -> tuple[gym.spaces.Box, gym.spaces.Box]:
    """(observation space, action space): the pose within the bed, actions in [-1, 1]^4."""
    obs = gym.spaces.Box(OBS_LOW, OBS_HIGH, dtype=np.float32)
    act = gym.spaces.Box(-1.0, 1.0, shape=(4,), dtype=np.float32)
    return obs, act
