"""Body points: counts, geometry, symmetry, target masks, validation."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from robe.geometry.body import (
    FOOT_LENGTH,
    N_POINTS,
    SEGMENT_COUNTS,
    SEGMENTS,
    TARGETS,
    body_points,
    head_mask,
    target_mask,
)
from robe.geometry.pose import DEFAULT_BODY, DEFAULT_POSE, JOINTS, MEASUREMENTS

EXPECTED_COUNTS = {
    "hand": 7,
    "forearm": 30,
    "upper_arm": 35,
    "foot": 7,
    "shin": 35,
    "thigh": 35,
    "torso": 68,
    "head": 18,
}
EXPECTED_TARGET_COUNTS = {
    "right_arm": 72,
    "right_lower_leg": 42,
    "right_leg": 77,
    "left_arm": 72,
    "left_lower_leg": 42,
    "left_leg": 77,
    "both_lower_legs": 84,
    "upper_body": 212,
    "lower_body": 154,
    "entire_body": 366,
}
R = dict(zip(MEASUREMENTS, DEFAULT_BODY, strict=True))
J = dict(zip(JOINTS, DEFAULT_POSE.reshape(14, 2), strict=True))
EPS = 1e-9


def bent_pose() -> np.ndarray:
    """DEFAULT_POSE with a bent right arm, a crossed left shin and a tilted head."""
    p = DEFAULT_POSE.reshape(14, 2).copy()
    p[0] = [0.05, -0.30]  # right wrist on the belly
    p[9] = [0.02, 0.68]  # left ankle toward the midline
    p[13] = [0.06, -0.79]
    return p.ravel()


def in_rectangle(p: np.ndarray, a: np.ndarray, b: np.ndarray, half_width: float) -> np.ndarray:
    ab = b - a
    length = np.linalg.norm(ab)
    along = (p - a) @ ab / length
    across = np.abs((p - a) @ np.array([-ab[1], ab[0]]) / length)
    return (along >= -EPS) & (along <= length + EPS) & (across <= half_width + EPS)


def unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def by_segment(points: np.ndarray, segments: np.ndarray, name: str) -> np.ndarray:
    return points[segments == SEGMENTS.index(name)]


def test_counts_per_segment() -> None:
    bp = body_points(DEFAULT_POSE, DEFAULT_BODY)
    assert bp.points.shape == (N_POINTS, 2) == (384, 2)
    assert bp.segments.shape == (384,)
    for name, n in zip(SEGMENTS, SEGMENT_COUNTS, strict=True):
        kind = name.removeprefix("right_").removeprefix("left_")
        assert n == EXPECTED_COUNTS[kind]
        assert (bp.segments == SEGMENTS.index(name)).sum() == n


def test_deterministic_and_pose_shapes() -> None:
    a = body_points(DEFAULT_POSE)
    b = body_points(DEFAULT_POSE.reshape(14, 2).copy())
    np.testing.assert_array_equal(a.points, b.points)
    np.testing.assert_array_equal(a.segments, b.segments)


@pytest.mark.parametrize("pose", [DEFAULT_POSE, bent_pose()], ids=["supine", "bent"])
def test_points_lie_in_their_segment(pose: np.ndarray) -> None:
    pts, seg = body_points(pose, layout="uniform")
    j = dict(zip(JOINTS, pose.reshape(14, 2), strict=True))
    for side in ("right", "left"):
        w, e, s = (j[f"{side}_{n}"] for n in ("wrist", "elbow", "shoulder"))
        a, k, h = (j[f"{side}_{n}"] for n in ("ankle", "knee", "hip"))
        hand = by_segment(pts, seg, f"{side}_hand")
        centre = w + R["hand"] * unit(w - e)
        assert np.all(np.linalg.norm(hand - centre, axis=1) <= R["hand"] + EPS)
        foot_end = a + (FOOT_LENGTH - R["foot"]) * unit(a - k)
        for name, p, q, r in (
            ("forearm", w, e, R["forearm"]),
            ("upper_arm", e, s, R["upper_arm"]),
            ("foot", a, foot_end, R["foot"]),
            ("shin", a, k, R["shin"]),
            ("thigh", k, h, R["thigh"]),
        ):
            assert in_rectangle(by_segment(pts, seg, f"{side}_{name}"), p, q, r).all(), name
    head = by_segment(pts, seg, "head")
    assert np.all(np.linalg.norm(head - j["head"], axis=1) <= R["head"] + EPS)
    top = (j["right_shoulder"] + j["left_shoulder"]) / 2
    bottom = (j["right_hip"] + j["left_hip"]) / 2
    torso = by_segment(pts, seg, "torso")
    assert in_rectangle(torso, top, bottom, max(R["upper_chest"], R["waist"])).all()


def test_points_spread_over_the_segment() -> None:
    """Every spot of a segment has a body point nearby (no bare strips, no clumps)."""
    pts, seg = body_points(DEFAULT_POSE, layout="uniform")
    rng = np.random.default_rng(0)
    s = rng.uniform(size=(2000, 1))
    t = rng.uniform(-1, 1, size=(2000, 1))
    a, k = J["right_ankle"], J["right_knee"]
    perp = np.array([-(k - a)[1], (k - a)[0]]) / np.linalg.norm(k - a)
    spots = a + s * (k - a) + t * R["shin"] * perp
    gap, _ = cKDTree(by_segment(pts, seg, "right_shin")).query(spots)
    cell = np.hypot(np.linalg.norm(k - a) / 7, 2 * R["shin"] / 5)  # 7 x 5 cell diagonal
    assert gap.max() <= cell / 2 + EPS
    torso = by_segment(pts, seg, "torso")
    nn, _ = cKDTree(torso).query(torso, k=2)
    assert nn[:, 1].max() < 1.5 * nn[:, 1].min()


def mirrored(pose: np.ndarray) -> np.ndarray:
    p = pose.reshape(14, 2) * np.array([-1.0, 1.0])
    return np.concatenate([p[6:12], p[0:6], p[12:]]).ravel()


@pytest.mark.parametrize("pose", [DEFAULT_POSE, bent_pose()], ids=["supine", "bent"])
def test_mirror_symmetry(pose: np.ndarray) -> None:
    pts, seg = body_points(pose, layout="uniform")
    mpts, mseg = body_points(mirrored(pose), layout="uniform")
    for name in SEGMENTS:
        other = name.replace("right", "LEFT").replace("left", "right").replace("LEFT", "left")
        want = by_segment(pts, seg, name) * np.array([-1.0, 1.0])
        got = by_segment(mpts, mseg, other)
        d, _ = cKDTree(got).query(want)
        assert d.max() < 1e-12, name


def test_rigid_motion_moves_points_rigidly() -> None:
    c, s = np.cos(0.4), np.sin(0.4)
    rot = np.array([[c, -s], [s, c]])
    shift = np.array([0.05, -0.1])
    moved = (DEFAULT_POSE.reshape(14, 2) @ rot.T + shift).ravel()
    np.testing.assert_allclose(
        body_points(moved, layout="uniform").points,
        body_points(DEFAULT_POSE, layout="uniform").points @ rot.T + shift,
        atol=1e-12,
    )


def test_points_lie_on_the_simulated_body() -> None:
    """Against robe.sim.human: the same measurements and every point on a capsule."""
    from robe.sim.human import BodyShape, JointAngles, lay_out

    np.testing.assert_array_equal(BodyShape().radii(), DEFAULT_BODY)
    assert BodyShape().foot_length == FOOT_LENGTH
    shape = BodyShape().scaled(1.1, 1.2)
    person = lay_out(shape, JointAngles(right_elbow=1.0, left_knee=0.8, neck=0.3))
    pts, _ = body_points(person.pose, person.body, foot_length=shape.foot_length, layout="uniform")
    gap = np.full(len(pts), np.inf)
    for cap in person.capsules:
        a, b = cap.a[:2], cap.b[:2]
        ab = b - a
        s = np.clip((pts - a) @ ab / max(ab @ ab, 1e-12), 0, 1)
        gap = np.minimum(gap, np.linalg.norm(pts - (a + s[:, None] * ab), axis=1) - cap.radius)
    assert gap.max() <= EPS


@pytest.mark.parametrize(("name", "count"), EXPECTED_TARGET_COUNTS.items())
def test_target_mask_counts(name: str, count: int) -> None:
    seg = body_points(DEFAULT_POSE).segments
    mask = target_mask(name, seg)
    assert mask.dtype == bool
    assert mask.shape == (384,)
    assert mask.sum() == count
    assert not (mask & head_mask(seg)).any()
    names = np.array(SEGMENTS)[seg]
    np.testing.assert_array_equal(target_mask(name, names), mask)


def test_targets_and_head() -> None:
    assert tuple(EXPECTED_TARGET_COUNTS) == TARGETS
    seg = body_points(DEFAULT_POSE).segments
    assert head_mask(seg).sum() == 18
    entire = target_mask("entire_body", seg)
    np.testing.assert_array_equal(entire, ~head_mask(seg))
    both = target_mask("both_lower_legs", seg)
    np.testing.assert_array_equal(
        both, target_mask("right_lower_leg", seg) | target_mask("left_lower_leg", seg)
    )
    upper = target_mask("right_arm", seg) | target_mask("left_arm", seg)
    np.testing.assert_array_equal(
        target_mask("upper_body", seg), upper | (seg == SEGMENTS.index("torso"))
    )


def test_unknown_target_lists_valid_names() -> None:
    seg = body_points(DEFAULT_POSE).segments
    with pytest.raises(ValueError, match="right_arm, right_lower_leg") as err:
        target_mask("head", seg)
    assert "entire_body" in str(err.value)


@pytest.mark.parametrize(
    ("pose", "body", "match"),
    [
        (np.zeros(27), DEFAULT_BODY, "pose must have shape"),
        (np.full(28, np.nan), DEFAULT_BODY, "NaN"),
        (DEFAULT_POSE, DEFAULT_BODY[:8], "body must have shape"),
        (DEFAULT_POSE, np.where(np.arange(9) == 2, -0.1, DEFAULT_BODY), "positive"),
        (DEFAULT_POSE, np.where(np.arange(9) == 0, np.nan, DEFAULT_BODY), "finite"),
    ],
)
def test_validation(pose: np.ndarray, body: np.ndarray, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        body_points(pose, body)


def test_degenerate_segment_stays_finite() -> None:
    p = DEFAULT_POSE.reshape(14, 2).copy()
    p[0] = p[1]  # wrist on the elbow: zero-length forearm
    pts, _ = body_points(p.ravel())
    assert np.isfinite(pts).all()


def test_reference_layout_by_hand() -> None:
    """The reference layout on the default pose, point by point where it can be computed by
    hand: discs at the joints, limb grids from the proximal joint, the two torso discs."""
    pts, seg = body_points(DEFAULT_POSE, DEFAULT_BODY)
    assert np.bincount(seg, minlength=len(SEGMENTS)).tolist() == list(SEGMENT_COUNTS)

    def of(name: str) -> np.ndarray:
        return pts[seg == SEGMENTS.index(name)]

    # Right hand: the wrist, then 6 points at the hand radius from +x.
    hand = of("right_hand")
    np.testing.assert_allclose(hand[0], J["right_wrist"])
    angles = np.arange(6) * np.pi / 3
    np.testing.assert_allclose(
        hand[1:], J["right_wrist"] + R["hand"] * np.stack([np.cos(angles), np.sin(angles)], 1)
    )
    # Left foot: a disc at the ankle (not beyond it).
    np.testing.assert_allclose(of("left_foot")[0], J["left_ankle"])
    assert (
        np.abs(np.linalg.norm(of("left_foot")[1:] - J["left_ankle"], axis=1) - R["foot"]).max()
        < 1e-12
    )
    # Right forearm: rows at elbow + k/6 (wrist - elbow), k = 0..5, 5 across from -r to r.
    fore = of("right_forearm").reshape(6, 5, 2)
    axis = J["right_wrist"] - J["right_elbow"]
    for k in range(6):
        np.testing.assert_allclose(fore[k].mean(axis=0), J["right_elbow"] + k / 6 * axis)
    np.testing.assert_allclose(np.linalg.norm(fore[0, 0] - fore[0, 4]), 2 * R["forearm"])
    # Left thigh: the first row on the hip, the last 1/7 short of the knee.
    thigh = of("left_thigh").reshape(7, 5, 2)
    np.testing.assert_allclose(thigh[0, 2], J["left_hip"])
    np.testing.assert_allclose(
        thigh[6, 2], J["left_hip"] + 6 / 7 * (J["left_knee"] - J["left_hip"])
    )
    # Torso: two discs of 1 + 6 + 11 + 16 points.
    torso = of("torso")
    shoulders = (J["right_shoulder"] + J["left_shoulder"]) / 2
    hips = (J["right_hip"] + J["left_hip"]) / 2
    np.testing.assert_allclose(torso[0], (J["upper_chest"] + shoulders) / 2)
    np.testing.assert_allclose(torso[34], (J["upper_chest"] + hips) / 2)
    outer = torso[18:34] - torso[0]
    np.testing.assert_allclose(np.linalg.norm(outer, axis=1), R["upper_chest"] - 0.005)
    # Head: 1 + 6 + 11 points, rings at 0, r/2, r.
    head = of("head") - J["head"]
    radii = np.linalg.norm(head, axis=1)
    np.testing.assert_allclose(radii, [0] + [R["head"] / 2] * 6 + [R["head"]] * 11, atol=1e-12)


def test_unknown_layout_is_refused() -> None:
    with pytest.raises(ValueError, match="layout"):
        body_points(DEFAULT_POSE, layout="smpl")
