"""Body points chi: 384 points spread over the person's body from the 28-D pose and 9 radii.

Bed frame, metres: x across the bed (the person's right side at +x when supine), y along it
(head toward -y). ``pose[2k:2k + 2]`` is the (x, y) of joint ``JOINTS[k]``; ``body`` holds the
radii of ``MEASUREMENTS``.

Two layouts, the same 384 points per segment and target (paper Sec. III-C):

``"reference"`` (``DEFAULT_LAYOUT``; the geometry of the authors' code, behind the paper's
numbers): hands and feet are discs at the wrist and ankle joints, rings at radii
linspace(0, r, 2) with 1 + 5j points on ring j (7 points); the head a disc of 3 such rings at
the head joint (18); forearm, upper arm, shin and thigh are grids of linspace(-r, r, 5) across
the segment by rows at linspace(0, 1, rows + 1) along it from the proximal joint, the last row
(at the distal joint) dropped: forearm 6 rows (30), the others 7 rows (35); the torso is two
4-ring discs (34 each), the chest disc centred midway between the upper-chest joint and the
shoulder midpoint with radius upper-chest radius - 0.005, the waist disc midway between the
upper-chest joint and the hip midpoint with radius waist radius - 0.005. Ring angles start
at +x.

``"uniform"`` (ours, per side then torso and head):

==============  ======  ==========================================================
segment         points  region
==============  ======  ==========================================================
hand                 7  disc of hand radius just beyond the wrist (centre one hand
                        radius past the wrist, along elbow -> wrist)
forearm             30  rectangle wrist -> elbow, half-width forearm radius (6 x 5 grid)
upper arm           35  rectangle elbow -> shoulder, half-width upper-arm radius (7 x 5)
foot                 7  rectangle from the ankle, ``foot_length - foot radius`` long
                        along knee -> ankle, half-width foot radius (rows 1-2-1-2-1)
shin                35  rectangle ankle -> knee, half-width shin radius (7 x 5)
thigh               35  rectangle knee -> hip, half-width thigh radius (7 x 5)
torso               68  trapezoid from the shoulder midpoint to the hip midpoint whose
                        half-width goes linearly from the upper-chest radius to the
                        waist radius (15 staggered rows of 5 and 4)
head                18  disc of head radius around the head joint (rings 1, 6, 11)
==============  ======  ==========================================================

2 * (7 + 30 + 35) + 2 * (7 + 35 + 35) + 68 + 18 = 384.

Every layout is fixed in segment coordinates (cell centres of a grid, or equal-area rings) and
mirror-symmetric about the segment axis, so the same pose always gives the same points and a
mirrored pose gives the mirrored points. The pose has no toe joint, so the foot lies beyond the
ankle along the shin, as the simulator's foot capsule does (its near cap is centred on the
ankle). The reference covered the torso with two discs (upper chest, waist), which leaves the
lower belly bare; the trapezoid fills the whole region between shoulders and hips.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from robe.geometry.pose import DEFAULT_BODY, MEASUREMENTS

#: Reference foot length (m): heel cap to toe cap, with the near cap centred on the ankle.
FOOT_LENGTH = 0.220

#: Segment names; ``BodyPoints.segments`` holds indices into this tuple.
SEGMENTS = (
    "right_hand",
    "right_forearm",
    "right_upper_arm",
    "right_foot",
    "right_shin",
    "right_thigh",
    "left_hand",
    "left_forearm",
    "left_upper_arm",
    "left_foot",
    "left_shin",
    "left_thigh",
    "torso",
    "head",
)

_ARM = ("hand", "forearm", "upper_arm")
_LOWER_LEG = ("foot", "shin")
_LEG = (*_LOWER_LEG, "thigh")


def _side(side: str, parts: tuple[str, ...]) -> tuple[str, ...]:
    return tuple(f"{side}_{p}" for p in parts)


#: The ten targets and the segments each is made of. The head is never a target.
TARGET_SEGMENTS: dict[str, tuple[str, ...]] = {
    "right_arm": _side("right", _ARM),
    "right_lower_leg": _side("right", _LOWER_LEG),
    "right_leg": _side("right", _LEG),
    "left_arm": _side("left", _ARM),
    "left_lower_leg": _side("left", _LOWER_LEG),
    "left_leg": _side("left", _LEG),
    "both_lower_legs": _side("right", _LOWER_LEG) + _side("left", _LOWER_LEG),
    "upper_body": _side("right", _ARM) + _side("left", _ARM) + ("torso",),
    "lower_body": _side("right", _LEG) + _side("left", _LEG),
    "entire_body": tuple(s for s in SEGMENTS if s != "head"),
}
TARGETS = tuple(TARGET_SEGMENTS)

N_POINTS = 384


# --- fixed layouts in segment coordinates ---------------------------------------------------
# A point is (s, t): s in [0, 1] along the segment axis, t in [-1, 1] across it in units of
# the local half-width. Discs use the box of side 2r around the centre: s = (a + 1) / 2, t = b.


def _grid(rows: int, cols: int) -> np.ndarray:
    """Cell centres of a rows x cols grid."""
    s, t = np.meshgrid((np.arange(rows) + 0.5) / rows, (np.arange(cols) + 0.5) / cols * 2 - 1)
    return np.stack([s.T.ravel(), t.T.ravel()], axis=1)


def _staggered(counts: tuple[int, ...]) -> np.ndarray:
    """Rows of ``counts`` points, each row centred on the axis (a hexagonal layout)."""
    full = max(counts)
    rows = []
    for i, c in enumerate(counts):
        t = (np.arange(c) + 0.5 + (full - c) / 2) / full * 2 - 1
        rows.append(np.stack([np.full(c, (i + 0.5) / len(counts)), t], axis=1))
    return np.concatenate(rows)


def _rings(counts: tuple[int, ...]) -> np.ndarray:
    """Equal-area rings in the unit disc: ring k sits at the mean square radius of its annulus."""
    edges = np.cumsum((0, *counts)) / sum(counts)
    pts = []
    for k, c in enumerate(counts):
        rho = 0.0 if c == 1 else np.sqrt((edges[k] + edges[k + 1]) / 2)
        theta = 2 * np.pi * np.arange(c) / c
        pts.append(np.stack([rho * np.cos(theta), rho * np.sin(theta)], axis=1))
    ab = np.concatenate(pts)
    return np.stack([(ab[:, 0] + 1) / 2, ab[:, 1]], axis=1)


_LAYOUT = {
    "hand": _rings((1, 6)),
    "forearm": _grid(6, 5),
    "upper_arm": _grid(7, 5),
    "foot": _staggered((1, 2, 1, 2, 1)),
    "shin": _grid(7, 5),
    "thigh": _grid(7, 5),
    "torso": _staggered((5, 4) * 7 + (5,)),
    "head": _rings((1, 6, 11)),
}


def _kind(segment: str) -> str:
    return segment.removeprefix("right_").removeprefix("left_")


_LOCAL = [_LAYOUT[_kind(s)] for s in SEGMENTS]
#: Points per segment, in ``SEGMENTS`` order.
SEGMENT_COUNTS = tuple(len(p) for p in _LOCAL)
_SEGMENT_OF_POINT = np.repeat(np.arange(len(SEGMENTS)), SEGMENT_COUNTS)
_SEGMENT_OF_POINT.setflags(write=False)
_ST = np.concatenate(_LOCAL)
assert len(_ST) == N_POINTS


class BodyPoints(NamedTuple):
    """``points`` (384, 2) float; ``segments`` (384,) int indices into ``SEGMENTS``."""

    points: np.ndarray
    segments: np.ndarray


def _check_pose_body(pose: np.ndarray, body: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    pose = np.asarray(pose, dtype=float)
    body = np.asarray(body, dtype=float)
    if pose.shape not in ((28,), (14, 2)):
        raise ValueError(f"pose must have shape (28,) or (14, 2), got {pose.shape}")
    if body.shape != (9,):
        raise ValueError(f"body must have shape (9,) (radii of {MEASUREMENTS}), got {body.shape}")
    if not np.all(np.isfinite(pose)):
        raise ValueError("pose contains NaN or inf")
    if not np.all(np.isfinite(body)) or np.any(body <= 0):
        raise ValueError(f"body radii must be finite and positive, got {body}")
    return pose.reshape(14, 2), body


def _unit(v: np.ndarray) -> np.ndarray:
    """Row-wise unit vectors; a zero-length row becomes +y (toward the feet)."""
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.where(n > 1e-12, v / np.maximum(n, 1e-12), np.array([0.0, 1.0]))


LAYOUTS = ("reference", "uniform")
DEFAULT_LAYOUT = "reference"


def _disc(centre: np.ndarray, radius: float, rings: int) -> np.ndarray:
    """Rings at radii linspace(0, radius, rings), 1 + 5j points on ring j, angles from +x."""
    pts = []
    for j, rho in enumerate(np.linspace(0.0, radius, rings)):
        theta = 2 * np.pi * np.arange(1 + 5 * j) / (1 + 5 * j)
        pts.append(centre + rho * np.stack([np.cos(theta), np.sin(theta)], axis=1))
    return np.concatenate(pts)


def _limb(proximal: np.ndarray, distal: np.ndarray, radius: float, rows: int) -> np.ndarray:
    """rows x 5 grid: rows from the proximal joint toward (not at) the distal one, 5 across."""
    axis = distal - proximal
    perp = _unit(np.array([-axis[1], axis[0]]))
    along = np.linspace(0.0, 1.0, rows + 1)[:-1]
    across = np.linspace(-radius, radius, 5)
    return (proximal + along[:, None, None] * axis + across[None, :, None] * perp).reshape(-1, 2)


def _reference_points(j: np.ndarray, r: np.ndarray) -> np.ndarray:
    """The reference code's layout (module docstring), in ``SEGMENTS`` order."""
    rh, rfa, rua, rf, rsh, rth, rch, rwa, rhd = r
    parts = []
    for base in (0, 6):
        wrist, elbow, shoulder, ankle, knee, hip = j[base : base + 6]
        parts += [
            _disc(wrist, rh, 2),
            _limb(elbow, wrist, rfa, 6),
            _limb(shoulder, elbow, rua, 7),
            _disc(ankle, rf, 2),
            _limb(knee, ankle, rsh, 7),
            _limb(hip, knee, rth, 7),
        ]
    chest = j[12]
    shoulders, hips = (j[2] + j[8]) / 2, (j[5] + j[11]) / 2
    parts.append(_disc((chest + shoulders) / 2, rch - 0.005, 4))
    parts.append(_disc((chest + hips) / 2, rwa - 0.005, 4))
    parts.append(_disc(j[13], rhd, 3))
    return np.concatenate(parts)


def body_points(
    pose: np.ndarray,
    body: np.ndarray = DEFAULT_BODY,
    *,
    foot_length: float = FOOT_LENGTH,
    layout: str = DEFAULT_LAYOUT,
) -> BodyPoints:
    """The 384 body points of a person with 28-D ``pose`` and 9 radii ``body``.

    ``layout`` "reference" or "uniform" (module docstring). In the uniform layout each
    segment is a frame (origin o, axis e, half-width w0 at o and w1 at o + e); a layout point
    (s, t) maps to ``o + s e + t (w0 + s (w1 - w0)) perp(e) / |e|``.
    """
    if layout not in LAYOUTS:
        raise ValueError(f"unknown body-point layout {layout!r}; choose one of {LAYOUTS}")
    j, r = _check_pose_body(pose, body)
    if layout == "reference":
        return BodyPoints(_reference_points(j, r), _SEGMENT_OF_POINT)
    if not np.isfinite(foot_length) or foot_length <= body[3]:
        raise ValueError(f"foot_length must exceed the foot radius {body[3]}, got {foot_length}")
    rh, rfa, rua, rf, rsh, rth, rch, rwa, rhd = r
    origin, axis, w0, w1 = [], [], [], []

    def seg(o: np.ndarray, e: np.ndarray, a: float, b: float | None = None) -> None:
        origin.append(o)
        axis.append(e)
        w0.append(a)
        w1.append(a if b is None else b)

    for base in (0, 6):
        wrist, elbow, shoulder, ankle, knee, hip = j[base : base + 6]
        seg(wrist, 2 * rh * _unit(wrist - elbow), rh)  # hand: disc centred rh past the wrist
        seg(wrist, elbow - wrist, rfa)
        seg(elbow, shoulder - elbow, rua)
        seg(ankle, (foot_length - rf) * _unit(ankle - knee), rf)
        seg(ankle, knee - ankle, rsh)
        seg(knee, hip - knee, rth)
    top = (j[2] + j[8]) / 2
    bottom = (j[5] + j[11]) / 2
    seg(top, bottom - top, rch, rwa)
    head_axis = _unit(j[13] - j[12])
    seg(j[13] - rhd * head_axis, 2 * rhd * head_axis, rhd)

    idx = _SEGMENT_OF_POINT
    o, e = np.array(origin)[idx], np.array(axis)[idx]
    u = _unit(e)
    perp = np.stack([-u[:, 1], u[:, 0]], axis=1)
    s, t = _ST[:, :1], _ST[:, 1:]
    half = np.array(w0)[idx, None] + s * (np.array(w1) - np.array(w0))[idx, None]
    return BodyPoints(o + s * e + t * half * perp, idx)


def _segment_codes(names: tuple[str, ...], segments: np.ndarray) -> np.ndarray:
    segments = np.asarray(segments)
    if segments.ndim != 1:
        raise ValueError(f"segments must be 1-D, got shape {segments.shape}")
    if segments.dtype.kind in "USO":
        return np.isin(segments, names)
    return np.isin(segments, [SEGMENTS.index(n) for n in names])


def target_mask(name: str, segments: np.ndarray) -> np.ndarray:
    """Bool mask of the points of target ``name`` (one of ``TARGETS``).

    ``segments`` are indices into ``SEGMENTS`` (as ``body_points`` returns) or segment names.
    """
    if name not in TARGET_SEGMENTS:
        raise ValueError(f"unknown target {name!r}; valid targets: {', '.join(TARGETS)}")
    return _segment_codes(TARGET_SEGMENTS[name], segments)


def head_mask(segments: np.ndarray) -> np.ndarray:
    """Bool mask of the head points."""
    return _segment_codes(("head",), segments)


#: How far a node sees the body (m): beyond it the nearest body point is as far as this.
BODY_REACH = 0.3
#: Columns of ``body_features``.
BODY_FEATURES = 3


def body_features(nodes_xy: np.ndarray, pose: np.ndarray, body: np.ndarray) -> np.ndarray:
    """(M, 3) the person as each node sees them: the vector from the node to the nearest body
    point in the bed plane and its length, clipped at ``BODY_REACH`` (so the body's far side
    says nothing). Node features of a body-aware dynamics model (``robe.data.graph``)."""
    from scipy.spatial import cKDTree

    xy = np.asarray(nodes_xy, dtype=float)[:, :2]
    points = body_points(pose, body).points
    dist, k = cKDTree(points).query(xy)
    vec = points[k] - xy
    scale = np.minimum(1.0, BODY_REACH / np.maximum(dist, 1e-12))
    return np.concatenate([vec * scale[:, None], np.minimum(dist, BODY_REACH)[:, None]], axis=1)
