"""The bedding simulator: scene layout, determinism, draping, manipulation, errors."""

from __future__ import annotations

import numpy as np
import pytest

from robe.geometry.bed import BED_X, BED_Y, BED_Z, InvalidActionError, check_action
from robe.geometry.pose import JOINTS
from robe.sim import ClothExplodedError, UnknownDistributionError, make_scene
from robe.sim.distributions import DISTRIBUTIONS, sample_scene_parameters
from robe.sim.human import BodyShape, JointAngles, lay_out
from robe.sim.settings import DEFAULT


def _capsule_distance(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from each point to the segment a-b."""
    d = b - a
    t = np.clip(((points - a) @ d) / max(float(d @ d), 1e-12), 0.0, 1.0)
    return np.linalg.norm(points - (a + t[:, None] * d), axis=1)


# -- fast unit tests -------------------------------------------------------------------


@pytest.mark.parametrize(
    "action",
    [
        [0.1, 0.2, 0.3],
        [0.0, 0.0, 0.0, 0.0, 0.0],
        [np.nan, 0, 0, 0],
        [0.5, 0, 0, 0],
        [0, 0, 0, -1.2],
        "abcd",
    ],
)
def test_bad_actions_raise(action):
    with pytest.raises(InvalidActionError):
        check_action(action)


def test_unknown_distribution_raises_before_building():
    with pytest.raises(UnknownDistributionError, match="training, body, pose"):
        make_scene("nonsense", 0)


def test_unknown_setting_raises():
    with pytest.raises(ValueError, match="unknown simulator settings: bogus"):
        DEFAULT.with_overrides({"bogus": 1})


def test_person_rests_on_mattress_and_pose_matches_capsules():
    person = lay_out(BodyShape(), JointAngles(right_elbow=0.5, left_knee=0.3))
    for cap in person.capsules:
        for end in (cap.a, cap.b):
            assert end[2] - cap.radius == pytest.approx(BED_Z)  # touching, not inside
            assert abs(end[0]) < BED_X
            assert abs(end[1]) < BED_Y
    pose = person.pose
    assert pose.shape == (28,)
    assert person.body.shape == (9,)
    by_name = {c.name: c for c in person.capsules}
    np.testing.assert_allclose(
        pose[2 * JOINTS.index("right_elbow") :][:2], by_name["right_forearm"].a[:2]
    )
    assert pose[2 * JOINTS.index("right_wrist")] > 0  # the person's right side is +x
    assert pose[2 * JOINTS.index("head") + 1] < pose[2 * JOINTS.index("right_ankle") + 1]


def test_distributions_vary_what_they_name():
    base_shape, base_angles, base_place = sample_scene_parameters("training", 7)
    for dist in DISTRIBUTIONS:
        shape, angles, place = sample_scene_parameters(dist, 7)
        assert (shape != base_shape) == (dist in ("body", "combo"))
        assert (place != base_place) == (dist in ("blanket", "combo"))
        assert (angles.right_elbow != base_angles.right_elbow) == (dist in ("pose", "combo"))
    assert sample_scene_parameters("body", 1) != sample_scene_parameters("body", 2)
    assert sample_scene_parameters("combo", 3) == sample_scene_parameters("combo", 3)


def test_body_distribution_stays_plausible():
    for seed in range(200):
        shape, _, _ = sample_scene_parameters("body", seed)
        assert 0.7 < shape.thigh_length / BodyShape().thigh_length < 1.25
        assert 0.75 < shape.waist_radius / BodyShape().waist_radius < 1.6
        person = lay_out(shape, JointAngles())
        assert all(abs(c.a[1]) < BED_Y and abs(c.b[1]) < BED_Y for c in person.capsules)


# -- simulator tests -------------------------------------------------------------------


@pytest.fixture(scope="module")
def scene():
    with make_scene("training", 0) as s:
        yield s


@pytest.mark.slow
def test_blanket_rests_on_bed_and_body(scene):
    cloth = scene.cloth
    assert cloth.shape == (DEFAULT.vertices, 3)
    assert cloth.shape[0] >= 1000
    on_bed = (np.abs(cloth[:, 0]) < BED_X) & (np.abs(cloth[:, 1]) < BED_Y)
    assert cloth[on_bed, 2].min() >= BED_Z - scene.settings.collision_margin
    for cap in scene.capsules:
        dist = _capsule_distance(cloth, cap.a, cap.b)
        assert dist.min() >= cap.radius - scene.settings.collision_margin - 1e-3, cap.name


def _covered_2d(cloth: np.ndarray, xy, radius: float = 0.05) -> bool:
    return bool(np.min(np.linalg.norm(cloth[:, :2] - np.asarray(xy), axis=1)) < radius)


@pytest.mark.slow
def test_blanket_covers_torso_and_legs_not_head(scene):
    cloth = scene.cloth
    caps = {c.name: c for c in scene.capsules}
    for name in ("waist", "pelvis", "right_thigh", "left_thigh", "right_shin", "left_shin"):
        cap = caps[name]
        for t in np.linspace(0, 1, 5):
            assert _covered_2d(cloth, (cap.a + t * (cap.b - cap.a))[:2]), name
    assert not _covered_2d(cloth, caps["head"].a[:2], radius=caps["head"].radius)


@pytest.mark.slow
def test_same_seed_same_arrays_different_seed_differs(scene):
    action = [0.15, 0.85, 0.15, 0.0]
    with make_scene("training", 0) as again, make_scene("training", 1) as other:
        np.testing.assert_array_equal(again.cloth, scene.cloth)
        np.testing.assert_array_equal(again.pose, scene.pose)
        assert not np.array_equal(other.cloth, scene.cloth)
        assert not np.array_equal(other.pose, scene.pose)
        first = scene.apply(action)
        np.testing.assert_array_equal(scene.apply(action).cloth, first.cloth)  # reusable
        np.testing.assert_array_equal(again.apply(action).cloth, first.cloth)


@pytest.mark.slow
def test_pull_from_foot_end_uncovers_ankles(scene):
    pose = scene.pose
    ankles = [pose[2 * JOINTS.index(j) :][:2] for j in ("right_ankle", "left_ankle")]
    assert all(_covered_2d(scene.cloth, a) for a in ankles)
    out = scene.apply([0.0, 0.95, 0.0, 0.05])
    assert out.grasp_valid
    assert not any(_covered_2d(out.cloth, a) for a in ankles)
    # The upper body stays covered: the pull folded the foot end, not the whole blanket.
    caps = {c.name: c for c in scene.capsules}
    assert _covered_2d(out.cloth, caps["waist"].a[:2])


@pytest.mark.slow
def test_grasp_off_the_cloth_changes_nothing(scene):
    out = scene.apply([0.0, -1.0, 0.0, 0.5])  # above the head: no blanket there
    assert not out.grasp_valid
    np.testing.assert_array_equal(out.cloth, scene.cloth)


@pytest.mark.slow
def test_exploding_cloth_raises_named_error():
    with pytest.raises(ClothExplodedError):
        make_scene("training", 0, {"elastic_stiffness": 20.0})
