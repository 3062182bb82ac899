"""The geometric baseline: each strategy's grasp, pull direction and bounds, on a flat sheet."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from robe.baselines.geometric import (
    ACTION_INSET,
    ACTION_SPACES,
    EDGE_WIDTH,
    GeometricPlan,
    geometric_action,
)
from robe.geometry.bed import BED_X, BED_Y, BED_Z
from robe.geometry.body import TARGETS
from robe.geometry.pose import DEFAULT_POSE, JOINTS

J = {name: k for k, name in enumerate(JOINTS)}
POSE = DEFAULT_POSE.reshape(14, 2)
LOWER = ("right_lower_leg", "right_leg", "left_lower_leg", "left_leg", "both_lower_legs")
LOWER_ALL = (*LOWER, "lower_body")


def _sheet(x0: float = -0.62, x1: float = 0.62, y0: float = -0.65, y1: float = 1.05) -> np.ndarray:
    """A flat sheet voxelised on a 5 cm lattice (as the processed cloth of an unfolded sheet)."""
    x = np.arange(x0, x1 + 1e-9, 0.05)
    y = np.arange(y0, y1 + 1e-9, 0.05)
    gx, gy = np.meshgrid(x, y)
    return np.stack([gx.ravel(), gy.ravel()], axis=1)


SHEET = _sheet()


def _angle(u: np.ndarray, v: np.ndarray) -> float:
    """Angle between two 2D vectors, degrees."""
    c = float(u @ v) / float(np.linalg.norm(u) * np.linalg.norm(v))
    return float(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))


def _clip(point: np.ndarray) -> np.ndarray:
    """A 2D point clipped into the sim space, ACTION_INSET inside."""
    low, high = ACTION_SPACES["sim"]
    return np.clip(point, low[:2] + ACTION_INSET, high[:2] - ACTION_INSET)


def _mid(*names: str) -> np.ndarray:
    return POSE[[J[n] for n in names]].mean(axis=0)


P1 = {
    "right_lower_leg": POSE[J["right_ankle"]],
    "right_leg": POSE[J["right_ankle"]],
    "left_lower_leg": POSE[J["left_ankle"]],
    "left_leg": POSE[J["left_ankle"]],
    "both_lower_legs": _mid("right_ankle", "left_ankle"),
    "lower_body": _mid("right_ankle", "left_ankle"),
}
P2 = {
    "right_lower_leg": POSE[J["right_knee"]],
    "right_leg": POSE[J["right_hip"]],
    "left_lower_leg": POSE[J["left_knee"]],
    "left_leg": POSE[J["left_hip"]],
    "both_lower_legs": _mid("right_knee", "left_knee"),
    "lower_body": _mid("right_hip", "left_hip"),
}


@pytest.mark.parametrize("target", LOWER_ALL)
def test_lower_body_grasps_the_end_and_pulls_to_the_head_along_the_limb(target: str) -> None:
    plan = geometric_action(DEFAULT_POSE, SHEET, target)
    assert plan.strategy == "lower_body"
    np.testing.assert_allclose(plan.grasp, P1[target], atol=1e-12)
    np.testing.assert_allclose(plan.p2, P2[target], atol=1e-12)
    assert plan.release[1] < plan.grasp[1]  # toward the head
    pull = plan.release - plan.grasp
    limb = P2[target] - P1[target]
    # release - grasp = p2 - e with e within EDGE_WIDTH of the limb's line through p2.
    bound = np.degrees(np.arcsin(EDGE_WIDTH / np.linalg.norm(plan.p2 - plan.edge)))
    assert _angle(pull, limb) <= bound
    assert _angle(pull, limb) < 5.0
    # The pull folds the sheet past p2 (the knee for a lower leg), not just onto it.
    assert np.linalg.norm(pull) > np.linalg.norm(limb)


@pytest.mark.parametrize("target", LOWER_ALL)
def test_lower_body_release_mirrors_the_edge_through_the_midpoint(target: str) -> None:
    plan = geometric_action(DEFAULT_POSE, SHEET, target)
    assert plan.edge is not None
    assert not plan.edge_fallback
    np.testing.assert_allclose(plan.release, 2 * plan.midpoint - plan.edge, atol=1e-12)
    assert plan.edge[1] == pytest.approx(SHEET[:, 1].max())  # the sheet's foot edge


@pytest.mark.parametrize(("target", "side"), [("right_arm", 1.0), ("left_arm", -1.0)])
def test_arm_grasps_the_edge_beside_the_arm_and_pulls_normal_to_it(target: str, side: float):
    plan = geometric_action(DEFAULT_POSE, SHEET, target)
    prefix = target.removesuffix("_arm")
    wrist, shoulder = POSE[J[f"{prefix}_wrist"]], POSE[J[f"{prefix}_shoulder"]]
    arm = shoulder - wrist
    assert plan.strategy == "arm"
    # The edge is a cloth point on the sheet's boundary on the arm's side, beyond the wrist.
    assert plan.edge is not None
    assert np.min(np.linalg.norm(SHEET - plan.edge, axis=1)) < 1e-12
    edge_x = SHEET[:, 0].max() if side > 0 else SHEET[:, 0].min()
    assert plan.edge[0] == pytest.approx(edge_x)
    assert abs(plan.grasp[0]) > abs(wrist[0])
    assert side * plan.grasp[0] > 0
    np.testing.assert_allclose(plan.grasp, _clip(plan.edge))
    # The search direction is normal to the arm, away from the midline.
    assert _angle(plan.direction, arm) == pytest.approx(90.0, abs=1e-9)
    assert side * plan.direction[0] > 0
    # The unclipped pull e -> m + (m - e) is normal to the arm within the 4 cm band.
    bound = np.degrees(np.arcsin(EDGE_WIDTH / np.linalg.norm(plan.edge - plan.midpoint)))
    assert abs(_angle(plan.midpoint - plan.edge, arm) - 90.0) <= bound
    # The action (grasp clipped onto the bed) still pulls toward the midline, near-normally.
    pull = plan.release - plan.grasp
    assert side * pull[0] < 0
    assert abs(_angle(pull, arm) - 90.0) < 15.0


def test_arm_direction_points_away_from_the_body_when_the_arm_is_raised() -> None:
    pose = POSE.copy()
    pose[J["right_wrist"]] = (0.20, -0.98)  # arm above the head, along -y
    pose[J["right_elbow"]] = (0.20, -0.80)
    plan = geometric_action(pose, SHEET, "right_arm")
    assert plan.direction[0] > 0.99
    assert plan.grasp[0] > pose[J["right_shoulder"], 0]


def test_upper_body_grasps_between_the_shoulders_and_pulls_to_the_feet() -> None:
    plan = geometric_action(DEFAULT_POSE, SHEET, "upper_body")
    rs, ls = POSE[J["right_shoulder"]], POSE[J["left_shoulder"]]
    assert plan.strategy == "upper_body"
    np.testing.assert_allclose(plan.grasp, (rs + ls) / 2, atol=1e-12)
    assert min(rs[0], ls[0]) < plan.grasp[0] < max(rs[0], ls[0])
    assert plan.release[1] > plan.grasp[1]  # toward the feet
    axis = _mid("right_hip", "left_hip") - plan.grasp
    assert _angle(plan.release - plan.grasp, axis) < 5.0
    assert plan.edge is not None
    assert plan.edge[1] == pytest.approx(SHEET[:, 1].min())  # the sheet's head edge


def test_entire_body_pulls_from_the_shoulders_to_the_foot_of_the_bed() -> None:
    plan = geometric_action(DEFAULT_POSE, SHEET, "entire_body")
    assert plan.strategy == "upper_body"
    assert plan.edge is None
    np.testing.assert_allclose(plan.grasp, _mid("right_shoulder", "left_shoulder"), atol=1e-12)
    assert plan.release[1] == pytest.approx(BED_Y - ACTION_INSET)
    assert plan.release[0] == pytest.approx(0.0, abs=1e-12)


def test_entire_body_release_is_on_the_tilted_bisector() -> None:
    pose = POSE.copy()
    pose[:, 0] += 0.1 * (pose[:, 1] - pose[J["upper_chest"], 1])  # lean the body
    plan = geometric_action(pose, SHEET, "entire_body")
    m, t = plan.midpoint, plan.direction
    r = np.array([m[0] + (BED_Y - m[1]) * t[0] / t[1], BED_Y])
    assert abs(r[0]) < BED_X  # the lean keeps the bisector's foot on the bed
    np.testing.assert_allclose(plan.release, _clip(r))
    assert abs(t[0] * (plan.release[1] - m[1]) - t[1] * (plan.release[0] - m[0])) < 2e-3


@pytest.mark.parametrize("space", sorted(ACTION_SPACES))
@pytest.mark.parametrize("target", TARGETS)
def test_every_action_is_inside_the_action_space(target: str, space: str) -> None:
    plan = geometric_action(DEFAULT_POSE, SHEET, target, action_space=space)
    low, high = ACTION_SPACES[space]
    assert isinstance(plan, GeometricPlan)
    assert plan.action.shape == (4,)
    assert np.all(plan.action > low)
    assert np.all(plan.action < high)
    if space == "robot":
        assert 0 < plan.action[0] < BED_X
        assert 0 < plan.action[2] < BED_X
        assert plan.action[1] > -BED_Y / 2


def test_action_spaces_match_the_spec() -> None:
    np.testing.assert_allclose(ACTION_SPACES["sim"][0], [-0.44, -1.05, -0.44, -1.05])
    np.testing.assert_allclose(ACTION_SPACES["sim"][1], [0.44, 1.05, 0.44, 1.05])
    np.testing.assert_allclose(ACTION_SPACES["robot"][0], [0.0, -0.525, 0.0, -1.05])
    np.testing.assert_allclose(ACTION_SPACES["robot"][1], [0.44, 1.05, 0.44, 1.05])


@pytest.mark.parametrize("target", TARGETS)
def test_deterministic_and_independent_of_point_order(target: str) -> None:
    a = geometric_action(DEFAULT_POSE, SHEET, target).action
    b = geometric_action(DEFAULT_POSE.reshape(14, 2), SHEET, target).action
    shuffled = SHEET[np.random.default_rng(0).permutation(len(SHEET))]
    c = geometric_action(DEFAULT_POSE, shuffled, target).action
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(a, c)


@pytest.mark.parametrize("target", TARGETS)
def test_mirrored_scene_gives_the_mirrored_action(target: str) -> None:
    sheet = _sheet(-0.60, 0.60)  # symmetric about x = 0
    flip = np.array([-1.0, 1.0])
    pose = POSE.copy()
    pose[:6], pose[6:12] = POSE[6:12], POSE[:6]  # swap sides ...
    pose = pose * flip  # ... and mirror
    mirror = {"right": "left", "left": "right"}
    side, _, rest = target.partition("_")
    other = f"{mirror[side]}_{rest}" if side in mirror else target
    a = geometric_action(DEFAULT_POSE, sheet, target).action
    b = geometric_action(pose.ravel(), sheet * flip, other).action
    np.testing.assert_allclose(b, a * np.tile(flip, 2), atol=1e-12)


@pytest.mark.parametrize("target", TARGETS)
def test_no_cloth_falls_back_to_the_bed_edge(target: str) -> None:
    plan = geometric_action(DEFAULT_POSE, np.empty((0, 2)), target)
    low, high = ACTION_SPACES["sim"]
    assert np.all((plan.action > low) & (plan.action < high))
    if target == "entire_body":
        assert plan.edge is None
        return
    assert plan.edge_fallback
    assert plan.edge is not None
    # On the mattress boundary, along the search direction from the midpoint.
    on_x = np.isclose(abs(plan.edge[0]), BED_X)
    on_y = np.isclose(abs(plan.edge[1]), BED_Y)
    assert on_x or on_y
    rel = plan.edge - plan.midpoint
    assert rel @ plan.direction > 0
    assert abs(rel[0] * plan.direction[1] - rel[1] * plan.direction[0]) < 1e-9


def test_far_cloth_falls_back_and_3d_cloth_is_accepted() -> None:
    far = _sheet(-0.62, -0.40)  # only on the left side: nothing beside the right arm
    plan = geometric_action(DEFAULT_POSE, far, "right_arm")
    assert plan.edge_fallback
    assert plan.edge is not None
    assert plan.edge[0] == pytest.approx(BED_X)
    cloth3 = np.column_stack([SHEET, np.full(len(SHEET), 0.58)])
    np.testing.assert_array_equal(
        geometric_action(DEFAULT_POSE, cloth3, "right_leg").action,
        geometric_action(DEFAULT_POSE, SHEET, "right_leg").action,
    )


def test_plan_arrays_are_read_only() -> None:
    plan = geometric_action(DEFAULT_POSE, SHEET, "right_arm")
    with pytest.raises(ValueError, match="read-only"):
        plan.action[0] = 0.0


def _degenerate() -> np.ndarray:
    pose = POSE.copy()
    pose[J["right_wrist"]] = pose[J["right_shoulder"]]
    return pose


@pytest.mark.parametrize(
    ("pose", "cloth", "target", "space", "match"),
    [
        (np.zeros(27), SHEET, "right_arm", "sim", "shape"),
        (np.zeros((2, 14)), SHEET, "right_arm", "sim", "shape"),
        (np.where(np.arange(28) == 3, np.nan, DEFAULT_POSE), SHEET, "right_arm", "sim", "NaN"),
        (DEFAULT_POSE, SHEET, "head", "sim", "unknown target"),
        (DEFAULT_POSE, SHEET, "right_arm", "real", "unknown action space"),
        (DEFAULT_POSE, SHEET[:, :1], "right_arm", "sim", "cloud"),
        (DEFAULT_POSE, np.full((3, 2), np.nan), "right_arm", "sim", "cloud"),
        (_degenerate(), SHEET, "right_arm", "sim", "degenerate"),
    ],
)
def test_bad_inputs_raise(pose, cloth, target: str, space: str, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        geometric_action(pose, cloth, target, action_space=space)


def _draped(y0: float = -0.65) -> np.ndarray:
    """A 3D blanket over the bed whose sides hang down past the mattress edges."""
    flat = _sheet(-0.44, 0.44, y0, 1.05)
    top = np.column_stack([flat, np.full(len(flat), BED_Z + 0.01)])
    z = np.arange(BED_Z - 0.02, BED_Z - 0.2, -0.05)
    y = np.arange(y0, 1.05 + 1e-9, 0.05)
    gy, gz = np.meshgrid(y, z)
    sides = [
        np.column_stack([np.full(gy.size, sx), gy.ravel(), gz.ravel()]) for sx in (-0.45, 0.45)
    ]
    return np.concatenate([top, *sides])


@pytest.mark.parametrize(("target", "sign"), [("right_arm", 1.0), ("left_arm", -1.0)])
def test_arm_edge_is_on_the_top_surface_not_the_hanging_flap(target: str, sign: float) -> None:
    plan = geometric_action(DEFAULT_POSE, _draped(), target)
    assert sign * plan.edge[0] == pytest.approx(0.44, abs=0.04)  # the mattress edge
    midline = _mid("right_shoulder", "left_shoulder")[0]
    assert sign * (plan.release[0] - midline) > -0.05  # toward the midline, not far past it


def test_a_grasp_with_no_cloth_under_it_moves_along_the_pull_to_the_cloth() -> None:
    low = _draped(y0=-0.52)  # the blanket's top edge 8 cm below the shoulder line
    for target in ("upper_body", "entire_body"):
        plan = geometric_action(DEFAULT_POSE, low, target)
        assert plan.snapped
        assert plan.grasp[1] == pytest.approx(-0.52, abs=0.01)  # the blanket's edge
        np.testing.assert_allclose(plan.p1, _mid("right_shoulder", "left_shoulder"))
    covered = geometric_action(DEFAULT_POSE, _draped(), "upper_body")
    assert not covered.snapped
    np.testing.assert_allclose(covered.grasp, covered.p1)
    # A leg target whose ankle the blanket leaves bare: the grasp moves up the leg.
    short = _sheet(-0.62, 0.62, -0.65, 0.60)
    leg = geometric_action(DEFAULT_POSE, short, "right_leg")
    assert leg.snapped
    assert leg.grasp[1] == pytest.approx(0.60, abs=0.01)
    assert leg.grasp[1] < leg.p1[1]


def test_a_plan_names_its_fallbacks() -> None:
    assert geometric_action(DEFAULT_POSE, SHEET, "upper_body").fallback == ""
    assert geometric_action(DEFAULT_POSE, np.empty((0, 2)), "right_arm").fallback == "edge"
    assert geometric_action(DEFAULT_POSE, _draped(y0=-0.52), "upper_body").fallback == "snapped"
    both = GeometricPlan(np.zeros(4), "lower_body", "right_leg", *np.zeros((4, 2)), None)
    assert replace(both, edge_fallback=True, snapped=True).fallback == "edge+snapped"


def test_the_fallbacks_reach_the_records_and_the_diagnostics(monkeypatch, tmp_path) -> None:
    """Two stand-in scenes: the blanket pushed off the right side (the right arm's edge search
    finds no cloth and takes the bed's edge), and pulled 30 cm toward the feet (nothing under
    the point between the shoulders: the grasp moves down to the blanket)."""
    from helpers import FoldScene

    from robe.evaluation import rollouts, tables
    from robe.evaluation.records import load_records

    def scene(seed: int) -> FoldScene:
        out = FoldScene()
        out._cloth[:, :2] += [-0.6, 0.0] if seed == 1 else [0.0, 0.3]
        return out

    monkeypatch.setattr(rollouts, "rollout_plan", lambda *a: [(1, "right_arm"), (2, "upper_body")])
    monkeypatch.setattr(rollouts, "settled_scene", lambda d, seed, *a, **k: (scene(seed), seed))
    params = rollouts.EvalParams("geometric", (rollouts.MethodSpec("geometric"),), "training", 0, 2)
    records = rollouts.evaluate_shard(params)
    assert [r["fallback"] for r in records] == ["edge", "snapped"]
    df = load_records(rollouts.write_records(records, tmp_path / "shard.parquet"))
    long = tables.table1_long(df, "gnn2d", "fscore-warm")
    cell = long[(long["distribution"] == "training") & (long["label"] == "Geometric")].iloc[0]
    assert (cell["fallback_edge"], cell["fallback_snapped"]) == (1, 1)
    header, rows = tables._diagnostics_display(long)
    row = dict(zip(header, next(r for r in rows if r[1] == "Geometric"), strict=True))
    assert row["Geometric fallbacks (edge / grasp snapped)"] == "1 / 1"


def _grasp_survey(dist: str) -> tuple[int, int, list[float], list[float]]:
    """Geometric grasps of 10 settled scenes x 10 targets of one distribution: how many hold
    cloth, of how many, and per arm target the edge's and the release's distance from the
    body's midline as the test below reads them."""
    from robe.sim.distributions import make_scene

    valid, total, arm_edges, arm_overshoot = 0, 0, [], []
    for seed in range(10):
        with make_scene(dist, 1000 + seed) as scene:
            cloud, joints = scene.surface, scene.pose.reshape(14, 2)
            for target in TARGETS:
                plan = geometric_action(scene.pose, cloud, target)
                total += 1
                valid += scene.grasp_point(plan.grasp) is not None
                if plan.strategy == "arm":
                    sign = 1.0 if target.startswith("right") else -1.0
                    top = (joints[J["right_shoulder"]] + joints[J["left_shoulder"]]) / 2
                    bottom = (joints[J["right_hip"]] + joints[J["left_hip"]]) / 2
                    axis = (bottom - top) / np.linalg.norm(bottom - top)
                    side = np.array([axis[1], -axis[0]])  # the person's right
                    edge = sign * float((plan.edge - top) @ side)
                    mid = sign * float((plan.midpoint - top) @ side)
                    past = -sign * float((plan.release - top) @ side)
                    arm_edges.append(edge)
                    arm_overshoot.append(past - (edge - 2 * mid))
    return valid, total, arm_edges, arm_overshoot


@pytest.mark.slow
def test_geometric_grasps_hold_cloth_on_every_distribution() -> None:
    """10 settled scenes x 10 targets on each of the five distributions: the simulator finds
    cloth under >= 99% of the geometric grasps, and an arm's edge is the mattress-top edge,
    not the hanging flap that unfolding lays out at |x| ~ 0.71.

    The release is the edge mirrored through the arm's midpoint (the reference's rule), so it
    passes the body's midline by (edge - 2 * arm midpoint) measured from it: 6-24 cm for arms
    lying beside the body (their midpoint 0.11-0.19 m out, the edge at 0.45), up to 41 cm for
    arms raised beside the head. What the rule bounds, and what is asserted, is that distance.
    The distributions are surveyed two at a time (50 settles: about 3 minutes on one core)."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    from robe.sim.distributions import DISTRIBUTIONS

    spawn = multiprocessing.get_context("spawn")  # no fork of a process holding torch threads
    with ProcessPoolExecutor(max_workers=2, mp_context=spawn) as pool:
        surveys = list(pool.map(_grasp_survey, DISTRIBUTIONS))
    valid, total = sum(s[0] for s in surveys), sum(s[1] for s in surveys)
    arm_edges = [e for s in surveys for e in s[2]]
    arm_overshoot = [o for s in surveys for o in s[3]]
    assert valid / total >= 0.99, f"{valid}/{total} grasps on the cloth"
    assert max(arm_edges) < BED_X + 0.05, f"an arm's edge {max(arm_edges):.3f} m out: the flap"
    # Clipping into the action space only ever shortens the mirrored pull.
    assert max(arm_overshoot) < 0.01, f"releases {max(arm_overshoot):.3f} m past the mirror"
