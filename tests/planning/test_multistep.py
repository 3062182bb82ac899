"""The closed loop: plan, execute, observe again; the stop rules and bad inputs."""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np
import pytest
import torch
from helpers import TRAINED, FoldScene, StandInModel, World, hand_off_the_bed, still, tiny_model

from robe.geometry.objective import f_score
from robe.model.files import graph_settings
from robe.planning.cmaes import plan
from robe.planning.multistep import MAX_STEPS, check_steps, uncover
from robe.planning.problem import Problem
from robe.planning.settings import PlanConfig

CFG = PlanConfig(iterations=3, population=4)


def same_plan(a, b) -> bool:
    """Two plans alike in everything but the time they took."""
    return {k: v for k, v in a.to_json().items() if k != "seconds"} == {
        k: v for k, v in b.to_json().items() if k != "seconds"
    }


def gain(model, episode, cloud, result, target, pose, body) -> float:
    """A plan's predicted F1 over that of the cloth as observed before it, both counted from
    the episode's start: what the stop rule reads, computed here through the planner's own
    coverage (``Problem``)."""
    problem = Problem(cloud, pose, body, target, CFG, graph_settings(model))
    now = f_score(problem.target_mask, episode.start, problem.before, problem.head_mask).f1
    return result.predicted_f1 - now


def test_the_first_action_is_single_step_robe_and_the_loop_stops_by_its_rule():
    model, world = tiny_model(), World()
    scene = world.scene
    pose, body = scene.pose, scene.body
    single = plan(model, scene.surface, pose, body, "right_leg", CFG)
    episode = uncover(
        model, world.observe, world.execute, pose, body, "right_leg", CFG, max_steps=3, min_gain=0.0
    )
    np.testing.assert_array_equal(episode.actions[0], single.action)
    assert same_plan(episode.plans[0], single)
    np.testing.assert_array_equal(episode.start, single.covered_before)
    assert len(world.applied) == episode.steps == len(episode.plans)
    for done, planned in zip(world.applied, episode.actions, strict=True):
        np.testing.assert_array_equal(done, planned)
    # Every later action was planned to gain at least min_gain over the cloth observed
    # before it; the loop stops on a plan that gains less, else at its budget.
    for k in range(1, episode.steps):
        assert (
            gain(model, episode, world.observed[k], episode.plans[k], "right_leg", pose, body) >= 0
        )
    if episode.stopped == "small_gain":
        assert episode.steps < 3
        cloud = world.observed[episode.steps]
        assert gain(model, episode, cloud, episode.declined, "right_leg", pose, body) < 0
    else:
        assert (episode.stopped, episode.steps, episode.declined) == ("max_steps", 3, None)


def test_a_model_that_predicts_no_change_stops_at_the_first_replan_unless_no_gain_is_asked():
    model, target = StandInModel(still), "left_leg"
    world = World()
    pose, body = world.scene.pose, world.scene.body
    stop = uncover(model, world.observe, world.execute, pose, body, target, CFG, min_gain=0.01)
    assert (stop.steps, stop.stopped) == (1, "small_gain")
    assert gain(model, stop, world.observed[1], stop.declined, target, pose, body) == 0.0
    world = World()
    on = uncover(model, world.observe, world.execute, pose, body, target, CFG, min_gain=0.0)
    assert (on.steps, on.stopped, on.declined) == (3, "max_steps", None)
    assert len(world.applied) == 3


def test_a_3d_models_loop_starts_from_single_step_robes_plan_on_a_draped_blanket():
    """A blanket hanging over the mattress's side and a hand stretched out over it: a 2D
    model unfolds the hanging cloth over the hand, a 3D model sees the hand bare. The loop
    counts from the coverage the 3D model's own plan reads."""
    model, target = tiny_model(dim=3), "left_leg"
    world = World(FoldScene(drape=True, pose=hand_off_the_bed()))
    scene = world.scene
    pose, body = scene.pose, scene.body
    single = plan(model, scene.surface, pose, body, target, CFG)
    unfolded = Problem(scene.surface, pose, body, target, CFG, replace(model.graph, mode="2d"))
    assert (unfolded.before & ~single.covered_before).any()  # the two readings differ here
    episode = uncover(
        model, world.observe, world.execute, pose, body, target, CFG, max_steps=2, min_gain=0.0
    )
    assert same_plan(episode.plans[0], single)
    np.testing.assert_array_equal(episode.start, single.covered_before)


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


# --------------------------------------------------------------------------- in the evaluation


def shard(monkeypatch, model, scene_of, *methods, action_space="sim", multistep=None):
    """``evaluate_shard`` records of one rollout of ``methods`` (robe, robe_multi) with
    ``model`` on the stand-in scene ``scene_of()`` (a fresh one per rollout) instead of a
    simulated one."""
    from robe.evaluation import rollouts

    monkeypatch.setattr(rollouts, "settled_scene", lambda d, seed, *a, **k: (scene_of(), seed))
    monkeypatch.setattr(rollouts, "load_group", lambda *a: lambda spec, target: model)
    params = rollouts.EvalParams(
        "robe_multi-tiny",
        tuple(rollouts.MethodSpec(m, "tiny", "reference") for m in methods),
        "training",
        0,
        1,
        action_space=action_space,
        plan={"iterations": 3, "population": 4},
        multistep={"max_steps": 3, "min_gain": 0.0, **(multistep or {})},
    )
    records = rollouts.evaluate_shard(params)
    return {r["method"]: r for r in records}


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("space", ["sim", "robot"])
def test_the_loops_first_action_is_robes_in_every_action_space_and_model_mode(
    monkeypatch, space, dim
):
    from robe.geometry.bed import ACTION_SPACES

    def scene():
        return FoldScene(drape=True, pose=hand_off_the_bed())

    got = shard(
        monkeypatch,
        tiny_model(dim),
        scene,
        "robe",
        "robe_multi",
        action_space=space,
        multistep={"max_steps": 1},
    )
    one, loop = got["robe"], got["robe_multi"]
    action = [f"action_{c}" for c in ("gx", "gy", "rx", "ry")]
    assert [loop[k] for k in action] == [one[k] for k in action]
    low, high = ACTION_SPACES[space]
    assert np.all(np.array([one[k] for k in action]) >= low)
    assert np.all(np.array([one[k] for k in action]) <= high)
    for key in ("predicted_f1", "f1", "grasp_valid", "steps", "status"):
        assert loop[key] == one[key], key


def failing_at(monkeypatch, call: int) -> None:
    """The loop's ``call``-th plan (1 = the first) raises."""
    from robe.planning import multistep

    real, calls = multistep.plan, []

    def flaky(*args, **kwargs):
        calls.append(1)
        if len(calls) == call:
            raise RuntimeError("the planner failed")
        return real(*args, **kwargs)

    monkeypatch.setattr(multistep, "plan", flaky)


def test_a_failed_later_step_keeps_the_f1_reached_before_it(monkeypatch, caplog):
    failing_at(monkeypatch, 2)
    with caplog.at_level("WARNING", logger="robe.evaluation.rollouts"):
        rec = shard(monkeypatch, tiny_model(), FoldScene, "robe_multi")["robe_multi"]
    assert rec["status"] == "plan_failed"
    assert rec["steps"] == 1
    assert rec["f1"] == rec["f1_step1"]
    assert rec["grasp_valid"] == rec["grasp_valid_step1"] in (0.0, 1.0)
    assert np.isnan(rec["f1_step2"])
    assert np.isnan(rec["grasp_valid_step2"])
    assert np.isfinite(rec["predicted_f1"])
    assert "step 2 of the loop failed to plan" in caplog.text
    assert "Traceback" in caplog.text
    assert "the planner failed" in caplog.text


def test_an_explosion_at_a_later_step_keeps_the_f1_reached_before_it(monkeypatch):
    rec = shard(monkeypatch, tiny_model(), lambda: FoldScene(explode_at=2), "robe_multi")
    rec = rec["robe_multi"]
    assert rec["status"] == "exploded"
    assert rec["steps"] == 1
    assert rec["f1"] == rec["f1_step1"]
    assert np.isnan(rec["grasp_valid_step2"])


def test_a_loop_whose_first_plan_fails_records_no_grasp(monkeypatch):
    failing_at(monkeypatch, 1)
    rec = shard(monkeypatch, tiny_model(), FoldScene, "robe_multi")["robe_multi"]
    assert (rec["status"], rec["steps"], rec["f1"]) == ("plan_failed", 0, 0.0)
    assert np.isnan(rec["grasp_valid"])  # nothing was executed: not a missed grasp
    assert np.isnan(rec["action_gx"])


def test_a_failed_plan_is_recorded_as_such_with_no_grasp_for_either_method(monkeypatch, caplog):
    broken = StandInModel(lambda nodes, actions: np.full((len(actions), *nodes.shape), np.nan))
    with caplog.at_level("WARNING", logger="robe.evaluation.rollouts"):
        got = shard(monkeypatch, broken, FoldScene, "robe", "robe_multi")
    for rec in got.values():
        assert (rec["status"], rec["steps"], rec["f1"]) == ("plan_failed", 0, 0.0)
        assert np.isnan(rec["grasp_valid"])
    assert caplog.text.count("predicted displacement is not finite") >= 2


def test_planning_time_leaves_out_the_simulators(monkeypatch):
    """Each action of this scene takes 1000 s on the clock that every timer reads; planning
    a tiny model's 12 candidates takes a fraction of one. Neither method's planning time
    holds the actions."""
    real, spent = time.perf_counter, [0.0]
    monkeypatch.setattr(time, "perf_counter", lambda: real() + spent[0])

    class Slow(FoldScene):
        def apply(self, action, *, fork: bool = True):
            spent[0] += 1000.0
            return super().apply(action, fork=fork)

    got = shard(monkeypatch, tiny_model(), Slow, "robe", "robe_multi", multistep={"max_steps": 2})
    assert got["robe_multi"]["steps"] >= 1
    assert spent[0] >= 2000.0  # both methods acted
    for rec in got.values():
        assert 0 < rec["planning_s"] < 1000.0


@pytest.mark.slow
def test_a_real_shard_of_the_loop_beside_single_step_robe(monkeypatch, caplog, tmp_path):
    """Two settled training scenes, the small trained model of tests/fixtures, single-step RoBE
    and the loop (at most two actions) under the robot's action space and a small CMA-ES
    budget; the second episode's second plan fails. Every pick-and-place adds 1000 s to the
    clock the timers of its process read, so a planning time that held one would show it."""
    from robe.evaluation.records import load_records
    from robe.evaluation.rollouts import EvalParams, MethodSpec, evaluate_shard, write_records
    from robe.geometry.bed import ACTION_SPACES
    from robe.geometry.body import TARGETS
    from robe.planning import multistep
    from robe.sim.scene import Scene

    real_plan, calls = multistep.plan, []

    def flaky(model, cloud, pose, body, target, *args, **kwargs):
        calls.append(target)  # per episode: each runs in its own forked child
        if target == TARGETS[1] and len(calls) == 2:
            raise RuntimeError("the planner failed at step 2")
        return real_plan(model, cloud, pose, body, target, *args, **kwargs)

    real_clock, spent, real_execute = time.perf_counter, [0.0], Scene._execute

    def slow_execute(self, *args, **kwargs):
        out = real_execute(self, *args, **kwargs)
        spent[0] += 1000.0
        return out

    monkeypatch.setattr(multistep, "plan", flaky)
    monkeypatch.setattr(time, "perf_counter", lambda: real_clock() + spent[0])
    monkeypatch.setattr(Scene, "_execute", slow_execute)
    params = EvalParams(
        "robe_multi-gnn2d",
        (MethodSpec("robe", "gnn2d", "reference"), MethodSpec("robe_multi", "gnn2d", "reference")),
        "training",
        0,
        2,
        action_space="robot",
        plan={"iterations": 3, "population": 4},
        multistep={"max_steps": 2, "min_gain": 0.0},
    )
    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # as the evaluation job does: a forked child that plans must
    try:  # not inherit a thread pool busy in the parent (it deadlocks)
        with caplog.at_level("WARNING", logger="robe.evaluation.rollouts"):
            records = evaluate_shard(params, model_path=str(TRAINED))
    finally:
        torch.set_num_threads(threads)
    df = load_records(write_records(records, tmp_path / "shard-0.parquet"))
    one, loop = (df[df["method"] == m].reset_index(drop=True) for m in ("robe", "robe_multi"))
    action = [f"action_{c}" for c in ("gx", "gy", "rx", "ry")]
    low, high = ACTION_SPACES["robot"]
    # 1-2: the loop's first action is single-step RoBE's, in the configured action space.
    np.testing.assert_array_equal(loop[action].to_numpy(), one[action].to_numpy())
    assert np.all(one[action].to_numpy() >= low)
    assert np.all(one[action].to_numpy() <= high)
    # 3: a grasp's validity for every action carried out, and for nothing else.
    assert one["status"].tolist() == ["ok", "ok"]
    assert one["grasp_valid"].isin([0.0, 1.0]).all()
    for _, rec in loop.iterrows():
        steps = int(rec["steps"])
        valid = rec[["grasp_valid_step1", "grasp_valid_step2"]].to_numpy(float)
        assert np.isfinite(valid[:steps]).all()
        assert np.isnan(valid[steps:]).all()
        assert rec["grasp_valid"] == rec["grasp_valid_step1"]
    assert loop.loc[0, "f1_step1"] == pytest.approx(one.loc[0, "f1"])  # the same first action
    # 4: planning time without the simulator's, for both methods (the loop's clock jumped
    # in its child after every action it took; single-step RoBE's acts in a child of its own).
    assert loop["steps"].sum() >= 2
    assert ((df["planning_s"] > 0) & (df["planning_s"] < 1000.0)).all()
    # 5: the failed second step keeps the first step's F1, with its status and traceback.
    failed = loop.loc[1]
    assert (failed["status"], failed["steps"]) == ("plan_failed", 1)
    assert failed["f1"] == pytest.approx(failed["f1_step1"])
    assert failed["f1_step1"] == pytest.approx(one.loc[1, "f1"])
    assert "step 2 of the loop failed to plan" in caplog.text
    assert "Traceback" in caplog.text
    assert loop.loc[0, "status"] == "ok"
