"""The five scene distributions of the paper's evaluation, as named presets.

Every scene draws the same random quantities in the same order from
``numpy.random.default_rng(seed)`` whatever the distribution, and each distribution uses
only the draws it varies. So seed s of "combo" has the joint noise of seed s of "training":
paired comparisons across distributions differ only in what the distribution changes.

Body shape without SMPL-X (its model files are licence-gated): the paper fits capsules to
SMPL-X bodies with 10 shape parameters beta ~ U(0, 4) and a random sex. We sample the
capsule sizes directly, spanning a comparable range of bodies:

- sex ~ Bernoulli(0.5); a female body has lengths x 0.93 and torso radii x 0.95;
- a stature factor ~ U(0.90, 1.10) scales every segment length;
- a girth factor ~ U(0.85, 1.45) scales every radius (beta >= 0 only grows SMPL-X bodies
  from the mean, hence the skew toward larger girths);
- every length and radius then gets its own independent factor ~ U(0.93, 1.07).
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import TYPE_CHECKING

import numpy as np

from robe.sim.human import BodyShape, JointAngles, lay_out
from robe.sim.placement import BlanketPlacement
from robe.sim.settings import DEFAULT, SimSettings

if TYPE_CHECKING:
    from robe.sim.scene import Scene

#: Names in the order of the paper's Table I.
DISTRIBUTIONS = ("training", "body", "pose", "blanket", "combo")

#: Small noise on every joint (radians), as the reference's U(-0.2, 0.2).
JOINT_NOISE = 0.2
#: In-plane flexion limits (radians) of elbows and knees in our planar body model; the pose
#: distribution samples a flexion in (limit_min + 1, limit_max - 1) as the paper does.
ELBOW_LIMITS = (-1.0, 3.0)  # 0 = straight, 2 = forearm across the belly
KNEE_LIMITS = (-1.0, 2.4)
#: Blanket start variation of the blanket distribution.
BLANKET_DX = (-0.02, 0.02)
BLANKET_DY = (-0.25, 0.05)
BLANKET_YAW = (-np.pi / 4, np.pi / 4)


@dataclass(frozen=True)
class Variation:
    """Which factors a distribution varies beyond the small joint noise."""

    body: bool = False
    pose: bool = False
    blanket: bool = False


VARIATIONS = {
    "training": Variation(),
    "body": Variation(body=True),
    "pose": Variation(pose=True),
    "blanket": Variation(blanket=True),
    "combo": Variation(body=True, pose=True, blanket=True),
}


class UnknownDistributionError(ValueError):
    """A distribution name that is not one of ``DISTRIBUTIONS``."""


def variation(distribution: str) -> Variation:
    try:
        return VARIATIONS[distribution]
    except KeyError:
        raise UnknownDistributionError(
            f"unknown distribution {distribution!r}; choose one of {', '.join(DISTRIBUTIONS)}"
        ) from None


def sample_shape(rng: np.random.Generator) -> BodyShape:
    """A random body from the documented distribution of segment sizes (module docstring)."""
    base = BodyShape()
    female = rng.random() < 0.5
    stature = rng.uniform(0.90, 1.10) * (0.93 if female else 1.0)
    girth = rng.uniform(0.85, 1.45)
    names = [f.name for f in fields(BodyShape)]
    jitter = rng.uniform(0.93, 1.07, size=len(names))
    values = {}
    for name, j in zip(names, jitter, strict=True):
        v = getattr(base, name) * j
        if name.endswith("_length"):
            v *= stature
        else:
            v *= girth * (
                0.95 if female and name in ("upper_chest_radius", "waist_radius") else 1.0
            )
        values[name] = float(v)
    return replace(base, **values)


def sample_scene_parameters(distribution: str, seed: int):
    """The (shape, joint angles, blanket placement) of scene ``seed`` of ``distribution``."""
    var = variation(distribution)
    rng = np.random.default_rng(seed)
    noise = rng.uniform(-JOINT_NOISE, JOINT_NOISE, size=len(JointAngles.names()))
    drawn_shape = sample_shape(rng)
    elbow = rng.uniform(ELBOW_LIMITS[0] + 1, ELBOW_LIMITS[1] - 1, size=2)
    knee = rng.uniform(KNEE_LIMITS[0] + 1, KNEE_LIMITS[1] - 1, size=2)
    blanket = (rng.uniform(*BLANKET_DX), rng.uniform(*BLANKET_DY), rng.uniform(*BLANKET_YAW))

    angles = dict(zip(JointAngles.names(), noise.tolist(), strict=True))
    # Flexion never bends a joint backwards past straight in the neutral distribution.
    for joint in ("right_elbow", "left_elbow", "right_knee", "left_knee"):
        angles[joint] = abs(angles[joint])
    if var.pose:
        angles["right_elbow"] += elbow[0]
        angles["left_elbow"] += elbow[1]
        angles["right_knee"] += knee[0]
        angles["left_knee"] += knee[1]
        # A bent knee rolls the thigh outward (a supine "frog-leg"), keeping feet apart.
        angles["right_hip"] += 0.5 * knee[0]
        angles["left_hip"] += 0.5 * knee[1]
    shape = drawn_shape if var.body else BodyShape()
    placement = BlanketPlacement(*blanket) if var.blanket else BlanketPlacement()
    return shape, JointAngles(**angles), placement


def make_scene(
    distribution: str,
    seed: int,
    config: SimSettings | dict | None = None,
    cloth: np.ndarray | None = None,
) -> Scene:
    """Build and settle scene ``seed`` of ``distribution``; with ``cloth`` (a settled scene's
    vertices, e.g. from ``robe.evaluation.scenes``), rebuild it with the blanket there.

    ``config`` is a ``SimSettings`` or a dict of overrides of the default settings.
    """
    from robe.sim.scene import Scene  # pybullet, only when a scene is built

    settings = config if isinstance(config, SimSettings) else DEFAULT.with_overrides(config)
    if not isinstance(seed, int | np.integer) or isinstance(seed, bool) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    shape, angles, placement = sample_scene_parameters(distribution, int(seed))
    person = lay_out(shape, angles)
    return Scene(
        person, placement, settings, distribution=distribution, seed=int(seed), cloth=cloth
    )
