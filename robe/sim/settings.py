"""Physics and manipulation settings of the bedding simulator, with named presets."""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields, replace
from typing import Any


@dataclass(frozen=True)
class SimSettings:
    """Everything that decides how a rollout is simulated (metres, seconds, kilograms).

    ``DEFAULT`` is tuned for speed at >= 1000 vertices with the behaviour tests holding;
    ``REFERENCE`` reproduces the authors' reference code's settings for comparison.
    """

    # Blanket: a regular grid mesh of nx x ny vertices over width (x) x length (y).
    cloth_nx: int = 28
    cloth_ny: int = 38
    cloth_width: float = 1.25
    cloth_length: float = 1.70
    cloth_mass: float = 0.15
    elastic_stiffness: float = 1.0
    damping_stiffness: float = 0.0
    bending_stiffness: float = 0.0
    bending_springs: bool = True
    friction: float = 0.5
    # Largest spacing (m) of the fixed surface points the planner observes.
    surface_spacing: float = 0.02
    collision_margin: float = 0.006
    self_collision: bool = False
    # Drop: the blanket starts flat, centred at (0, center_y), drop_clearance above the
    # person's highest point (a short fall settles sooner), or at drop_z when that is > 0.
    drop_clearance: float = 0.05
    drop_z: float = 0.0
    center_y: float = 0.2
    # Solver.
    timestep: float = 1.0 / 120.0
    substeps: int = 1
    solver_iterations: int = 4
    # Settling: stop once the fastest vertex is slower than settle_speed (checked every
    # settle_check steps), never before settle_min_s nor after settle_max_s of sim time.
    settle_speed: float = 0.05
    settle_check: int = 10
    settle_min_s: float = 0.5
    settle_max_s: float = 0.8
    release_settle_min_s: float = 0.25
    release_settle_max_s: float = 0.5
    # Manipulation: kinematic gripper sphere anchored to the nearest vertices.
    anchor_count: int = 4
    lift_height: float = 0.40
    lift_speed: float = 1.5
    move_speed: float = 1.5
    hold_s: float = 0.05
    # A vertex faster than this, or any NaN, means the cloth exploded.
    explode_speed: float = 30.0

    def with_overrides(self, overrides: dict[str, Any] | None) -> SimSettings:
        """A copy with ``overrides`` applied; unknown keys raise ``ValueError``."""
        if not overrides:
            return self
        known = {f.name: f.type for f in fields(self)}
        unknown = sorted(set(overrides) - set(known))
        if unknown:
            raise ValueError(f"unknown simulator settings: {', '.join(unknown)}")
        values = {}
        for key, value in overrides.items():
            current = getattr(self, key)
            try:
                values[key] = type(current)(value)
            except (TypeError, ValueError) as err:
                raise ValueError(f"simulator setting {key}={value!r} is not a number") from err
        return replace(self, **values)

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)

    @property
    def vertices(self) -> int:
        return self.cloth_nx * self.cloth_ny


DEFAULT = SimSettings()

#: The reference code's settings: ~2072 vertices, dt 0.01 s in 4 substeps,
#: 4 solver iterations, damping 0.0005, self-collision on, dropped from z = 1.5 for 1 s,
#: moved 5 mm per 0.01 s step, 20 steps of hold and 50 of settle after release.
REFERENCE = SimSettings(
    cloth_nx=37,
    cloth_ny=56,
    damping_stiffness=0.0005,
    self_collision=True,
    drop_z=1.5,
    timestep=0.01,
    substeps=4,
    solver_iterations=4,
    settle_speed=0.0,  # never "at rest": fixed step counts as the reference
    settle_min_s=1.0,
    settle_max_s=1.0,
    release_settle_min_s=0.5,
    release_settle_max_s=0.5,
    lift_speed=0.5,
    move_speed=0.5,
    hold_s=0.2,
)

PRESETS = {"default": DEFAULT, "reference": REFERENCE}
