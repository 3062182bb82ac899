"""The PPO baseline (paper Sec. IV-B): one model-free policy per target, pose in, action out.

Each policy maps the 28-D pose (the observation) to one pick-and-place (the action) and is
trained with stable-baselines3's PPO in one-step episodes of the simulator, with the planning
objective O of its target as the reward (``BeddingEnv``). The paper writes the reward as
``-O``; its printed O mixes signs, and ours (``robe.objective``) is already a reward
(maximised, best 100), so the reward is ``+O``. Coverage is scored as the planner scores it:
on the 5 cm-voxelised 2D cloud, the same vertices before and after (``process_cloud``).

What it costs (``bench/ppo.py``, one core of this 2-core machine). One env step is one
simulated pick-and-place: ~2.5-2.7 s at the default settings (1,064 vertices), re-using a
settled scene by fork, so no settle is paid per step; a settle (~2 s) is paid once per pooled
scene. PPO's own rollout bookkeeping and update add ~1.6 ms per step of a [100, 100]
network: the simulator is >99.9% of the time. So:

* the paper's 1,000,000 timesteps per policy = ~700-750 core-hours per policy, ~7,000-7,500
  for the ten targets, twice that with the second set of policies the paper trained for A_RW;
* the default ``PPOConfig`` (2,000 timesteps, 16 pooled scenes) = ~1.4-1.5 core-hours per
  policy, ~15 for the ten targets. That is 0.2% of the paper's budget: expect a policy close
  to its random initialisation (the paper's PPO is weak even at full budget).

Two environments in parallel (``PPOConfig.n_envs = 2``, one forked subprocess and one pool
each) should come close to 2x on two cores (two simulator processes measured 1.93-1.97x,
SPEC section 8; not measured for PPO). Each pooled scene holds a live PyBullet world (~40 MB
at the default settings), so a pool of 16 is ~0.65 GB per environment.

Policies are saved without pickle: the network's tensors and a JSON description in a
``torch.save`` of plain containers, read back with ``torch.load(weights_only=True)``
(``load_policy``). A saved policy only acts in the action space it was trained in.
"""

from __future__ import annotations

import json
import logging
import math
import os
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np

from robe.bed import ACTION_SPACES, BED_X, BED_Y, BED_Z, GRASP_RADIUS, check_action
from robe.body import DEFAULT_BODY, DEFAULT_POSE, TARGETS, body_points, head_mask, target_mask
from robe.cloth import process_cloud
from robe.objective import COVER_RADIUS, DEFAULT_READING, READINGS, covered, f_score, objective
from robe.objective import point_roles as _point_roles

log = logging.getLogger(__name__)

#: File format tag of a saved policy.
POLICY_FORMAT = "robe-ppo-policy/1"
#: Observation bounds: the 14 joints' (x, y) on the mattress top, in ``robe.body.JOINTS`` order.
OBS_LOW = np.tile(np.array([-BED_X, -BED_Y], dtype=np.float32), 14)
OBS_HIGH = -OBS_LOW
#: Attempts at settling a pooled scene before giving up (a settle can explode, rarely).
MAX_SCENE_ATTEMPTS = 10

ACTIVATIONS = ("tanh", "relu")

SceneFactory = Callable[[int], Any]
UpdateHook = Callable[[dict[str, Any]], None]


# --- actions and observations --------------------------------------------------------------------


def _space(action_space: str) -> tuple[np.ndarray, np.ndarray]:
    try:
        return ACTION_SPACES[action_space]
    except KeyError:
        raise ValueError(
            f"unknown action space {action_space!r}; choose one of {', '.join(ACTION_SPACES)}"
        ) from None


def scale_action(normalized: Any, action_space: str = "sim") -> np.ndarray:
    """Map a policy action in [-1, 1]^4 linearly onto ``action_space`` (metres).

    Values outside [-1, 1] are clipped first (as SB3 clips a Gaussian policy's samples), so
    -1 is the space's low bound and +1 its high bound, coordinate by coordinate.
    """
    low, high = _space(action_space)
    u = np.asarray(normalized, dtype=np.float64).reshape(-1)
    if u.shape != (4,):
        raise ValueError(f"a normalised action has 4 values, got {u.size}")
    if not np.all(np.isfinite(u)):
        raise ValueError(f"normalised action has NaN or infinite values: {u.tolist()}")
    u = np.clip(u, -1.0, 1.0)
    return low + (u + 1.0) / 2.0 * (high - low)


def unscale_action(action: Any, action_space: str = "sim") -> np.ndarray:
    """Inverse of ``scale_action``: a metric action to [-1, 1]^4 (not clipped)."""
    low, high = _space(action_space)
    a = np.asarray(action, dtype=np.float64).reshape(4)
    return 2.0 * (a - low) / (high - low) - 1.0


def pose_observation(pose: Any) -> np.ndarray:
    """The policy's observation of a 28-D pose (or (14, 2)): float32, clipped to the bed."""
    p = np.asarray(pose, dtype=np.float64).reshape(-1)
    if p.shape != (28,):
        raise ValueError(f"pose must have 28 values (14 joints x (x, y)), got {p.size}")
    if not np.all(np.isfinite(p)):
        raise ValueError("pose contains NaN or inf")
    return np.clip(p, OBS_LOW, OBS_HIGH).astype(np.float32)


# --- a cheap stand-in scene ----------------------------------------------------------------------


class PaperFoldScene:
    """An analytic stand-in for ``robe.sim.Scene``: a flat sheet that folds like paper.

    For tests and benchmarks of everything but the physics (``BeddingEnv(scene_factory=
    PaperFoldScene)``). The blanket is the simulator's default vertex grid (1.25 m x 1.70 m,
    28 x 38, centred at y = 0.2), flat just above the mattress; the pose is
    ``DEFAULT_POSE`` plus N(0, 1 cm) noise drawn from ``seed``. A pick at g and place at r
    folds the sheet along the perpendicular bisector of g -> r: every vertex on g's side is
    mirrored across it (so the grasped vertex lands on r). Same attributes as a ``Scene``
    where the env needs them: ``pose``, ``body``, ``cloth``, ``apply``, ``grasp_vertex``,
    ``close`` and the context manager.
    """

    def __init__(self, seed: int = 0, *, nx: int = 28, ny: int = 38, noise: float = 0.01):
        rng = np.random.default_rng(seed)
        self.seed = seed
        self._pose = DEFAULT_POSE + rng.normal(0.0, noise, size=28)
        xs = np.linspace(-0.625, 0.625, nx)
        ys = np.linspace(0.2 - 0.85, 0.2 + 0.85, ny)
        gx, gy = np.meshgrid(xs, ys)
        self._cloth = np.stack([gx.ravel(), gy.ravel(), np.full(gx.size, BED_Z + 0.1)], axis=1)
        self.closed = False

    @property
    def pose(self) -> np.ndarray:
        return self._pose.copy()

    @property
    def body(self) -> np.ndarray:
        return np.array(DEFAULT_BODY)

    @property
    def cloth(self) -> np.ndarray:
        return self._cloth.copy()

    def grasp_vertex(self, grasp_xy: Any) -> int:
        d = np.linalg.norm(self._cloth[:, :2] - np.asarray(grasp_xy, dtype=float), axis=1)
        k = int(np.argmin(d))
        return k if d[k] < GRASP_RADIUS else -1

    def apply(self, action: Any):
        from robe.sim.scene import Outcome  # the simulator's result type, without pybullet

        a = check_action(action)
        vertex = self.grasp_vertex(a[:2])
        if vertex < 0:
            return Outcome(self.cloth, False, a, info={"reason": "no cloth within 2.8 cm"})
        g, r = self._cloth[vertex, :2], a[2:]
        final = self.cloth
        length = float(np.linalg.norm(g - r))
        if length > 1e-9:
            u = (g - r) / length
            side = (final[:, :2] - (g + r) / 2) @ u
            fold = side > 0
            final[fold, :2] -= 2 * side[fold, None] * u
            final[fold, 2] += 0.01  # the folded layer lies on top
        return Outcome(final, True, a, vertex)

    def close(self) -> None:
        self.closed = True

    def __enter__(self) -> PaperFoldScene:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


# --- the environment -----------------------------------------------------------------------------


@dataclass
class _Pooled:
    """One settled scene of the pool and everything about it that no action changes."""

    seed: int
    scene: Any
    obs: np.ndarray
    cloth: np.ndarray
    points: np.ndarray
    roles: Any
    target: np.ndarray
    head: np.ndarray
    covered_before: np.ndarray


def _target_index(target: str) -> int:
    if target not in TARGETS:
        raise ValueError(f"unknown target {target!r}; valid targets: {', '.join(TARGETS)}")
    return TARGETS.index(target)


def pool_seed_sequence(seed: int, target: str, slot: int, stream: int = 0):
    """The seed sequence of pool slot ``slot``: a function of (seed, target, stream, slot)."""
    return np.random.SeedSequence([int(seed), _target_index(target), int(stream), int(slot)])


class BeddingEnv(gym.Env):
    """One-step episodes: observe the 28-D pose, act once, get the objective O of ``target``.

    Observation: the pose as float32, joints' (x, y) within the mattress top (clipped there).
    Action: 4 values in [-1, 1], mapped linearly onto ``action_space_name``'s bounds (grasp
    x, grasp y, release x, release y). Reward: O (``robe.objective.objective``, ``reading``)
    with coverage on the voxelised 2D cloud before and after. ``terminated`` is True after
    the single step; another step needs a ``reset``.

    Scenes: the env holds a pool of ``pool_size`` settled scenes. Slot k's scene seed is
    drawn from ``pool_seed_sequence(seed, target, k, stream)`` (a slot whose settle explodes
    draws again from the same stream); scenes are built on first use, or all at once with
    ``build_pool``. ``reset`` picks a slot with the env's seeded RNG (``options={"scene": k}``
    picks slot k), and ``step`` applies the action to that scene by fork, which leaves the
    settled world untouched, so a slot gives the same outcome for the same action every time.

    An invalid grasp (no cloth vertex within 2.8 cm) moves nothing: the reward is the
    objective of the unchanged cloth (as the reference). A cloth that explodes during the
    action is scored the same way, with ``info["exploded"]`` set and a warning logged.

    ``scene_factory(seed) -> scene`` replaces ``robe.sim.make_scene(distribution, seed,
    sim_config)`` (e.g. ``PaperFoldScene`` for tests). ``close`` closes every pooled scene.
    """

    metadata: ClassVar[dict[str, Any]] = {"render_modes": []}

    def __init__(
        self,
        target: str,
        *,
        distribution: str = "training",
        action_space_name: str = "sim",
        pool_size: int = 16,
        seed: int = 0,
        stream: int = 0,
        scene_factory: SceneFactory | None = None,
        sim_config: Any = None,
        reading: str = DEFAULT_READING,
        cover_radius: float = COVER_RADIUS,
        voxel: float = 0.05,
        build: bool = False,
    ) -> None:
        super().__init__()
        _target_index(target)
        _space(action_space_name)
        if reading not in READINGS:
            raise ValueError(f"unknown reading {reading!r}; valid readings: {', '.join(READINGS)}")
        if int(pool_size) < 1:
            raise ValueError(f"pool_size must be at least 1, got {pool_size}")
        if scene_factory is None:
            from robe.sim import DISTRIBUTIONS, make_scene

            if distribution not in DISTRIBUTIONS:
                raise ValueError(
                    f"unknown distribution {distribution!r}; "
                    f"choose one of {', '.join(DISTRIBUTIONS)}"
                )

            def scene_factory(scene_seed: int) -> Any:
                return make_scene(distribution, scene_seed, sim_config)

        self.target = target
        self.distribution = distribution
        self.action_space_name = action_space_name
        self.pool_size = int(pool_size)
        self.base_seed = int(seed)
        self.stream = int(stream)
        self.reading = reading
        self.cover_radius = float(cover_radius)
        self.voxel = float(voxel)
        self._factory = scene_factory
        self._pool: list[_Pooled | None] = [None] * self.pool_size
        self._current: int | None = None
        self.observation_space = gym.spaces.Box(OBS_LOW, OBS_HIGH, dtype=np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(4,), dtype=np.float32)
        if build:
            self.build_pool()

    # -- the pool ---------------------------------------------------------------------------------
    def build_pool(self) -> None:
        """Build and settle every scene of the pool now (~2 s each with the simulator)."""
        for k in range(self.pool_size):
            self._entry(k)

    @property
    def scene_seeds(self) -> list[int | None]:
        """The scene seed of each pool slot; None for slots not built yet."""
        return [None if p is None else p.seed for p in self._pool]

    def _entry(self, k: int) -> _Pooled:
        pooled = self._pool[k]
        if pooled is None:
            pooled = self._pool[k] = self._build(k)
        return pooled

    def _build(self, k: int) -> _Pooled:
        from robe.sim.scene import ClothExplodedError

        rng = np.random.default_rng(pool_seed_sequence(self.base_seed, self.target, k, self.stream))
        for _ in range(MAX_SCENE_ATTEMPTS):
            scene_seed = int(rng.integers(0, 2**31 - 1))
            t0 = time.perf_counter()
            try:
                scene = self._factory(scene_seed)
            except ClothExplodedError as err:
                log.warning(
                    "pool slot %d: scene %d exploded while settling: %s", k, scene_seed, err
                )
                continue
            log.debug(
                "pool slot %d: scene %d ready in %.1f s", k, scene_seed, time.perf_counter() - t0
            )
            return self._describe(scene_seed, scene)
        raise RuntimeError(f"pool slot {k}: {MAX_SCENE_ATTEMPTS} scenes exploded while settling")

    def _describe(self, scene_seed: int, scene: Any) -> _Pooled:
        pose = np.asarray(scene.pose, dtype=np.float64)
        cloth = np.asarray(scene.cloth, dtype=np.float64)
        bp = body_points(pose, np.asarray(scene.body, dtype=np.float64))
        initial = process_cloud(cloth, voxel=self.voxel).initial
        return _Pooled(
            seed=scene_seed,
            scene=scene,
            obs=pose_observation(pose),
            cloth=cloth,
            points=bp.points,
            roles=_point_roles(bp.points, bp.segments, self.target),
            target=target_mask(self.target, bp.segments),
            head=head_mask(bp.segments),
            covered_before=covered(bp.points, initial, self.cover_radius),
        )

    # -- gymnasium API ----------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if options and "scene" in options:
            k = int(options["scene"])
            if not 0 <= k < self.pool_size:
                raise ValueError(f"scene must be a pool slot in [0, {self.pool_size}), got {k}")
        else:
            k = int(self.np_random.integers(self.pool_size))
        pooled = self._entry(k)
        self._current = k
        return pooled.obs.copy(), {"scene": k, "scene_seed": pooled.seed}

    def step(self, action: Any):
        if self._current is None:
            raise RuntimeError("the episode is over (one step each): call reset() first")
        k, self._current = self._current, None
        pooled = self._entry(k)
        metric = scale_action(action, self.action_space_name)
        final, valid, exploded = self._simulate(pooled, metric)
        info = self._score(pooled, metric, final)
        info.update(scene=k, scene_seed=pooled.seed, grasp_valid=valid, exploded=exploded)
        return pooled.obs.copy(), info.pop("reward"), True, False, info

    def _simulate(self, pooled: _Pooled, metric: np.ndarray) -> tuple[np.ndarray, bool, bool]:
        """(final full-resolution cloth, grasp valid, exploded) of one action on a pooled scene."""
        from robe.sim.scene import ClothExplodedError

        try:
            outcome = pooled.scene.apply(metric)
        except ClothExplodedError as err:
            log.warning("scene %d exploded under action %s: %s", pooled.seed, metric.round(3), err)
            return pooled.cloth, False, True
        if not outcome.grasp_valid:  # nothing moves, whatever the scene reports
            return pooled.cloth, False, False
        return np.asarray(outcome.cloth, dtype=np.float64), True, False

    def _score(self, pooled: _Pooled, metric: np.ndarray, final: np.ndarray) -> dict[str, Any]:
        """Reward, objective terms and F-score of ``final`` (full cloth) on a pooled scene."""
        after_2d = process_cloud(pooled.cloth, final, voxel=self.voxel).final
        after = covered(pooled.points, after_2d, self.cover_radius)
        terms = objective(
            pooled.points,
            pooled.roles,
            self.target,
            pooled.covered_before,
            after,
            metric,
            reading=self.reading,
        )
        fs = f_score(pooled.target, pooled.covered_before, after, pooled.head)
        return {
            "reward": float(terms.total),
            "f1": float(fs.f1),
            "action": metric.copy(),
            "o_target": float(terms.target),
            "o_nontarget": float(terms.nontarget),
            "o_head": float(terms.head),
            "o_distance": float(terms.distance),
            "tp": int(fs.tp),
            "fn": int(fs.fn),
            "fp": float(fs.fp),
        }

    def close(self) -> None:
        for k, pooled in enumerate(self._pool):
            if pooled is not None:
                pooled.scene.close()
                self._pool[k] = None
        self._current = None
        super().close()


# --- training ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class PPOConfig:
    """One PPO policy's training run. Defaults: a workstation budget; paper: 1e6 timesteps.

    ``n_steps`` is PPO's rollout length per environment; the rollout (``n_steps * n_envs``)
    must be a multiple of ``batch_size``. With one-step episodes the discount and GAE do not
    matter (every step is terminal: the advantage is r - V(s)), so they are not settings.
    ``torch_threads`` (1: the simulator needs the cores; None leaves torch's setting alone)
    applies during training only.
    """

    timesteps: int = 2000
    n_steps: int = 250
    batch_size: int = 50
    n_epochs: int = 10
    learning_rate: float = 3e-4
    ent_coef: float = 0.0
    clip_range: float = 0.2
    net_arch: tuple[int, ...] = (100, 100)
    activation: str = "tanh"
    pool_size: int = 16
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
        _space(self.action_space)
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


def _activation(name: str):
    import torch.nn as nn

    return {"tanh": nn.Tanh, "relu": nn.ReLU}[name]


def _spaces() -> tuple[gym.spaces.Box, gym.spaces.Box]:
    obs = gym.spaces.Box(OBS_LOW, OBS_HIGH, dtype=np.float32)
    act = gym.spaces.Box(-1.0, 1.0, shape=(4,), dtype=np.float32)
    return obs, act


_TRAIN_KEYS = {
    "train/policy_gradient_loss": "policy_loss",
    "train/value_loss": "value_loss",
    "train/entropy_loss": "entropy_loss",
    "train/approx_kl": "approx_kl",
    "train/clip_fraction": "clip_fraction",
    "train/explained_variance": "explained_variance",
    "train/std": "action_std",
}


def _make_callback(total: int, target: str, on_update: UpdateHook | None, history: list):
    from stable_baselines3.common.callbacks import BaseCallback

    class ReportUpdates(BaseCallback):
        """Collects each rollout's rewards and F-scores; reports after the update that follows."""

        def _on_training_start(self) -> None:
            self._t0 = time.perf_counter()
            self._rewards: list[float] = []
            self._f1: list[float] = []
            self._valid: list[bool] = []
            self._pending: dict[str, Any] | None = None

        def _on_rollout_start(self) -> None:
            self._flush()

        def _on_step(self) -> bool:
            for info in self.locals["infos"]:
                if "f1" in info:
                    self._f1.append(float(info["f1"]))
                    self._valid.append(bool(info["grasp_valid"]))
            self._rewards.extend(float(r) for r in np.asarray(self.locals["rewards"]).ravel())
            return True

        def _on_rollout_end(self) -> None:
            self._pending = {
                "timesteps": int(self.num_timesteps),
                "episodes": len(self._rewards),
                "mean_reward": float(np.mean(self._rewards)) if self._rewards else math.nan,
                "max_reward": float(np.max(self._rewards)) if self._rewards else math.nan,
                "mean_f1": float(np.mean(self._f1)) if self._f1 else math.nan,
                "grasp_valid_rate": float(np.mean(self._valid)) if self._valid else math.nan,
            }
            self._rewards, self._f1, self._valid = [], [], []

        def _on_training_end(self) -> None:
            self._flush()

        def _flush(self) -> None:
            if self._pending is None:
                return
            stats, self._pending = self._pending, None
            logged = self.model.logger.name_to_value
            stats.update({v: float(logged[k]) for k, v in _TRAIN_KEYS.items() if k in logged})
            elapsed = time.perf_counter() - self._t0
            stats["updates"] = len(history) + 1
            stats["elapsed_s"] = elapsed
            history.append(stats)
            done = stats["timesteps"]
            left = elapsed / max(done, 1) * max(total - done, 0)
            log.info(
                "ppo %s: %d/%d timesteps, mean reward %.1f, mean F1 %.3f, valid grasps %.0f%%, "
                "%.2f s/step, ~%.0f s left",
                target,
                done,
                total,
                stats["mean_reward"],
                stats["mean_f1"],
                100 * stats["grasp_valid_rate"],
                elapsed / max(done, 1),
                left,
            )
            if on_update is not None:
                on_update(dict(stats))

    return ReportUpdates()


def _write_atomic(obj: Any, path: Path) -> None:
    import torch

    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        torch.save(obj, tmp)
        tmp.replace(path)
    finally:
        tmp.unlink(missing_ok=True)


def train_policy(
    target: str,
    cfg: PPOConfig,
    out_path: str | Path,
    on_update: UpdateHook | None = None,
    *,
    scene_factory: SceneFactory | None = None,
    sim_config: Any = None,
) -> dict[str, Any]:
    """Train the PPO policy of ``target``; save it to ``out_path``; return a summary.

    ``on_update(stats)`` is called after every PPO update with the rollout's ``timesteps``
    (so far), ``mean_reward``, ``max_reward``, ``mean_f1``, ``grasp_valid_rate``,
    ``episodes`` and the update's losses (``policy_loss``, ``value_loss``, ``approx_kl``,
    ...). The summary has the path, the config, the history of those stats and the time.
    ``scene_factory`` / ``sim_config`` go to each ``BeddingEnv``; with ``n_envs`` > 1 each
    environment runs in its own forked subprocess with its own pool (stream = its index).
    """
    import stable_baselines3
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    _target_index(target)
    out = Path(out_path)

    def env_fn(stream: int) -> Callable[[], BeddingEnv]:
        def make() -> BeddingEnv:
            return BeddingEnv(
                target,
                distribution=cfg.distribution,
                action_space_name=cfg.action_space,
                pool_size=cfg.pool_size,
                seed=cfg.seed,
                stream=stream,
                scene_factory=scene_factory,
                sim_config=sim_config,
                reading=cfg.reading,
            )

        return make

    threads = torch.get_num_threads()
    if cfg.torch_threads is not None:
        torch.set_num_threads(cfg.torch_threads)
    fns = [env_fn(i) for i in range(cfg.n_envs)]
    venv = SubprocVecEnv(fns, start_method="fork") if cfg.n_envs > 1 else DummyVecEnv(fns)
    history: list[dict[str, Any]] = []
    t0 = time.perf_counter()
    try:
        model = PPO(
            "MlpPolicy",
            venv,
            learning_rate=cfg.learning_rate,
            n_steps=cfg.n_steps,
            batch_size=cfg.batch_size,
            n_epochs=cfg.n_epochs,
            ent_coef=cfg.ent_coef,
            clip_range=cfg.clip_range,
            policy_kwargs={
                "net_arch": list(cfg.net_arch),
                "activation_fn": _activation(cfg.activation),
            },
            seed=cfg.seed,
            device=cfg.device,
            verbose=0,
        )
        model.learn(
            total_timesteps=cfg.timesteps,
            callback=_make_callback(cfg.timesteps, target, on_update, history),
        )
        seconds = time.perf_counter() - t0
        meta = {
            "format": POLICY_FORMAT,
            "target": target,
            "action_space": cfg.action_space,
            "config": cfg.as_dict(),
            "timesteps": int(model.num_timesteps),
            "seconds": seconds,
            "history": history,
            "versions": {
                "stable_baselines3": stable_baselines3.__version__,
                "torch": torch.__version__,
            },
        }
        state = {k: v.detach().cpu().clone() for k, v in model.policy.state_dict().items()}
        _write_atomic({"format": POLICY_FORMAT, "meta": json.dumps(meta), "state_dict": state}, out)
    finally:
        venv.close()
        torch.set_num_threads(threads)
    log.info("ppo %s: %d timesteps in %.0f s, saved %s", target, meta["timesteps"], seconds, out)
    return {
        "path": str(out),
        "target": target,
        "timesteps": meta["timesteps"],
        "seconds": seconds,
        "config": cfg.as_dict(),
        "history": history,
    }


# --- using a trained policy ----------------------------------------------------------------------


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
    obs_space, act_space = _spaces()
    policy = ActorCriticPolicy(
        obs_space,
        act_space,
        lambda _: 0.0,
        net_arch=list(cfg.net_arch),
        activation_fn=_activation(cfg.activation),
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
    _space(action_space)
    if action_space != actor.action_space:
        raise ValueError(
            f"this policy was trained in action space {actor.action_space!r}, not "
            f"{action_space!r}: PPO needs a policy trained in that space"
        )
    return actor.action(pose)
