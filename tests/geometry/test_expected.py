"""Expected coverage (robe.geometry.expected, the planner's ``-expected<s>``): a smooth
objective of expected counts that meets the hard one where every probability is 0 or 1."""

from __future__ import annotations

import json
from dataclasses import asdict, replace

import numpy as np
import pytest
from helpers import EXAMPLES

from robe.cli import main
from robe.geometry.expected import coverage_probability
from robe.geometry.objective import READINGS, covered_batch, f1_batch, objective_terms_batch
from robe.geometry.pose import DEFAULT_BODY, DEFAULT_POSE
from robe.planning.problem import Problem
from robe.planning.settings import PlanConfig, planner_settings


def sheet() -> np.ndarray:
    """A flat 4.5 cm blanket lattice over the bed's lower part, a raw (N, 3) cloud."""
    xs, ys = np.arange(-0.62, 0.63, 0.045), np.arange(-0.6, 1.05, 0.045)
    gx, gy = np.meshgrid(xs, ys)
    return np.stack([gx.ravel(), gy.ravel(), np.full(gx.size, 0.75)], 1)


def outcomes(problem: Problem, n: int = 6, seed: int = 0):
    """``n`` fixed actions and predicted displacements: the blanket's nodes moved by a
    smooth field, as a displacement model would move them."""
    rng = np.random.default_rng(seed)
    actions = np.column_stack(
        [rng.uniform(-0.4, 0.4, n), rng.uniform(-0.2, 0.8, n), rng.uniform(-0.4, 0.4, (n, 2))]
    )
    y = problem.nodes[:, 1]
    disp = np.stack(
        [
            np.column_stack([np.full_like(y, dx), dy * (y > cut)])
            for dx, dy, cut in rng.normal(size=(n, 3)) * 0.3
        ]
    )
    return actions, disp


@pytest.fixture(scope="module", params=READINGS)
def problem(request):
    return Problem(
        sheet(), DEFAULT_POSE, DEFAULT_BODY, "lower_body", PlanConfig(reading=request.param)
    )


def test_the_hard_planner_scores_as_the_hard_objective(problem):
    """No part, no change: every planner of the configs keeps expected = 0, and its score is
    the hard objective of the hard coverage, value for value."""
    assert PlanConfig().expected == 0.0
    assert planner_settings("fscore-warm")["expected"] == 0.0
    actions, disp = outcomes(problem)
    total, terms, _, after = problem.score(actions, disp)
    assert after.dtype == bool
    valid = problem.grasp_valid(actions)
    final_want = problem.nodes[None] + np.where(valid[:, None, None], disp, 0.0)
    want = objective_terms_batch(
        problem.points,
        problem.roles,
        problem.target,
        problem.before,
        covered_batch(problem.points, final_want[..., :2], problem.cfg.cover_radius),
        actions,
        reading=problem.cfg.reading,
    )
    for k, v in asdict(want).items():
        np.testing.assert_array_equal(asdict(terms)[k], v)
    np.testing.assert_array_equal(total, np.where(problem.forbidden(actions), -1000.0, want.total))


def test_certain_probabilities_give_the_hard_terms(problem):
    actions, disp = outcomes(problem)
    after = problem.score(actions, disp)[3]
    hard = objective_terms_batch(
        problem.points, problem.roles, problem.target, problem.before, after, actions,
        reading=problem.cfg.reading,
    )  # fmt: skip
    soft = objective_terms_batch(
        problem.points, problem.roles, problem.target, problem.before, after.astype(float),
        actions, reading=problem.cfg.reading,
    )  # fmt: skip
    for k, v in asdict(hard).items():
        np.testing.assert_allclose(asdict(soft)[k], v, rtol=1e-12, atol=1e-9)


def test_a_small_sigma_approaches_the_hard_counts(problem):
    actions, disp = outcomes(problem)
    hard = problem.score(actions, disp)
    soft = replace_sigma(problem, 1e-6).score(actions, disp)
    np.testing.assert_allclose(soft[3], hard[3], atol=1e-6)
    np.testing.assert_allclose(soft[0], hard[0], atol=1e-3)
    # A larger error blurs the step: fewer certain points.
    blurred = replace_sigma(problem, 0.05).score(actions, disp)[3]
    certain = (blurred < 1e-6) | (blurred > 1 - 1e-6)
    assert certain.sum() < certain.size


def replace_sigma(problem: Problem, sigma: float) -> Problem:
    cfg = replace(problem.cfg, expected=sigma)
    return Problem(sheet(), DEFAULT_POSE, DEFAULT_BODY, problem.target, cfg)


def test_expected_counts_lie_between_none_and_all_points():
    problem = Problem(sheet(), DEFAULT_POSE, DEFAULT_BODY, "lower_body", PlanConfig(expected=0.03))
    actions, disp = outcomes(problem, n=8, seed=2)
    p = problem.score(actions, disp)[3]
    assert p.dtype == float
    assert np.all((p >= 0) & (p <= 1))
    bare = (1 - p) * problem.target_mask
    assert np.all((bare.sum(1) >= 0) & (bare.sum(1) <= problem.target_mask.sum()))
    f1 = f1_batch(problem.target_mask, problem.before, p, problem.head_mask)
    assert np.all((f1 >= 0) & (f1 <= 1))
    assert problem.f1(p[0]) == pytest.approx(f1[0])
    # At distance 0 a point is covered with Phi(radius / sigma), at the radius with 1/2.
    cloth = np.zeros((1, 1, 2))
    got = coverage_probability(np.array([[0.0, 0.0], [0.05, 0.0]]), cloth, 0.05, 0.05)
    np.testing.assert_allclose(got, [[0.8413447, 0.5]], atol=1e-6)
    # The reference F-score of hard rows, read as probabilities, is the hard one.
    hard = p > 0.5
    np.testing.assert_allclose(
        f1_batch(problem.target_mask, problem.before, hard.astype(float), problem.head_mask),
        f1_batch(problem.target_mask, problem.before, hard, problem.head_mask),
    )


def test_bad_sigma_is_a_clear_error():
    with pytest.raises(ValueError, match="plan expected must be >= 0 m"):
        PlanConfig(expected=-0.01)
    with pytest.raises(ValueError, match="sigma must be > 0 m"):
        coverage_probability(np.zeros((1, 2)), np.zeros((1, 1, 2)), 0.05, 0.0)


def test_the_shipped_model_plans_the_example_scene_on_expected_coverage(capsys):
    args = ["plan", "--cloud", str(EXAMPLES / "cloud.npy"), "--pose"]
    args += [str(EXAMPLES / "person.json"), "--target", "right_arm", "--iterations", "2"]
    assert main([*args, "--planner", "fscore-warm-expected0.03"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["action"]) == 4
    assert 0.0 <= out["predicted_f1"] <= 1.0


def test_an_ensemble_scores_its_members_on_expected_coverage():
    from robe.planning.problem import population_objective

    problem = Problem(sheet(), DEFAULT_POSE, DEFAULT_BODY, "lower_body", PlanConfig(expected=0.03))
    actions, disp = outcomes(problem, n=4, seed=3)
    one = problem.score(actions, disp)[0]
    # Two members that agree: the mean is the member's, the spread 0.
    np.testing.assert_allclose(
        population_objective(problem, actions, np.stack([disp] * 2), 1.0), one
    )
