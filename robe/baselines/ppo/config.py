"""The settings of one PPO policy's training run."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields
from typing import Any

from robe.geometry.bed import action_space_bounds
from robe.geometry.objective import DEFAULT_READING, READINGS

ACTIVATIONS = ("tanh", "relu")


@dataclass(frozen=True)
class PPOConfig:
    """One PPO policy's training run. Defaults: a workstation budget; paper: 1e6 timesteps.

    ``n_steps`` is PPO's rollout length per environment; the rollout (``n_steps * n_envs``)
    must be a multiple of ``batch_size``. With one-step episodes the discount and GAE do not
    matter (every step is terminal: the advantage is r - V(s)), so they are not settings.
    ``torch_threads`` (1: the simulator needs the cores; None leaves torch's setting alone)
    applies during training only.
    """

    timesteps: int = 100
    n_steps: int = 100
    batch_size: int = 25
    n_epochs: int = 10
    learning_rate: float = 3e-4
    ent_coef: float = 0.0
    clip_range: float = 0.2
    net_arch: tuple[int, ...] = (100, 100)
    activation: str = "tanh"
    pool_size: int = 8
    distribution: str = "training"
    action_space: str = "sim"
    reading: str = DEFAULT_READING
    n_envs: int = 1
    seed: int = 0
    device: str = "cpu"
    torch_threads: int | None = 1

    def __post_init__(self) -> None:
        object.__setattr__(self, "net_arch", tuple(int(h) for h in self.net_arch))
        for name in ("timesteps", "n_steps", "batch_size", "n_epochs", "pool_size", "n_envs"):
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value < 1:
                raise ValueError(f"PPOConfig.{name} must be a positive integer, got {value!r}")
        if self.batch_size < 2:
            raise ValueError("PPOConfig.batch_size must be at least 2 (advantage normalisation)")
        rollout = self.n_steps * self.n_envs
        if rollout % self.batch_size:
            raise ValueError(
                f"PPOConfig: the rollout n_steps * n_envs = {rollout} must be a multiple of "
                f"batch_size = {self.batch_size}"
            )
        if not (self.learning_rate > 0 and math.isfinite(self.learning_rate)):
            raise ValueError(f"PPOConfig.learning_rate must be positive, got {self.learning_rate}")
        if not self.net_arch or min(self.net_arch) < 1:
            raise ValueError(f"PPOConfig.net_arch needs positive layer sizes, got {self.net_arch}")
        if self.activation not in ACTIVATIONS:
            raise ValueError(f"PPOConfig.activation must be one of {ACTIVATIONS}")
        action_space_bounds(self.action_space)
        if self.reading not in READINGS:
            raise ValueError(f"PPOConfig.reading must be one of {READINGS}")
        if self.seed < 0:
            raise ValueError(f"PPOConfig.seed must be >= 0, got {self.seed}")

    @classmethod
    def from_mapping(cls, values: dict[str, Any] | None) -> PPOConfig:
        """A config from a dict (e.g. YAML); unknown keys raise ``ValueError``."""
        values = dict(values or {})
        unknown = sorted(set(values) - {f.name for f in fields(cls)})
        if unknown:
            raise ValueError(f"unknown PPO settings: {', '.join(unknown)}")
        if "net_arch" in values:
            values["net_arch"] = tuple(values["net_arch"])
        return cls(**values)

    def as_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["net_arch"] = list(self.net_arch)
        return d
