"""The PPO baseline: the one-step bedding env, training, saving and acting."""

from __future__ import annotations

import itertools
import logging
import tempfile

import numpy as np
import pytest
import torch
from gymnasium.utils.env_checker import check_env
from helpers import tiny_model

from robe.baselines.ppo.config import PPOConfig
from robe.baselines.ppo.env import BeddingEnv
from robe.baselines.ppo.policy import POLICY_FORMAT, PolicyActor, load_policy, ppo_action
from robe.baselines.ppo.spaces import pose_observation
from robe.baselines.ppo.standin import PaperFoldScene
from robe.baselines.ppo.training import train_policy
from robe.data.graph import build_graph
from robe.geometry.bed import ACTION_SPACES, scale_action, unscale_action
from robe.geometry.body import body_points, head_mask, target_mask
from robe.geometry.cloud import process_cloud
from robe.geometry.objective import covered, f_score, objective
from robe.geometry.pose import DEFAULT_BODY, DEFAULT_POSE
from robe.sim.scene import Outcome

TINY = PPOConfig(timesteps=64, n_steps=32, batch_size=16, n_epochs=2, pool_size=2, seed=3)


class RecordingScene(PaperFoldScene):
    """A paper-fold scene that remembers the metric actions it was asked."""

    def __init__(self, seed: int = 0) -> None:
        super().__init__(seed)
        self.actions: list[np.ndarray] = []

    def apply(self, action):
        self.actions.append(np.asarray(action, dtype=float).copy())
        return super().apply(action)


class LyingScene(PaperFoldScene):
    """Reports every grasp as invalid yet returns a moved cloth: the env must not use it."""

    def apply(self, action):
        moved = self.cloth
        moved[:, 0] += 5.0
        return Outcome(moved, False, np.asarray(action, dtype=float))


def _expected(scene: PaperFoldScene, target: str, metric: np.ndarray, final: np.ndarray):
    """O and F1 computed directly, as the evaluation scores an outcome: on the surface."""
    bp = body_points(scene.pose, scene.body)
    pc = process_cloud(scene.surface, scene.samples.points(final), nodes="centroid")
    before = covered(bp.points, pc.initial)
    after = covered(bp.points, pc.final)
    terms = objective(bp.points, bp.segments, target, before, after, metric)
    fs = f_score(target_mask(target, bp.segments), before, after, head_mask(bp.segments))
    return terms.total, fs.f1


def _env(target: str = "right_arm", **kwargs) -> BeddingEnv:
    kwargs.setdefault("scene_factory", PaperFoldScene)
    kwargs.setdefault("pool_size", 3)
    return BeddingEnv(target, **kwargs)


# --- the environment ----------------------------------------------------------------------------


@pytest.mark.parametrize("space", ["sim", "robot"])
def test_check_env_passes_with_fake_scenes(space: str) -> None:
    env = _env(action_space_name=space)
    try:
        check_env(env, skip_render_check=True)
    finally:
        env.close()


@pytest.mark.parametrize("space", ["sim", "robot"])
def test_action_scaling_maps_corners_to_the_bounds(space: str) -> None:
    low, high = ACTION_SPACES[space]
    for corner in itertools.product((-1.0, 1.0), repeat=4):
        u = np.array(corner)
        np.testing.assert_allclose(scale_action(u, space), np.where(u > 0, high, low), atol=1e-12)
        np.testing.assert_allclose(unscale_action(scale_action(u, space), space), u, atol=1e-12)
    np.testing.assert_allclose(scale_action(np.zeros(4), space), (low + high) / 2)
    # Beyond [-1, 1] clips to the bounds (SB3 clips its Gaussian samples the same way).
    np.testing.assert_allclose(scale_action(np.full(4, 7.0), space), high)

    # The env hands the scene the scaled action and reports it.
    env = _env(action_space_name=space, scene_factory=RecordingScene, pool_size=1)
    env.reset(seed=0)
    *_, info = env.step(np.array([1, -1, -1, 1], dtype=np.float32))
    want = np.array([high[0], low[1], low[2], high[3]])
    np.testing.assert_allclose(info["action"], want)
    np.testing.assert_allclose(env._pool[0].scene.actions[-1], want)
    env.close()


def test_reward_is_the_objective_of_the_outcome() -> None:
    env = _env("right_arm")
    obs, info = env.reset(seed=1, options={"scene": 1})
    scene = PaperFoldScene(info["scene_seed"])
    np.testing.assert_array_equal(obs, pose_observation(scene.pose))
    # Fold the sheet's right side over the body: a real, partly uncovering outcome.
    grasp = scene.grasp_point([0.42, -0.20])[:2]
    metric = np.array([*grasp, -0.05, -0.20])
    _, reward, terminated, truncated, info = env.step(unscale_action(metric))
    assert terminated
    assert not truncated
    assert info["grasp_valid"]
    np.testing.assert_allclose(info["action"], metric, atol=1e-12)
    want, want_f1 = _expected(scene, "right_arm", info["action"], scene.apply(info["action"]).cloth)
    assert reward == pytest.approx(want, abs=1e-9)
    assert info["f1"] == pytest.approx(want_f1, abs=1e-12)
    assert info["tp"] > 0  # the fold uncovered some of the arm
    assert reward > 0
    assert reward == pytest.approx(
        info["o_target"] + info["o_nontarget"] + info["o_head"] + info["o_distance"]
    )
    env.close()


@pytest.mark.parametrize("factory", [PaperFoldScene, LyingScene])
def test_an_invalid_grasp_scores_the_unchanged_cloth(factory) -> None:
    env = _env("left_leg", scene_factory=factory, pool_size=1)
    _, info = env.reset(seed=0)
    scene = factory(info["scene_seed"])
    metric = np.array([0.0, -1.0, 0.3, 0.8])  # the sheet starts at y = -0.65: no cloth here
    assert scene.grasp_point(metric[:2]) is None
    _, reward, *_, info = env.step(unscale_action(metric))
    assert not info["grasp_valid"]
    want, want_f1 = _expected(scene, "left_leg", info["action"], scene.cloth)
    assert reward == pytest.approx(want, abs=1e-9)
    assert info["f1"] == pytest.approx(want_f1)
    assert info["tp"] == 0  # nothing moved, so no covered target point came bare
    env.close()


def test_pool_is_seeded_lazy_and_reset_picks_reproducibly() -> None:
    built: list[int] = []

    def factory(seed: int) -> PaperFoldScene:
        built.append(seed)
        return PaperFoldScene(seed)

    env = _env(scene_factory=factory, pool_size=4, seed=7)
    assert env.scene_seeds == [None] * 4
    assert not built
    picks = [env.reset(seed=11)[1]["scene"]] + [env.reset()[1]["scene"] for _ in range(20)]
    again = [env.reset(seed=11)[1]["scene"]] + [env.reset()[1]["scene"] for _ in range(20)]
    assert picks == again
    assert set(picks) == {0, 1, 2, 3}
    assert len(built) == 4  # each slot settled once, however often it is picked
    seeds = env.scene_seeds
    env.reset(seed=0)
    env.step(np.zeros(4, dtype=np.float32))
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(4, dtype=np.float32))
    scenes = [p.scene for p in env._pool]
    env.close()
    assert all(s.closed for s in scenes)

    same = _env(pool_size=4, seed=7, build=True)
    other_target = _env("left_arm", pool_size=4, seed=7, build=True)
    other_seed = _env(pool_size=4, seed=8, build=True)
    assert same.scene_seeds == seeds
    assert other_target.scene_seeds == seeds  # every target trains on the same scenes
    assert other_seed.scene_seeds != seeds
    for e in (same, other_target, other_seed):
        e.close()


def test_same_action_on_the_same_scene_gives_the_same_outcome() -> None:
    env = _env(pool_size=2)
    u = np.array([0.9, 0.1, -0.2, 0.1], dtype=np.float32)
    results = []
    for _ in range(2):
        env.reset(options={"scene": 0})
        results.append(env.step(u)[1:])
    assert results[0][0] == results[1][0]
    np.testing.assert_array_equal(results[0][3]["action"], results[1][3]["action"])
    env.close()


def test_bad_arguments_are_rejected() -> None:
    with pytest.raises(ValueError, match="target"):
        _env("tail")
    with pytest.raises(ValueError, match="action space"):
        _env(action_space_name="moon")
    with pytest.raises(ValueError, match="pool_size"):
        _env(pool_size=0)
    with pytest.raises(ValueError, match="distribution"):
        BeddingEnv("right_arm", distribution="zero-g")
    with pytest.raises(ValueError, match="multiple of batch_size"):
        PPOConfig(n_steps=100, batch_size=64)
    with pytest.raises(ValueError, match="unknown PPO settings: gamma"):
        PPOConfig.from_mapping({"gamma": 0.9})
    assert PPOConfig.from_mapping({"net_arch": [64, 64]}).net_arch == (64, 64)


# --- training and acting ----------------------------------------------------------------------


def _mlp_mean(state: dict[str, torch.Tensor], obs: np.ndarray) -> np.ndarray:
    """The policy mean of an SB3 MlpPolicy [h, h] tanh network, by hand."""
    x = torch.as_tensor(obs, dtype=torch.float32)
    for k in (0, 2):
        w, b = (
            state[f"mlp_extractor.policy_net.{k}.weight"],
            state[f"mlp_extractor.policy_net.{k}.bias"],
        )
        x = torch.tanh(x @ w.T + b)
    return (x @ state["action_net.weight"].T + state["action_net.bias"]).numpy()


def test_train_save_load_act(tmp_path, monkeypatch) -> None:
    temp = tmp_path / "temp"
    temp.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(temp))  # where SB3's default logger writes
    updates: list[dict] = []
    out = tmp_path / "policies" / "right_arm.pt"
    summary = train_policy("right_arm", TINY, out, updates.append, scene_factory=PaperFoldScene)
    assert out.exists()
    assert not list(out.parent.glob(".*tmp*"))
    assert not list(temp.iterdir())  # no logger folder left behind
    assert summary["timesteps"] == 64
    assert len(updates) == 2
    assert [u["timesteps"] for u in updates] == [32, 64]
    for u in updates:
        assert np.isfinite(u["mean_reward"])
        assert 0.0 <= u["mean_f1"] <= 1.0
        assert u["episodes"] == 32
        assert "value_loss" in u
    assert summary["history"] == updates

    blob = torch.load(out, weights_only=True)  # plain containers only: no pickle needed
    assert blob["format"] == POLICY_FORMAT
    actor = load_policy(out)
    assert isinstance(actor, PolicyActor)
    assert (actor.target, actor.action_space, actor.config) == ("right_arm", "sim", TINY)

    pose = PaperFoldScene(5).pose
    u = actor.normalized_action(pose)
    np.testing.assert_array_equal(u, actor.normalized_action(pose))
    mean = _mlp_mean(blob["state_dict"], pose_observation(pose)[None])[0]
    np.testing.assert_allclose(u, np.clip(mean, -1, 1), atol=1e-6)
    a = ppo_action(actor, pose)
    np.testing.assert_allclose(a, scale_action(u, "sim"))
    np.testing.assert_array_equal(a, ppo_action(out, pose))
    low, high = ACTION_SPACES["sim"]
    assert np.all(a >= low)
    assert np.all(a <= high)
    with pytest.raises(ValueError, match="trained in action space 'sim'"):
        ppo_action(actor, pose, "robot")

    # Seeded: the same config trains the same network.
    again = tmp_path / "again.pt"
    train_policy("right_arm", TINY, again, scene_factory=PaperFoldScene)
    for k, v in torch.load(again, weights_only=True)["state_dict"].items():
        torch.testing.assert_close(v, blob["state_dict"][k], rtol=0, atol=0)


def test_snapshots_keep_the_policy_before_training_and_after_every_update(tmp_path) -> None:
    final = tmp_path / "p.pt"
    snaps = tmp_path / "snaps"
    train_policy("right_arm", TINY, final, scene_factory=PaperFoldScene, snapshots=snaps)
    assert sorted(f.name for f in snaps.iterdir()) == [
        "policy-0.pt",
        "policy-32.pt",
        "policy-64.pt",
    ]
    blobs = {t: torch.load(snaps / f"policy-{t}.pt", weights_only=True) for t in (0, 32, 64)}
    end = torch.load(final, weights_only=True)["state_dict"]
    for k, v in end.items():
        torch.testing.assert_close(blobs[64]["state_dict"][k], v, rtol=0, atol=0)
    moved = [k for k, v in blobs[0]["state_dict"].items() if not torch.equal(v, end[k])]
    assert moved  # the first snapshot is the untrained policy
    actors = {t: load_policy(snaps / f"policy-{t}.pt") for t in (0, 32, 64)}
    assert [actors[t].meta["timesteps"] for t in (0, 32, 64)] == [0, 32, 64]
    assert [len(actors[t].meta["history"]) for t in (0, 32, 64)] == [0, 1, 2]
    assert actors[32].action(PaperFoldScene(5).pose).shape == (4,)


def _weights(path) -> dict[str, torch.Tensor]:
    return torch.load(path, weights_only=True)["state_dict"]


@pytest.mark.parametrize(("n_envs", "rollouts"), [(1, 1), (2, 1), (1, 2)])
def test_shared_first_rollout_trains_the_same_policies(tmp_path, caplog, n_envs, rollouts) -> None:
    from robe.baselines.ppo.outcomes import Outcomes
    from robe.baselines.ppo.training import first_rollout

    first = 16 * n_envs
    cfg = PPOConfig(
        timesteps=first * rollouts,
        n_steps=16,
        batch_size=16,
        n_epochs=2,
        pool_size=2,
        n_envs=n_envs,
    )
    shared = first_rollout(cfg, {"distribution": "fold"}, scene_factory=PaperFoldScene)
    assert len(shared) == first
    shared.save(tmp_path / "first.npz")
    for target in ("left_arm", "lower_body"):
        train_policy(target, cfg, tmp_path / f"{target}.pt", scene_factory=PaperFoldScene)
        outcomes = Outcomes.load(tmp_path / "first.npz", {"distribution": "fold"})
        caplog.clear()
        with caplog.at_level(logging.INFO, logger="robe.baselines.ppo.training"):
            summary = train_policy(
                target,
                cfg,
                tmp_path / f"{target}-shared.pt",
                scene_factory=PaperFoldScene,
                outcomes=outcomes,
            )
        # Read steps take no time: the pace is timed on simulated steps alone.
        logged = [r.getMessage() for r in caplog.records]
        updates = [m for m in logged if "timesteps, mean reward" in m]
        assert len(updates) == rollouts
        assert updates[0].endswith("no step simulated yet")
        assert all("s/step" in u for u in updates[1:])
        # The first rollout is read (in subprocesses too), the later ones simulated and
        # not kept.
        assert (summary["shared_steps"], summary["simulated_steps"]) == (
            first,
            first * (rollouts - 1),
        )
        assert len(outcomes) == first
        plain = _weights(tmp_path / f"{target}.pt")
        read = _weights(tmp_path / f"{target}-shared.pt")
        for k, v in plain.items():
            torch.testing.assert_close(read[k], v, rtol=0, atol=0)
    # The rewards differ by target, so the policies do.
    assert not torch.equal(
        _weights(tmp_path / "left_arm.pt")["action_net.weight"],
        _weights(tmp_path / "lower_body.pt")["action_net.weight"],
    )


def test_outcomes_file_round_trip_and_refusals(tmp_path) -> None:
    from robe.baselines.ppo.outcomes import Outcomes

    kept = Outcomes({"distribution": "training", "sim": {}})
    cloth = np.arange(12.0).reshape(4, 3)
    kept.put(7, np.array([0.1, 0.2, 0.3, 0.4]), cloth, True, False)
    kept.save(tmp_path / "o.npz")
    back = Outcomes.load(tmp_path / "o.npz", {"distribution": "training", "sim": {}})
    got = back.get(7, np.array([0.1, 0.2, 0.3, 0.4]))
    np.testing.assert_array_equal(got[0], cloth)
    assert got[1:] == (True, False)
    assert back.get(7, np.array([0.1, 0.2, 0.3, 0.40001])) is None
    assert back.get(8, np.array([0.1, 0.2, 0.3, 0.4])) is None
    assert (back.hits, back.misses) == (1, 2)
    with pytest.raises(ValueError, match="of scenes"):
        Outcomes.load(tmp_path / "o.npz", {"distribution": "combo", "sim": {}})
    (tmp_path / "junk.npz").write_bytes(b"junk")
    with pytest.raises(ValueError, match="not a readable outcomes file"):
        Outcomes.load(tmp_path / "junk.npz")
    cut = tmp_path / "cut.npz"
    cut.write_bytes((tmp_path / "o.npz").read_bytes()[:200])
    with pytest.raises(ValueError, match="not a readable outcomes file"):
        Outcomes.load(cut)

    def arrays(path, header: str, n: int, actions: int) -> None:
        np.savez(
            path,
            header=np.array(header),
            seeds=np.zeros(n),
            actions=np.zeros((actions, 4)),
            cloth=np.zeros((n, 4, 3)),
            valid=np.zeros(n, bool),
            exploded=np.zeros(n, bool),
        )

    arrays(tmp_path / "other.npz", '["a list"]', 1, 1)
    with pytest.raises(ValueError, match="not a robe-ppo-outcomes-v1 file"):
        Outcomes.load(tmp_path / "other.npz")
    arrays(tmp_path / "short.npz", '{"format": "robe-ppo-outcomes-v1", "scene": {}}', 2, 1)
    with pytest.raises(ValueError, match="do not hold 2 outcomes"):
        Outcomes.load(tmp_path / "short.npz")
    assert not list(tmp_path.glob("tmp*"))  # nothing half-written


def test_load_policy_rejects_other_files(tmp_path) -> None:
    bad = tmp_path / "bad.pt"
    torch.save({"format": "something else"}, bad)
    with pytest.raises(ValueError, match="not a robe-ppo-policy"):
        load_policy(bad)
    junk = tmp_path / "junk.pt"
    junk.write_bytes(b"not a torch file")
    with pytest.raises(ValueError, match="not a readable PPO policy"):
        load_policy(junk)


def test_two_envs_in_subprocesses_train(tmp_path) -> None:
    cfg = PPOConfig(timesteps=32, n_steps=16, batch_size=16, n_epochs=1, pool_size=1, n_envs=2)
    updates: list[dict] = []
    summary = train_policy(
        "left_arm", cfg, tmp_path / "p.pt", updates.append, scene_factory=PaperFoldScene
    )
    assert summary["timesteps"] == 32
    assert updates[-1]["episodes"] == 32


# --- the simulator -----------------------------------------------------------------------------


@pytest.mark.slow
def test_real_simulator_env() -> None:
    env = BeddingEnv("right_lower_leg", pool_size=1, seed=0)
    try:
        check_env(env, skip_render_check=True)
        env.reset(seed=0)
        # Grasp the blanket over the right shin, pull it toward the head.
        metric = np.array([0.12, 0.5, 0.12, -0.3])
        _, reward, terminated, _, info = env.step(unscale_action(metric))
        assert terminated
        assert np.isfinite(reward)
        assert 0.0 <= info["f1"] <= 1.0
        assert info["grasp_valid"]
        assert not info["exploded"]
    finally:
        env.close()


# --- PPO on the learned model ---------------------------------------------------------------


def _states(n: int = 3):
    from robe.baselines.ppo.model_env import State

    return [State(s.surface, s.pose, s.body) for s in (PaperFoldScene(k) for k in range(n))]


def test_model_env_passes_check_env_and_is_deterministic() -> None:
    from robe.baselines.ppo.model_env import ModelBeddingEnv

    env = ModelBeddingEnv("right_leg", tiny_model(), _states())
    check_env(env, skip_render_check=True)
    action = np.array([0.5, 0.6, 0.0, -0.5], dtype=np.float32)
    rewards = []
    for _ in range(2):
        env.reset(options={"scene": 1})
        _, reward, terminated, _, info = env.step(action)
        rewards.append(reward)
        assert terminated
        assert info["grasp_valid"]
        assert 0.0 <= info["f1"] <= 1.0
    assert rewards[0] == rewards[1]


@pytest.mark.parametrize("bed", [False, True])
def test_model_env_reward_is_the_objective_of_the_prediction(bed: bool) -> None:
    """The reward is O of the model's prediction on the graph the planner would build: a
    bed-aware model gets the mattress's edges as node columns."""
    from robe.baselines.ppo.model_env import ModelBeddingEnv
    from robe.data.graph import node_context
    from robe.geometry.outcome import Scorer

    model, states = tiny_model(bed=bed), _states()
    env = ModelBeddingEnv("left_arm", model, states)
    metric = np.array([-0.3, -0.2, 0.1, -0.3])
    env.reset(options={"scene": 0})
    _, reward, *_, info = env.step(unscale_action(metric))
    scorer = Scorer(states[0].cloud, states[0].pose, states[0].body, "left_arm")
    nodes = scorer.nodes_before
    graph = build_graph(nodes, metric, 0.06, extra=node_context(nodes[:, :2], None, bed))
    predicted = scorer.nodes_before + model.predict(graph).numpy()
    want = scorer.score_nodes(predicted, metric)
    assert reward == pytest.approx(want.objective, abs=1e-4)
    assert info["f1"] == pytest.approx(want.f1, abs=1e-4)
    # No cloth under the grasp: nothing moves, whatever the model would predict.
    off = np.array([0.0, -1.0, 0.3, 0.8])  # the sheet starts at y = -0.65
    env.reset(options={"scene": 0})
    _, reward, *_, info = env.step(unscale_action(off))
    assert not info["grasp_valid"]
    assert reward == pytest.approx(scorer.score_nodes(scorer.nodes_before, off).objective)


def test_model_env_refuses_what_it_cannot_use() -> None:
    from robe.baselines.ppo.model_env import ModelBeddingEnv, State

    with pytest.raises(ValueError, match="RoBE dynamics model"):
        ModelBeddingEnv("left_arm", object(), _states())
    with pytest.raises(ValueError, match="cloth"):
        ModelBeddingEnv("left_arm", tiny_model(), [])
    empty = State(np.empty((0, 3)), DEFAULT_POSE, DEFAULT_BODY)
    with pytest.raises(ValueError, match="cloth"):
        ModelBeddingEnv("left_arm", tiny_model(), [empty])


def test_train_on_the_model_env(tmp_path) -> None:
    from robe.baselines.ppo.model_env import ModelBeddingEnv

    model, states = tiny_model(), _states(2)
    cfg = PPOConfig(timesteps=64, n_steps=32, batch_size=16, n_epochs=1, seed=1)
    out = []
    for k in range(2):
        summary = train_policy(
            "right_arm",
            cfg,
            tmp_path / f"p{k}.pt",
            make_env=lambda _: ModelBeddingEnv("right_arm", model, states),
        )
        out.append(load_policy(tmp_path / f"p{k}.pt").action(DEFAULT_POSE))
        assert summary["timesteps"] == 64
        assert len(summary["history"]) == 2
    np.testing.assert_array_equal(out[0], out[1])  # seeded: the same policy twice
