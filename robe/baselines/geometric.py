"""The geometric baseline (paper Sec. IV-B): one pick-and-place from the pose and the cloth.

It assumes the blanket folds like paper, so a straight pull chosen from the pose alone folds
the cloth off a target. Three strategies, by target:

* ``arm`` (right_arm, left_arm): grasp the blanket edge beside the arm and pull toward the
  body's midline on a path normal to the arm.
* ``lower_body`` (lower legs, legs, both_lower_legs, lower_body): grasp at the target's end
  and pull toward the head parallel to the limb.
* ``upper_body`` (upper_body, entire_body): grasp between the shoulders and pull toward the
  feet along the body's bisector.

Construction (the authors' reference code's). Endpoints p1 -> p2 from the pose:

===============  ==============  ==========
target           p1              p2
===============  ==============  ==========
arm              wrist           shoulder
lower leg        ankle           knee
leg              ankle           hip
both_lower_legs  mid-ankles      mid-knees
upper_body       mid-shoulders   mid-hips
lower_body       mid-ankles      mid-hips
entire_body      mid-shoulders   mid-ankles
===============  ==============  ==========

m = (p1 + p2) / 2. The direction t is p1 - p2 for legs and combined targets (toward the feet
for leg targets, toward the head for upper_body), and for arms the perpendicular of the arm
that points away from the body's midline. The edge point e is the top-surface cloth point
farthest from m among those within ``EDGE_WIDTH`` (4 cm) of the line through m along t and
strictly in front of m (positive projection on t): the blanket's far edge in that direction.
Top surface: cloth at or above the mattress top (z >= ``BED_Z`` - ``TOP_TOLERANCE``), as the
reference's edge search filters; cloth hanging over the bed's sides is not an edge a robot
sees from above.

============  ============  ==========================================================
strategy      grasp         release
============  ============  ==========================================================
arm           e             m + (m - e): the edge mirrored through the arm's midpoint
lower_body    p1            m + (m - e): the edge beyond the feet mirrored through m
upper_body    p1            upper_body: m + (m - e) (the edge beyond the head mirrored
                            through m); entire_body: the foot of the bed, y = +BED_Y,
                            where the bisector (the line through m along t) meets it
============  ============  ==========================================================

The release rule for the legs and combined targets is the reference's ``m + (m - e)``; the
alternative reading ``m + (m - p1)`` is algebraically just p2 (the knee for a lower leg), a
pull that would stop on the target instead of folding the cloth past it. Mirroring the edge
sends the blanket's edge at the feet to as far past p2 as it lay beyond p1, the paper-fold
assumption.

What a robot running it does: the grasp must hold cloth. Where the strategy's grasp point
has no cloth under it (``robe.geometry.blanket.on_cloth``), the grasp moves along the
strategy's pull direction (p1 -> p2) to the first top-surface cloth point within
``EDGE_WIDTH`` of that line (``GeometricPlan.snapped``). This is our reading of "grasp between
the shoulders" when the blanket's top edge lies below the shoulder line (the blanket settles
with its edge near the shoulders), and of "grasp at the target's end" when a shifted blanket
leaves the ankle bare: the robot takes the blanket where it first meets it on the way.

Deviations, all documented here:

* Paper prose vs reference: the paper says lower-body targets are grasped "along the midpoint
  of the target"; the reference (and this module) grasps p1, the target's distal end, so the
  whole target lies on the pulled side of the fold.
* entire_body: the reference puts the release at ``x = BED_Y * t_x / t_y``, i.e. on the line
  through the bed centre parallel to t; here it is on the bisector itself (through m), which
  is what "along the body's bisector" says. They agree whenever the bisector passes through
  the bed centre. A horizontal bisector (t_y = 0) releases at x = m_x.
* Arm direction: the reference rotates the arm axis by a fixed sense per side, which points
  toward the midline once an arm is raised above the shoulder; here the perpendicular's sign
  is chosen to point to the arm's side of the body (away from the line shoulders -> hips),
  falling back to the reference's sense when the arm is parallel to that side direction.
* No qualifying cloth point (empty cloth, or cloth far from the line): the reference returns
  nothing; here e falls back to where the ray from m along t leaves the mattress top
  (``GeometricPlan.edge_fallback`` is then True), so the baseline always acts.
* Ties in the farthest-point search (two lattice points at the same distance) are broken by
  the smaller distance to the line, then by x, then y, so the result does not depend on the
  cloth's point order.

Both points are clipped per coordinate, as the reference does, into the chosen action space,
``ACTION_INSET`` (1 mm) inside its open bounds; clipping can bend the pull slightly when e or
the release lies outside the bed (the unfolded overhang usually does).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from robe.geometry.bed import ACTION_SPACES, BED_X, BED_Y, BED_Z
from robe.geometry.blanket import on_cloth
from robe.geometry.body import TARGETS
from robe.geometry.pose import JOINTS

Strategy = Literal["arm", "lower_body", "upper_body"]

#: Distance (m) inside the open action-space bounds that clipped points are put at.
ACTION_INSET = 1e-3
#: Half-width (m) of the band around the pull line in which the edge point is searched.
EDGE_WIDTH = 0.04
#: Cloth this far (m) below the mattress top still counts as top surface (resting cloth sits
#: a collision margin above it; hanging cloth is far below).
TOP_TOLERANCE = 0.01
#: Names of the fallbacks (``GeometricPlan.fallback``): the edge search found no cloth and
#: took the bed's edge (``edge_fallback``); the grasp had no cloth under it and moved along the
#: pull to the first cloth (``snapped``).
FALLBACKS = ("edge", "snapped")

_J = {name: k for k, name in enumerate(JOINTS)}


def _pair(*names: str) -> tuple[int, ...]:
    return tuple(_J[n] for n in names)


# target -> (strategy, joints averaged into p1, joints averaged into p2)
_PLANS: dict[str, tuple[Strategy, tuple[int, ...], tuple[int, ...]]] = {
    "right_arm": ("arm", _pair("right_wrist"), _pair("right_shoulder")),
    "right_lower_leg": ("lower_body", _pair("right_ankle"), _pair("right_knee")),
    "right_leg": ("lower_body", _pair("right_ankle"), _pair("right_hip")),
    "left_arm": ("arm", _pair("left_wrist"), _pair("left_shoulder")),
    "left_lower_leg": ("lower_body", _pair("left_ankle"), _pair("left_knee")),
    "left_leg": ("lower_body", _pair("left_ankle"), _pair("left_hip")),
    "both_lower_legs": (
        "lower_body",
        _pair("right_ankle", "left_ankle"),
        _pair("right_knee", "left_knee"),
    ),
    "upper_body": (
        "upper_body",
        _pair("right_shoulder", "left_shoulder"),
        _pair("right_hip", "left_hip"),
    ),
    "lower_body": (
        "lower_body",
        _pair("right_ankle", "left_ankle"),
        _pair("right_hip", "left_hip"),
    ),
    "entire_body": (
        "upper_body",
        _pair("right_shoulder", "left_shoulder"),
        _pair("right_ankle", "left_ankle"),
    ),
}
assert set(_PLANS) == set(TARGETS)


@dataclass(frozen=True)
class GeometricPlan:
    """One geometric action and the construction behind it (for drawing and testing).

    Attributes:
        action: (4,) (grasp x, grasp y, release x, release y), inside the action space.
        strategy: "arm", "lower_body" or "upper_body".
        target: the target it was planned for.
        p1, p2: (2,) the endpoints taken from the pose.
        midpoint: (2,) m = (p1 + p2) / 2.
        direction: (2,) unit t along which the edge point is searched.
        edge: (2,) the edge point e before clipping, or None for entire_body (not used).
        edge_fallback: True when no cloth point qualified and e is on the mattress boundary.
        snapped: True when the strategy's grasp point had no cloth under it and the grasp
            moved along the pull direction to the first cloth point.
    """

    action: np.ndarray
    strategy: Strategy
    target: str
    p1: np.ndarray
    p2: np.ndarray
    midpoint: np.ndarray
    direction: np.ndarray
    edge: np.ndarray | None
    edge_fallback: bool = False
    snapped: bool = False

    @property
    def fallback(self) -> str:
        """The fallbacks the rule took, as an evaluation record holds them: ``FALLBACKS``
        names joined by "+" ("edge", "snapped", "edge+snapped"), "" for none."""
        taken = (self.edge_fallback, self.snapped)
        return "+".join(n for n, on in zip(FALLBACKS, taken, strict=True) if on)

    @property
    def grasp(self) -> np.ndarray:
        """(2,) the grasp point."""
        return self.action[:2]

    @property
    def release(self) -> np.ndarray:
        """(2,) the release point."""
        return self.action[2:]


def _check_pose(pose: np.ndarray) -> np.ndarray:
    arr = np.asarray(pose, dtype=float)
    if arr.shape not in ((28,), (14, 2)):
        raise ValueError(f"pose must have shape (28,) or (14, 2), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("pose contains NaN or inf")
    return arr.reshape(14, 2)


def _top_surface(cloud: np.ndarray) -> np.ndarray:
    """(K, 2) the cloud's top-surface points; a 2D cloud is taken to be all top surface."""
    arr = np.asarray(cloud, dtype=float)
    if arr.size == 0:
        return np.empty((0, 2))
    if arr.ndim != 2 or arr.shape[1] not in (2, 3):
        raise ValueError(f"cloud must have shape (M, 3) (or (M, 2)), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("cloud contains NaN or inf")
    if arr.shape[1] == 3:
        arr = arr[arr[:, 2] >= BED_Z - TOP_TOLERANCE]
    return arr[:, :2]


def _snap_to_cloth(top: np.ndarray, grasp: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, bool]:
    """``grasp`` if there is cloth under it, else the first top point along the ray
    grasp + s u (s > 0) within EDGE_WIDTH of it; (point, whether it moved)."""
    if len(top) == 0 or on_cloth(top, grasp[None])[0]:
        return grasp, False
    rel = top - grasp
    along = rel @ u
    across = np.abs(rel[:, 0] * u[1] - rel[:, 1] * u[0])
    ok = (along > 0) & (across < EDGE_WIDTH)
    if not ok.any():
        return grasp, False
    cand, s, off = top[ok], along[ok], across[ok]
    best = np.lexsort((cand[:, 1], cand[:, 0], off, s))[0]  # nearest along the ray first
    return cand[best].copy(), True


def _unit(v: np.ndarray, what: str) -> np.ndarray:
    n = float(np.hypot(*v))
    if n < 1e-9:
        raise ValueError(f"degenerate pose: {what} has zero length")
    return v / n


def _arm_direction(joints: np.ndarray, p1: np.ndarray, p2: np.ndarray, right: bool) -> np.ndarray:
    """Unit perpendicular of the arm pointing to the arm's side of the body."""
    a = p1 - p2  # shoulder -> wrist
    # Reference sense: (a_y, -a_x) for the right arm, (-a_y, a_x) for the left.
    n = _unit(np.array([a[1], -a[0]]) if right else np.array([-a[1], a[0]]), "the arm")
    top = (joints[_J["right_shoulder"]] + joints[_J["left_shoulder"]]) / 2
    bottom = (joints[_J["right_hip"]] + joints[_J["left_hip"]]) / 2
    b = bottom - top  # head -> feet, ~ +y; the person's right is +x for b = +y
    if np.hypot(*b) > 1e-9:
        side = np.array([b[1], -b[0]]) if right else np.array([-b[1], b[0]])
        s = float(n @ side) / float(np.hypot(*side))
        if abs(s) > 1e-6:
            return n if s > 0 else -n
    return n


def _edge_point(cloth: np.ndarray, m: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, bool]:
    """The farthest cloth point from m within EDGE_WIDTH of the ray m + s t (s > 0)."""
    rel = cloth - m
    along = rel @ t
    across = np.abs(rel[:, 0] * t[1] - rel[:, 1] * t[0])
    ok = (along > 0) & (across < EDGE_WIDTH)
    if ok.any():
        cand, dist, off = cloth[ok], np.hypot(rel[ok, 0], rel[ok, 1]), across[ok]
        # Last key is primary: farthest first, then nearest the line, then smallest x, y.
        best = np.lexsort((cand[:, 1], cand[:, 0], off, -dist))[0]
        return cand[best].copy(), False
    # Fallback: where the ray leaves the mattress top (m itself when m lies outside it).
    half = np.array([BED_X, BED_Y])
    with np.errstate(divide="ignore"):
        s = np.where(t > 0, (half - m) / t, np.where(t < 0, (-half - m) / t, np.inf))
    return m + max(float(s.min()), 0.0) * t, True


def geometric_action(
    pose: np.ndarray,
    cloud: np.ndarray,
    target: str,
    action_space: str = "sim",
) -> GeometricPlan:
    """Plan the geometric baseline's pick-and-place for ``target`` (see the module docstring).

    Args:
        pose: (28,) or (14, 2) joint positions in ``robe.geometry.pose.JOINTS`` order, bed frame.
        cloud: (M, 3) the observed blanket in the bed frame (the simulator's surface points,
            or a depth camera's); (M, 2) is taken to be all top surface; M may be 0.
        target: one of ``robe.geometry.body.TARGETS``.
        action_space: a key of ``ACTION_SPACES`` ("sim" or "robot").

    Raises:
        ValueError: bad pose shape, NaN/inf, zero-length limb, bad cloth, unknown target or
            action space.
    """
    if target not in _PLANS:
        raise ValueError(f"unknown target {target!r}; valid targets: {', '.join(TARGETS)}")
    if action_space not in ACTION_SPACES:
        raise ValueError(
            f"unknown action space {action_space!r}; valid: {', '.join(ACTION_SPACES)}"
        )
    joints = _check_pose(pose)
    cloth = _top_surface(cloud)
    strategy, i1, i2 = _PLANS[target]
    p1 = joints[list(i1)].mean(axis=0)
    p2 = joints[list(i2)].mean(axis=0)
    m = (p1 + p2) / 2
    if strategy == "arm":
        t = _arm_direction(joints, p1, p2, right=target.startswith("right"))
    else:
        t = _unit(p1 - p2, f"{target}'s p1 - p2")

    edge: np.ndarray | None = None
    fallback = snapped = False
    if target == "entire_body":
        grasp = p1
        rx = m[0] + (BED_Y - m[1]) * t[0] / t[1] if abs(t[1]) > 1e-9 else m[0]
        release = np.array([rx, BED_Y])
    else:
        edge, fallback = _edge_point(cloth, m, t)
        grasp = edge if strategy == "arm" else p1
        release = 2 * m - edge
    if strategy != "arm":  # the arm's grasp is the edge: on the cloth by construction
        grasp, snapped = _snap_to_cloth(cloth, grasp, _unit(p2 - p1, "the pull"))

    low, high = ACTION_SPACES[action_space]
    action = np.clip(np.concatenate([grasp, release]), low + ACTION_INSET, high - ACTION_INSET)
    arrays = [action, p1, p2, m, t] + ([] if edge is None else [edge])
    for arr in arrays:
        arr.setflags(write=False)
    return GeometricPlan(
        action=action,
        strategy=strategy,
        target=target,
        p1=p1,
        p2=p2,
        midpoint=m,
        direction=t,
        edge=edge,
        edge_fallback=fallback,
        snapped=snapped,
    )
