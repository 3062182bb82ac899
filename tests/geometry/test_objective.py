"""Coverage, the objective O (both readings) and the F-score, on hand-computed cases."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from robe.geometry.body import SEGMENTS, TARGETS, body_points, head_mask, target_mask
from robe.geometry.objective import (
    COVER_RADIUS,
    DEFAULT_READING,
    READINGS,
    ObjectiveTerms,
    covered,
    covered_batch,
    f_score,
    gamma,
    objective,
    objective_batch,
    objective_terms_batch,
    point_roles,
)
from robe.geometry.pose import DEFAULT_POSE

BODY = body_points(DEFAULT_POSE)
SHORT = np.array([0.0, 0.0, 0.3, 0.4])  # 0.5 m action

# A tiny body: 2 target points (right hand), 3 non-target (torso), 1 head.
HAND, TORSO, HEAD = SEGMENTS.index("right_hand"), SEGMENTS.index("torso"), SEGMENTS.index("head")
TINY_POINTS = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 2.0], [3.0, 0.0], [1.0, 1.0], [5.0, 5.0]])
TINY_SEGMENTS = np.array([HAND, HAND, TORSO, TORSO, TORSO, HEAD])
ALL = np.ones(6, bool)


def outcome(target: str = "right_arm") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Before: everything covered but the head; after: the target bared, nothing else."""
    t = target_mask(target, BODY.segments)
    h = head_mask(BODY.segments)
    before = ~h
    return t, before, before & ~t


# --- covered -------------------------------------------------------------------------------


def test_covered_boundary_is_strict() -> None:
    pts = np.array([[0.0, 0.0], [10.0, 10.0], [3.0, 4.0]])
    cloth = np.array([[1.0, 0.0], [3.0, 3.5]])
    np.testing.assert_array_equal(covered(pts, cloth, radius=1.0), [False, False, True])
    np.testing.assert_array_equal(covered(pts, cloth, radius=1.0 + 1e-9), [True, False, True])


def test_covered_ignores_z_and_handles_empty_cloth() -> None:
    pts = np.array([[0.0, 0.0]])
    np.testing.assert_array_equal(covered(pts, np.array([[0.01, 0.0, 9.0]])), [True])
    np.testing.assert_array_equal(covered(pts, np.zeros((0, 2))), [False])
    assert COVER_RADIUS == 0.05


@pytest.mark.parametrize(
    ("pts", "cloth", "match"),
    [
        (np.zeros((3, 3)), np.zeros((4, 2)), "points must have shape"),
        (np.zeros(3), np.zeros((4, 2)), "points must have shape"),
        (np.zeros((3, 2)), np.zeros((4, 4)), "cloth_2d must have shape"),
        (np.full((3, 2), np.nan), np.zeros((4, 2)), "NaN"),
    ],
)
def test_covered_validation(pts: np.ndarray, cloth: np.ndarray, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        covered(pts, cloth)


def test_covered_batch_equals_covered() -> None:
    rng = np.random.default_rng(0)
    cloths = rng.uniform([-0.44, -1.05], [0.44, 1.05], size=(8, 1000, 2))
    cloths[0, :5] = BODY.points[:5] + np.array([COVER_RADIUS, 0.0])  # on the boundary
    batch = covered_batch(BODY.points, cloths)
    assert batch.shape == (8, 384)
    assert batch.dtype == bool
    for b in range(8):
        np.testing.assert_array_equal(batch[b], covered(BODY.points, cloths[b]))
    assert 0 < batch.mean() < 1
    np.testing.assert_array_equal(
        covered_batch(torch.tensor(BODY.points), torch.tensor(cloths)), batch
    )
    # Integer geometry makes the strict boundary exact in both.
    grid = np.array([[[1.0, 0.0], [7.0, 7.0]], [[0.5, 0.0], [9.0, 9.0]]])
    np.testing.assert_array_equal(covered_batch([[0.0, 0.0]], grid, radius=1.0), [[False], [True]])
    with pytest.raises(ValueError, match="cloths must have shape"):
        covered_batch(BODY.points, cloths[0])


# --- objective -----------------------------------------------------------------------------


@pytest.mark.parametrize("reading", READINGS)
@pytest.mark.parametrize("target", TARGETS)
def test_perfect_outcome_scores_100(target: str, reading: str) -> None:
    _, before, after = outcome(target)
    terms = objective(BODY.points, BODY.segments, target, before, after, SHORT, reading=reading)
    assert terms.total == pytest.approx(100.0)
    assert terms.target == pytest.approx(100.0)
    assert terms.nontarget == terms.head == terms.distance == 0.0


@pytest.mark.parametrize("reading", READINGS)
def test_nothing_uncovered_scores_0(reading: str) -> None:
    cov = ~head_mask(BODY.segments)  # all covered but the head, before and after
    terms = objective(BODY.points, BODY.segments, "right_leg", cov, cov, SHORT, reading=reading)
    assert terms == ObjectiveTerms(0.0, 0.0, 0.0, 0.0, 0.0)
    # A head covered throughout: the paper counts the final state, the reference new cover.
    cov = np.ones(384, bool)
    terms = objective(BODY.points, BODY.segments, "right_leg", cov, cov, SHORT, reading=reading)
    assert terms.target == 0.0
    assert terms.total == (-200.0 if reading == "paper" else 0.0)


def test_default_reading_is_the_reference() -> None:
    """The objective behind the paper's tables is the planner's default."""
    assert DEFAULT_READING == "reference"


def tiny(reading: str, before: np.ndarray, after: np.ndarray, **kw: float):
    return objective(
        TINY_POINTS, TINY_SEGMENTS, "right_arm", before, after, SHORT, reading=reading, **kw
    )


def test_tiny_paper_reading_by_hand() -> None:
    # Target bared; non-target (0, 2) (d = 2) and (1, 1) (d = 1) bared; head covered.
    # |chi_t| = 2, |chi_n| + |chi_h| = 4: Xi = 2 / (0.05 * 4) = 10.
    after = np.array([False, False, False, True, False, True])
    terms = tiny("paper", ALL, after)
    assert terms.target == pytest.approx(100.0)
    assert terms.nontarget == pytest.approx(-(2 + 1) * 10)
    assert terms.head == pytest.approx(-200.0)  # head covered after (the paper counts state)
    assert terms.total == pytest.approx(100 - 30 - 200)
    # Already-bare points count too, so covered_before changes nothing.
    before = np.array([True, True, False, True, True, False])
    assert tiny("paper", before, after) == terms
    assert tiny("paper", None, after) == terms
    # Weights: alpha scales O_t and O_h, phi / 100 scales O_n.
    weighted = tiny("paper", ALL, after, alpha=50.0, phi=200.0)
    assert (weighted.target, weighted.nontarget, weighted.head) == pytest.approx((50, -60, -100))


def test_tiny_reference_reading_by_hand() -> None:
    after = np.array([False, False, False, True, False, True])
    # -(100 / (0.05 * 4)) * (2 + 1); head was covered before too: no head penalty.
    terms = tiny("reference", ALL, after)
    assert terms.nontarget == pytest.approx(-500.0 * 3)
    assert terms.head == 0.0
    # (0, 2) was already bare: only (1, 1) counts; the head is newly covered.
    before = np.array([True, True, False, True, True, False])
    terms = tiny("reference", before, after)
    assert terms.nontarget == pytest.approx(-500.0)
    assert terms.head == pytest.approx(-200.0)
    assert terms.total == pytest.approx(100 - 500 - 200)
    with pytest.raises(ValueError, match="needs covered_before"):
        tiny("reference", None, after)


@pytest.mark.parametrize(
    ("length", "paper", "reference"),
    [(1.4, 0.0, 0.0), (1.5, 0.0, -150.0), (1.6, -150.0, -150.0)],
)
def test_distance_penalty(length: float, paper: float, reference: float) -> None:
    _, before, after = outcome()
    action = np.array([0.0, -0.75, 0.0, -0.75 + length])
    for reading, want in (("paper", paper), ("reference", reference)):
        terms = objective(
            BODY.points, BODY.segments, "right_arm", before, after, action, reading=reading
        )
        assert terms.distance == want
        assert terms.total == pytest.approx(100.0 + want)
    kw = {"length_penalty": 10.0, "max_length": 1.0}
    terms = objective(BODY.points, BODY.segments, "right_arm", before, after, action, **kw)
    assert terms.distance == -10.0


def test_head_term_on_the_body() -> None:
    t, before, after = outcome("upper_body")
    h = head_mask(BODY.segments)
    third = h & (np.cumsum(h) <= 6)  # 6 of 18 head points end covered
    for reading in READINGS:
        terms = objective(
            BODY.points, BODY.segments, "upper_body", before, after | third, SHORT, reading=reading
        )
        assert terms.head == pytest.approx(-200.0 / 3)
    # Covered before and after: only the paper reading penalises it.
    before_h = before | third
    paper = objective(
        BODY.points, BODY.segments, "upper_body", before_h, after | third, SHORT, reading="paper"
    )
    ref = objective(
        BODY.points,
        BODY.segments,
        "upper_body",
        before_h,
        after | third,
        SHORT,
        reading="reference",
    )
    assert paper.head == pytest.approx(-200.0 / 3)
    assert ref.head == 0.0
    assert t.sum() == 212


def test_nontarget_penalty_grows_with_distance() -> None:
    _t, before, after = outcome("right_arm")
    roles = point_roles(BODY.points, BODY.segments, "right_arm")
    near = np.flatnonzero(roles.nontarget)[np.argmin(roles.distance[roles.nontarget])]
    far = np.flatnonzero(roles.nontarget)[np.argmax(roles.distance[roles.nontarget])]
    costs = []
    for i in (near, far):
        bared = after.copy()
        bared[i] = False
        terms = objective(BODY.points, roles, "right_arm", before, bared, SHORT, reading="paper")
        costs.append(terms.nontarget)
    xi = 72 / (0.05 * (384 - 72))
    assert costs[0] == pytest.approx(-roles.distance[near] * xi)
    assert costs[1] == pytest.approx(-roles.distance[far] * xi)
    assert costs[1] < costs[0] <= 0


@pytest.mark.parametrize("reading", READINGS)
@pytest.mark.parametrize("target", ["right_arm", "both_lower_legs", "entire_body"])
def test_objective_batch_equals_objective(target: str, reading: str) -> None:
    rng = np.random.default_rng(1)
    before = rng.uniform(size=384) < 0.8
    after = rng.uniform(size=(8, 384)) < 0.5
    actions = rng.uniform(-1.05, 1.05, size=(8, 4))
    roles = point_roles(BODY.points, BODY.segments, target)
    batch = objective_batch(BODY.points, roles, target, before, after, actions, reading=reading)
    assert batch.shape == (8,)
    single = [
        objective(
            BODY.points, BODY.segments, target, before, after[b], actions[b], reading=reading
        ).total
        for b in range(8)
    ]
    np.testing.assert_array_equal(batch, single)
    terms = objective_terms_batch(
        BODY.points, roles, target, before, after, actions, reading=reading
    )
    np.testing.assert_allclose(
        terms.total, terms.target + terms.nontarget + terms.head + terms.distance
    )


def test_objective_validation() -> None:
    _, before, after = outcome()
    args = (BODY.points, BODY.segments, "right_arm")
    with pytest.raises(ValueError, match="unknown reading"):
        objective(*args, before, after, SHORT, reading="book")
    with pytest.raises(ValueError, match="unknown target"):
        objective(BODY.points, BODY.segments, "neck", before, after, SHORT)
    with pytest.raises(ValueError, match="covered_after must have shape"):
        objective(*args, before, after[:-1], SHORT)
    with pytest.raises(ValueError, match="bool"):
        objective(*args, before, after.astype(float), SHORT)
    with pytest.raises(ValueError, match="action must have shape"):
        objective(*args, before, after, SHORT[:3])
    with pytest.raises(ValueError, match="covered_before must have shape"):
        objective(*args, before[:5], after, SHORT)
    with pytest.raises(ValueError, match="segments must have shape"):
        objective(BODY.points, BODY.segments[:-1], "right_arm", before, after, SHORT)
    roles = point_roles(BODY.points, BODY.segments, "left_arm")
    with pytest.raises(ValueError, match="made for target 'left_arm'"):
        objective(BODY.points, roles, "right_arm", before, after, SHORT)
    with pytest.raises(ValueError, match="actions must have shape"):
        objective_batch(*args, before, np.stack([after] * 3), np.zeros((2, 4)))


# --- F-score -------------------------------------------------------------------------------


def gamma_loop(rho: int, w: float) -> float:
    return sum(w * i if w * i <= 1 else 1.0 for i in range(1, rho + 1))


def test_gamma_small_counts_by_hand() -> None:
    w = 38 / 384
    assert gamma(3, w) == pytest.approx(w * (1 + 2 + 3))
    assert gamma(0, w) == 0.0
    # w * 10 = 0.99 <= 1, w * 11 > 1: terms from i = 11 on are 1.
    assert gamma(12, w) == pytest.approx(w * 55 + 2)


@pytest.mark.parametrize("n_target", [1, 18, 38, 42, 72, 96, 128, 192, 366, 384])
def test_gamma_closed_form_equals_loop(n_target: int) -> None:
    w = n_target / 384
    rhos = np.arange(0, 400)
    np.testing.assert_allclose(gamma(rhos, w), [gamma_loop(int(r), w) for r in rhos], rtol=1e-12)


def test_f_score_perfect_and_empty() -> None:
    t, before, after = outcome("right_lower_leg")
    h = head_mask(BODY.segments)
    assert f_score(t, before, after, h) == (42, 0, 0.0, 1.0)
    cov = np.ones(384, bool)
    assert f_score(t, cov, cov, h) == (0, 42, 0.0, 0.0)


def test_f_score_by_hand() -> None:
    # A 38-point target of 384 with 18 head points; before the action everything but the head
    # is covered except two non-target points; 20 target points and 3 non-target points are
    # bared by the action.
    t = np.zeros(384, bool)
    t[:38] = True
    h = np.zeros(384, bool)
    h[-18:] = True
    before = ~h
    before[200:202] = False
    after = before.copy()
    after[:20] = False
    after[100:103] = False
    # Reference: 3 newly bared non-target points, w = 38 / (38 + 326) (326 = 384 - 38 - 18 - 2
    # non-target points covered before): gamma(3) = w (1 + 2 + 3).
    fs = f_score(t, before, after, h)
    w = 38 / (38 + 326)
    assert (fs.tp, fs.fn) == (20, 18)
    assert fs.fp == pytest.approx(6 * w)
    assert fs.f1 == pytest.approx(20 / (20 + 0.5 * (6 * w + 18)))
    # Paper text: all 5 bare non-target points, w = 38 / 384: gamma(5) = w * 15.
    paper = f_score(t, before, after, h, reading="paper")
    assert paper.fp == pytest.approx(38 / 384 * 15)
    assert paper.f1 == pytest.approx(20 / (20 + 0.5 * (38 / 384 * 15 + 18)))
    assert f_score(t, None, after, h, reading="paper") == paper
    # Head points never count, whatever they do.
    after[-18:] = False
    assert f_score(t, before, after, h) == fs
    assert f_score(t, before, after, h, reading="paper") == paper


def test_reference_weight_saturates_for_a_small_covered_body() -> None:
    # 10 target points, 10 non-target covered before: w = 0.5, gamma(4) = 0.5 + 1 + 1 + 1.
    t = np.zeros(30, bool)
    t[:10] = True
    before = np.zeros(30, bool)
    before[:20] = True
    after = before.copy()
    after[:10] = False
    after[10:14] = False
    assert f_score(t, before, after).fp == pytest.approx(3.5)


def test_f_score_validation() -> None:
    t, before, after = outcome()
    with pytest.raises(ValueError, match="unknown F-score reading"):
        f_score(t, before, after, reading="all")
    with pytest.raises(ValueError, match="covered_after must have shape"):
        f_score(t, before, after[:10])
    with pytest.raises(ValueError, match="target_mask must be a bool"):
        f_score(t.astype(int), before, after)
    with pytest.raises(ValueError, match="overlap"):
        f_score(t, before, after, t)
    with pytest.raises(ValueError, match="needs covered_before"):
        f_score(t, None, after)
