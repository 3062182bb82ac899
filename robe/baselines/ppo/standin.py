"""A cheap analytic stand-in for a simulated scene, for tests and benchmarks of PPO."""

from __future__ import annotations

from typing import Any

import numpy as np

from robe.geometry.bed import BED_Z, check_action
from robe.geometry.blanket import grasp_point, grid_surface
from robe.geometry.pose import DEFAULT_BODY, DEFAULT_POSE


class PaperFoldScene:
    """An analytic stand-in for ``robe.sim.Scene``: a flat sheet that folds like paper.

    For tests and benchmarks of everything but the physics (``BeddingEnv(scene_factory=
    PaperFoldScene)``). The blanket is the simulator's default vertex grid (1.25 m x 1.70 m,
    28 x 38, centred at y = 0.2), flat just above the mattress; the pose is
    ``DEFAULT_POSE`` plus N(0, 1 cm) noise drawn from ``seed``. A pick at g and place at r
    folds the sheet along the perpendicular bisector of g -> r: every vertex on g's side is
    mirrored across it (so the grasped vertex lands on r). Same attributes as a ``Scene``
    where the env needs them: ``pose``, ``body``, ``cloth``, ``surface``, ``apply``,
    ``grasp_point``, ``close`` and the context manager.
    """

    def __init__(self, seed: int = 0, *, nx: int = 28, ny: int = 38, noise: float = 0.01):
        rng = np.random.default_rng(seed)
        self.seed = seed
        self._pose = DEFAULT_POSE + rng.normal(0.0, noise, size=28)
        xs = np.linspace(-0.625, 0.625, nx)
        ys = np.linspace(0.2 - 0.85, 0.2 + 0.85, ny)
        gx, gy = np.meshgrid(xs, ys)
        self._cloth = np.stack([gx.ravel(), gy.ravel(), np.full(gx.size, BED_Z + 0.1)], axis=1)
        self._samples = grid_surface(nx, ny, 1.25, 1.70)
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

    @property
    def samples(self):
        return self._samples

    @property
    def surface(self) -> np.ndarray:
        return self._samples.points(self._cloth)

    def grasp_point(self, grasp_xy: Any) -> np.ndarray | None:
        surface = self.surface
        k = grasp_point(surface, grasp_xy)
        return None if k < 0 else surface[k]

    def apply(self, action: Any):
        from robe.sim.scene import Outcome  # the simulator's result type

        a = check_action(action)
        point = self.grasp_point(a[:2])
        if point is None:
            return Outcome(self.cloth, False, a, info={"reason": "no cloth under the grasp"})
        g, r = point[:2], a[2:]
        final = self.cloth
        length = float(np.linalg.norm(g - r))
        if length > 1e-9:
            u = (g - r) / length
            side = (final[:, :2] - (g + r) / 2) @ u
            fold = side > 0
            final[fold, :2] -= 2 * side[fold, None] * u
            final[fold, 2] += 0.01  # the folded layer lies on top
        return Outcome(final, True, a, point)

    def close(self) -> None:
        self.closed = True

    def __enter__(self) -> PaperFoldScene:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
