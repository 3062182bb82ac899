"""Where the blanket starts: a scene's placement record, drawn by ``robe.sim.distributions``
and used by ``robe.sim.scene`` to lay the cloth out before the drop. Below both, so that
neither imports the other for it."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class BlanketPlacement:
    """Where the flat blanket starts before the drop (offsets in metres, yaw in radians)."""

    dx: float = 0.0
    dy: float = 0.0
    yaw: float = 0.0
