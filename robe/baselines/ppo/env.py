"""The simulator as a gymnasium environment for PPO: one-step episodes over pooled scenes.

Each policy maps the 28-D pose (the observation) to one pick-and-place (the action) and is
trained in one-step episodes of the simulator, with the planning objective O of its target
as the reward. The paper writes the reward as ``-O``; its printed O mixes signs, and ours
(``robe.geometry.objective``) is already a reward (maximised, best 100), so the reward is
``+O``. Coverage is scored as the evaluation scores it (``robe.geometry.outcome``).

What it costs (``bench/ppo.py``; see docs/baselines.md for the figures): one env step is one
simulated pick-and-place on a settled scene reused by fork, so no settle is paid per step; a
settle is paid once per pooled scene. PPO's own bookkeeping and update are a fraction of a
percent of the time. Each pooled scene holds a live PyBullet world (~40 MB at the default
settings).
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np

from robe.baselines.ppo.spaces import pose_observation, spaces
from robe.geometry.bed import action_space_bounds, scale_action
from robe.geometry.body import TARGETS
from robe.geometry.objective import COVER_RADIUS, DEFAULT_READING, READINGS
from robe.geometry.outcome import Scorer

log = logging.getLogger(__name__)

#: Attempts at settling a pooled scene before giving up (a settle can explode, rarely).
MAX_SCENE_ATTEMPTS = 10

SceneFactory = Callable[[int], Any]


@dataclass
class _Pooled:
    """One settled scene of the pool and everything about it that no action changes."""

    seed: int
    scene: Any
    obs: np.ndarray
    cloth: np.ndarray
    scorer: Scorer


def _target_index(target: str) -> int:
    if target not in TARGETS:
        raise ValueError(f"unknown target {target!r}; valid targets: {', '.join(TARGETS)}")
    return TARGETS.index(target)


def check_episode(target: str, action_space_name: str, reading: str) -> None:
    """``ValueError`` for an unknown target, action space or objective reading."""
    _target_index(target)
    action_space_bounds(action_space_name)
    if reading not in READINGS:
        raise ValueError(f"unknown reading {reading!r}; valid readings: {', '.join(READINGS)}")


def pick_slot(env: gym.Env, options: dict | None, pool_size: int) -> int:
    """The pool slot a ``reset`` starts from: ``options["scene"]``, or one drawn with the
    env's seeded RNG."""
    if options and "scene" in options:
        k = int(options["scene"])
        if not 0 <= k < pool_size:
            raise ValueError(f"scene must be a pool slot in [0, {pool_size}), got {k}")
        return k
    return int(env.np_random.integers(pool_size))


def pool_seed_sequence(seed: int, slot: int, stream: int = 0):
    """The seed sequence of pool slot ``slot``: a function of (seed, stream, slot). Not of
    the target: every target's policy trains on the same scenes, so the first rollout's
    simulations can be shared (``robe.baselines.ppo.outcomes``)."""
    return np.random.SeedSequence([int(seed), int(stream), int(slot)])


class BeddingEnv(gym.Env):
    """One-step episodes: observe the 28-D pose, act once, get the objective O of ``target``.

    Observation: the pose as float32, joints' (x, y) within the mattress top (clipped there).
    Action: 4 values in [-1, 1], mapped linearly onto ``action_space_name``'s bounds (grasp
    x, grasp y, release x, release y). Reward: O (``robe.geometry.objective``, ``reading``)
    with coverage on the voxelised 2D cloud before and after. ``terminated`` is True after
    the single step; another step needs a ``reset``.

    Scenes: the env holds a pool of ``pool_size`` settled scenes. Slot k's scene seed is
    drawn from ``pool_seed_sequence(seed, k, stream)`` (a slot whose settle explodes
    draws again from the same stream); scenes are built on first use, or all at once with
    ``build_pool``. ``reset`` picks a slot with the env's seeded RNG (``options={"scene": k}``
    picks slot k), and ``step`` applies the action to that scene by fork, which leaves the
    settled world untouched, so a slot gives the same outcome for the same action every time.

    An invalid grasp (no cloth vertex within 2.8 cm) moves nothing: the reward is the
    objective of the unchanged cloth (as the reference). A cloth that explodes during the
    action is scored the same way, with ``info["exploded"]`` set and a warning logged.

    ``scene_factory(seed) -> scene`` replaces ``robe.sim.make_scene(distribution, seed,
    sim_config)`` (e.g. ``PaperFoldScene`` for tests). ``close`` closes every pooled scene.
    ``outcomes`` (``robe.baselines.ppo.outcomes.Outcomes``): a step whose (scene, action) it
    holds is read from it instead of simulated; a simulated step is added if it records.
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
        outcomes: Any = None,
    ) -> None:
        super().__init__()
        check_episode(target, action_space_name, reading)
        if int(pool_size) < 1:
            raise ValueError(f"pool_size must be at least 1, got {pool_size}")
        if scene_factory is None:
            from robe.sim.distributions import DISTRIBUTIONS, make_scene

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
        self.outcomes = outcomes
        self._pool: list[_Pooled | None] = [None] * self.pool_size
        self._current: int | None = None
        self.observation_space, self.action_space = spaces()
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

        rng = np.random.default_rng(pool_seed_sequence(self.base_seed, k, self.stream))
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
        # Scored on the blanket's surface points, as the evaluation scores every method.
        scorer = Scorer(
            np.asarray(scene.surface, dtype=np.float64),
            pose,
            np.asarray(scene.body, dtype=np.float64),
            self.target,
            voxel=self.voxel,
            cover_radius=self.cover_radius,
            reading=self.reading,
        )
        return _Pooled(
            seed=scene_seed, scene=scene, obs=pose_observation(pose), cloth=cloth, scorer=scorer
        )

    # -- gymnasium API ----------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        k = pick_slot(self, options, self.pool_size)
        pooled = self._entry(k)
        self._current = k
        return pooled.obs.copy(), {"scene": k, "scene_seed": pooled.seed}

    def step(self, action: Any):
        if self._current is None:
            raise RuntimeError("the episode is over (one step each): call reset() first")
        k, self._current = self._current, None
        pooled = self._entry(k)
        metric = scale_action(action, self.action_space_name)
        final, valid, exploded, simulated = self._outcome(pooled, metric)
        info = self._score(pooled, metric, final)
        info.update(
            scene=k,
            scene_seed=pooled.seed,
            grasp_valid=valid,
            exploded=exploded,
            simulated=simulated,
        )
        return pooled.obs.copy(), info.pop("reward"), True, False, info

    def _outcome(self, pooled: _Pooled, metric: np.ndarray) -> tuple[np.ndarray, bool, bool, bool]:
        """``_simulate``'s result, read from ``outcomes`` where they hold it, and whether it
        was simulated (the training log times its pace on those steps alone)."""
        kept = None if self.outcomes is None else self.outcomes.get(pooled.seed, metric)
        if kept is not None:
            return (*kept, False)
        final, valid, exploded = self._simulate(pooled, metric)
        if self.outcomes is not None and self.outcomes.record:
            self.outcomes.put(pooled.seed, metric, final, valid, exploded)
        return final, valid, exploded, True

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
        """Reward, objective terms and F-score of ``final`` (mesh vertices) on a pooled scene."""
        out = pooled.scorer.score(pooled.scene.samples.points(final), metric)
        terms = out.terms
        return {
            "reward": float(terms.total),
            "f1": out.f1,
            "action": metric.copy(),
            "o_target": float(terms.target),
            "o_nontarget": float(terms.nontarget),
            "o_head": float(terms.head),
            "o_distance": float(terms.distance),
            "tp": out.tp,
            "fn": out.fn,
            "fp": out.fp,
        }

    def close(self) -> None:
        for k, pooled in enumerate(self._pool):
            if pooled is not None:
                pooled.scene.close()
                self._pool[k] = None
        self._current = None
        super().close()
