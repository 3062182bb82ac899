"""The closed loop: plan, execute, observe again; the stop rules and bad inputs."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import World, tiny_model

from robe.planning.cmaes import plan
from robe.planning.multistep import MAX_STEPS, check_steps, uncover
from robe.planning.settings import PlanConfig

CFG = PlanConfig(iterations=3, population=4)


def test_the_first_action_is_single_step_robe_and_the_loop_executes_what_it_plans():
    model, world = tiny_model(), World()
    scene = world.scene
    single = plan(model, scene.surface, scene.pose, scene.body, "right_leg", CFG)
    episode = uncover(
        model,
        world.observe,
        world.execute,
        scene.pose,
        scene.body,
        "right_leg",
        CFG,
        max_steps=3,
        min_gain=0.0,
    )
    np.testing.assert_array_equal(episode.actions[0], single.action)
    assert 1 <= episode.steps <= 3
    assert len(world.applied) == episode.steps == len(episode.plans)
    for done, planned in zip(world.applied, episode.actions, strict=True):
        np.testing.assert_array_equal(done, planned)
    assert episode.stopped in ("max_steps", "small_gain")


def test_a_large_min_gain_stops_after_the_first_action():
    model, world = tiny_model(), World()
    scene = world.scene
    episode = uncover(
        model,
        world.observe,
        world.execute,
        scene.pose,
        scene.body,
        "left_arm",
        CFG,
        max_steps=3,
        min_gain=2.0,
    )  # no F1 can gain 2
    assert episode.steps == 1
    assert episode.stopped == "small_gain"


def test_one_step_budget_acts_once():
    model, world = tiny_model(), World()
    scene = world.scene
    episode = uncover(
        model, world.observe, world.execute, scene.pose, scene.body, "upper_body", CFG, max_steps=1
    )
    assert episode.steps == 1
    assert episode.stopped == "max_steps"


@pytest.mark.parametrize(
    ("steps", "gain"), [(0, 0.02), (MAX_STEPS + 1, 0.02), (2.5, 0.02), (2, -0.1), (2, float("nan"))]
)
def test_bad_budgets_are_refused(steps, gain):
    with pytest.raises(ValueError, match=r"max_steps|min_gain"):
        check_steps(steps, gain)
