"""A capsulized person lying supine on the mattress, built from 9 body measurements.

The person is laid out analytically instead of being dropped and settled: every capsule
rests on the mattress top (its lowest point at z = BED_Z), so there is no interpenetration
by construction, the result is exactly reproducible, and no physics time is spent on it.
Joint angles are in the bed plane (yaw about z), which is what the 2D pose observes.

Bed frame: x across the bed (the person's right side at +x), y along it (head at -y), z up.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from robe.geometry.bed import BED_Z
from robe.geometry.pose import JOINTS, MEASUREMENTS  # the observation's orders, defined once


@dataclass(frozen=True)
class BodyShape:
    """Segment radii and lengths in metres (defaults: the reference's capsule model).

    Lengths are joint-to-joint distances; the torso capsules lie across the body and
    their length is the cylinder part between the two cap centres.
    """

    hand_radius: float = 0.040
    forearm_radius: float = 0.031
    upper_arm_radius: float = 0.050
    foot_radius: float = 0.048
    shin_radius: float = 0.058
    thigh_radius: float = 0.085
    upper_chest_radius: float = 0.123
    waist_radius: float = 0.133
    head_radius: float = 0.090
    forearm_length: float = 0.228
    upper_arm_length: float = 0.268
    thigh_length: float = 0.374
    shin_length: float = 0.379
    foot_length: float = 0.220
    upper_chest_length: float = 0.254
    waist_length: float = 0.268
    head_length: float = 0.152

    def radii(self) -> np.ndarray:
        """The 9 measurements in ``MEASUREMENTS`` order."""
        return np.array([getattr(self, f"{name}_radius") for name in MEASUREMENTS])

    def scaled(self, length: float, girth: float) -> BodyShape:
        """Every length times ``length`` and every radius times ``girth``."""
        values = {
            k: v * (length if k.endswith("_length") else girth) for k, v in vars(self).items()
        }
        return replace(self, **values)


@dataclass(frozen=True)
class JointAngles:
    """In-plane joint angles (radians) of a supine pose; all zero = the neutral pose.

    Positive abduction moves a limb away from the body's midline; positive flexion of an
    elbow or knee turns the distal segment back toward the midline.
    """

    right_shoulder: float = 0.0
    right_elbow: float = 0.0
    left_shoulder: float = 0.0
    left_elbow: float = 0.0
    right_hip: float = 0.0
    right_knee: float = 0.0
    left_hip: float = 0.0
    left_knee: float = 0.0
    neck: float = 0.0

    @staticmethod
    def names() -> tuple[str, ...]:
        return tuple(JointAngles.__dataclass_fields__)


# Neutral layout: arms slightly abducted, legs slightly apart, as a person lies in bed.
_NEUTRAL_ARM_ABDUCTION = 0.12
_NEUTRAL_LEG_ABDUCTION = 0.03
#: y of the shoulder line in the neutral pose; puts the head near y = -0.8 on a 2.1 m bed.
SHOULDER_Y = -0.60


@dataclass(frozen=True)
class Capsule:
    """A static capsule (a sphere when ``a == b``) between two 3D points."""

    name: str
    a: np.ndarray
    b: np.ndarray
    radius: float


@dataclass(frozen=True)
class Person:
    """A laid-out person: collision capsules, the 28-D pose and the 9 radii."""

    capsules: tuple[Capsule, ...]
    joints: dict[str, np.ndarray]
    shape: BodyShape

    @property
    def pose(self) -> np.ndarray:
        """28 floats: the 2D position of each joint of ``JOINTS``, in order."""
        return np.concatenate([self.joints[name][:2] for name in JOINTS])

    @property
    def body(self) -> np.ndarray:
        return self.shape.radii()


def _unit(angle: float) -> np.ndarray:
    """Unit vector in the bed plane at ``angle`` from +y (toward the feet), +angle toward +x."""
    return np.array([np.sin(angle), np.cos(angle)])


def _on_mattress(xy: np.ndarray, radius: float) -> np.ndarray:
    return np.array([xy[0], xy[1], BED_Z + radius])


def lay_out(shape: BodyShape, angles: JointAngles, offset_xy=(0.0, 0.0)) -> Person:
    """Place every capsule of ``shape`` in the pose given by ``angles``."""
    s, a = shape, angles
    off = np.asarray(offset_xy, dtype=float)
    joints: dict[str, np.ndarray] = {}
    caps: list[Capsule] = []

    def capsule(name: str, p: np.ndarray, q: np.ndarray, r: float) -> None:
        caps.append(Capsule(name, _on_mattress(p + off, r), _on_mattress(q + off, r), r))

    shoulder_half = s.upper_chest_length / 2 + 0.5 * s.upper_arm_radius
    chest_y = SHOULDER_Y + 0.5 * s.upper_chest_radius
    waist_y = chest_y + 0.9 * (s.upper_chest_radius + s.waist_radius)
    hip_y = waist_y + s.waist_radius
    hip_half = max(0.09, s.thigh_radius + 0.015)
    chest_half = s.upper_chest_length / 2
    waist_half = s.waist_length / 2

    capsule(
        "upper_chest",
        np.array([-chest_half, chest_y]),
        np.array([chest_half, chest_y]),
        s.upper_chest_radius,
    )
    capsule(
        "waist", np.array([-waist_half, waist_y]), np.array([waist_half, waist_y]), s.waist_radius
    )
    # Pelvis: joins the waist to both hips so the blanket drapes over a continuous torso.
    capsule(
        "pelvis", np.array([-hip_half, hip_y]), np.array([hip_half, hip_y]), 0.9 * s.thigh_radius
    )
    joints["upper_chest"] = np.array([0.0, chest_y])

    neck_dir = -_unit(a.neck)  # toward -y
    neck_base = np.array([0.0, SHOULDER_Y - 0.3 * s.upper_chest_radius])
    head = neck_base + neck_dir * (0.45 * s.head_length + s.head_radius)
    capsule("neck", neck_base, head, 0.45 * s.head_radius)
    capsule("head", head, head, s.head_radius)
    joints["head"] = head

    for side, sign in (("right", 1.0), ("left", -1.0)):
        shoulder = np.array([sign * shoulder_half, SHOULDER_Y])
        ua = sign * (_NEUTRAL_ARM_ABDUCTION + getattr(a, f"{side}_shoulder"))
        elbow = shoulder + _unit(ua) * s.upper_arm_length
        fa = ua - sign * getattr(a, f"{side}_elbow")
        wrist = elbow + _unit(fa) * s.forearm_length
        hand = wrist + _unit(fa) * s.hand_radius
        capsule(f"{side}_upper_arm", shoulder, elbow, s.upper_arm_radius)
        capsule(f"{side}_forearm", elbow, wrist, s.forearm_radius)
        capsule(f"{side}_hand", hand, hand, s.hand_radius)

        hip = np.array([sign * hip_half, hip_y])
        th = sign * (_NEUTRAL_LEG_ABDUCTION + getattr(a, f"{side}_hip"))
        knee = hip + _unit(th) * s.thigh_length
        sh = th - sign * getattr(a, f"{side}_knee")
        ankle = knee + _unit(sh) * s.shin_length
        # The pose has no toe joint: the foot lies beyond the ankle along the shin.
        toe = ankle + _unit(sh) * max(s.foot_length - 2 * s.foot_radius, 0.0)
        capsule(f"{side}_thigh", hip, knee, s.thigh_radius)
        capsule(f"{side}_shin", knee, ankle, s.shin_radius)
        capsule(f"{side}_foot", ankle, toe, s.foot_radius)

        for name, xy in (
            ("wrist", wrist),
            ("elbow", elbow),
            ("shoulder", shoulder),
            ("ankle", ankle),
            ("knee", knee),
            ("hip", hip),
        ):
            joints[f"{side}_{name}"] = xy

    joints = {k: v + off for k, v in joints.items()}
    return Person(tuple(caps), joints, shape)
