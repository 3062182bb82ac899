"""The PyBullet bedding simulator: a person in a hospital bed under a blanket."""

from robe.bed import ACTION_HIGH, ACTION_LOW, GRASP_RADIUS, InvalidActionError
from robe.sim.distributions import DISTRIBUTIONS, UnknownDistributionError, make_scene
from robe.sim.scene import ClothExplodedError, Outcome, Scene, SimulationError
from robe.sim.settings import DEFAULT, PRESETS, REFERENCE, SimSettings

__all__ = [
    "ACTION_HIGH",
    "ACTION_LOW",
    "DEFAULT",
    "DISTRIBUTIONS",
    "GRASP_RADIUS",
    "PRESETS",
    "REFERENCE",
    "ClothExplodedError",
    "InvalidActionError",
    "Outcome",
    "Scene",
    "SimSettings",
    "SimulationError",
    "UnknownDistributionError",
    "make_scene",
]
