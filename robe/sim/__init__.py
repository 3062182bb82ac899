"""The PyBullet bedding simulator: a person in a hospital bed under a blanket.

Names are loaded on first use, so that ``robe.sim.DISTRIBUTIONS`` and the settings can be
read without importing pybullet.
"""

from __future__ import annotations

import importlib

_EXPORTS = {
    "DISTRIBUTIONS": "robe.sim.distributions",
    "UnknownDistributionError": "robe.sim.distributions",
    "make_scene": "robe.sim.distributions",
    "ClothExplodedError": "robe.sim.scene",
    "Outcome": "robe.sim.scene",
    "Scene": "robe.sim.scene",
    "SimulationError": "robe.sim.scene",
    "DEFAULT": "robe.sim.settings",
    "PRESETS": "robe.sim.settings",
    "REFERENCE": "robe.sim.settings",
    "SimSettings": "robe.sim.settings",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'robe.sim' has no attribute {name!r}")
