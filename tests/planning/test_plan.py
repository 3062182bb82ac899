"""The planner, its inputs and the robe plan command (fast: an untrained model)."""

from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest
import torch
from helpers import EXAMPLES, TRAINED

from robe.cli import main
from robe.geometry.bed import ACTION_SPACES
from robe.geometry.pose import DEFAULT_BODY, DEFAULT_POSE, JOINTS
from robe.model.files import save_model
from robe.model.network import ClothDynamics, ModelConfig
from robe.planning.cmaes import plan
from robe.planning.inputs import InputError, load_cloud, load_person
from robe.planning.problem import Problem
from robe.planning.settings import PlanConfig


def sheet(z: float = 0.75) -> np.ndarray:
    """A flat 4.5 cm blanket lattice over the bed's lower part, a raw (N, 3) cloud."""
    xs, ys = np.arange(-0.62, 0.63, 0.045), np.arange(-0.6, 1.05, 0.045)
    gx, gy = np.meshgrid(xs, ys)
    return np.stack([gx.ravel(), gy.ravel(), np.full(gx.size, z)], 1)


@pytest.fixture(scope="module")
def model():
    torch.manual_seed(0)
    m = ClothDynamics(ModelConfig(hidden=16, steps=2))
    m.eval()
    return m


def test_plan_is_deterministic_and_inside_the_space(model):
    cfg = PlanConfig(iterations=4, action_space="robot", seed=3)
    a = plan(model, sheet(), DEFAULT_POSE, DEFAULT_BODY, "right_arm", cfg)
    b = plan(model, sheet(), DEFAULT_POSE, DEFAULT_BODY, "right_arm", cfg)
    np.testing.assert_array_equal(a.action, b.action)
    low, high = ACTION_SPACES["robot"]
    assert np.all(a.action >= low)
    assert np.all(a.action <= high)
    assert a.evaluations == 32
    assert 0.0 <= a.predicted_f1 <= 1.0
    assert a.predicted_cloth.shape == a.initial_cloth.shape
    other = plan(
        model,
        sheet(),
        DEFAULT_POSE,
        DEFAULT_BODY,
        "right_arm",
        PlanConfig(iterations=4, action_space="robot", seed=4),
    )
    assert not np.array_equal(a.action, other.action)


def test_batched_and_sequential_agree(model):
    cfg = PlanConfig(iterations=3, seed=1)
    a = plan(model, sheet(), DEFAULT_POSE, DEFAULT_BODY, "left_leg", cfg, batched=True)
    b = plan(model, sheet(), DEFAULT_POSE, DEFAULT_BODY, "left_leg", cfg, batched=False)
    np.testing.assert_allclose(a.action, b.action, atol=1e-6)
    assert a.objective == pytest.approx(b.objective, abs=1e-4)


def test_the_shipped_models_batched_prediction_is_its_training_paths():
    """The shipped model's bed column is constant in its training data (std 1e-6), so its
    first layer weighs it by 1e5: the batched prediction normalises before that layer, as
    training does, and agrees with ``predict`` to float rounding (folding the mean into the
    bias cancelled terms of 1e5, whose rounding followed the CPU's BLAS kernel)."""
    from robe.model.files import graph_settings
    from robe.model.loading import load_model
    from robe.planning.shipped import default_model

    shipped = load_model(default_model())
    shipped = getattr(shipped, "trunk", shipped)  # a coverage model's displacement model
    examples = EXAMPLES
    pose, body = load_person(examples / "person.json")
    cfg = PlanConfig()
    problem = Problem(
        load_cloud(examples / "cloud.npy"), pose, body, "right_arm", cfg, graph_settings(shipped)
    )
    assert float(shipped.x_std.min()) <= 1e-5
    actions = problem.to_metric(np.random.default_rng(0).uniform(-1, 1, (4, 4)))
    batched = shipped.predict_actions(problem.graph, torch.as_tensor(actions, dtype=torch.float32))
    d = problem.nodes.shape[1]
    for k, a in enumerate(actions):
        g = problem.graph.clone()
        g.x[:, d : d + 4] = torch.as_tensor(a)
        torch.testing.assert_close(batched[k], shipped.predict(g), atol=1e-6, rtol=0)


def test_grasps_near_head_are_forbidden():
    problem = Problem(sheet(), DEFAULT_POSE, DEFAULT_BODY, "upper_body", PlanConfig())
    head = DEFAULT_POSE.reshape(14, 2)[JOINTS.index("head")]
    acts = np.array([[*head, 0.0, 0.5], [0.3, 0.6, 0.0, 0.0]])
    np.testing.assert_array_equal(problem.forbidden(acts), [True, False])


def test_explicit_bounds_and_bad_space():
    cfg = PlanConfig(bounds=((0, 0, 0, 0), (0.2, 0.5, 0.2, 0.5)))
    _, high = cfg.space()
    np.testing.assert_array_equal(high, [0.2, 0.5, 0.2, 0.5])
    with pytest.raises(ValueError, match="unknown action space"):
        PlanConfig(action_space="moon").space()
    with pytest.raises(ValueError, match="low < high"):
        PlanConfig(bounds=((0, 0, 0, 0), (0, 1, 1, 1))).space()


def test_cloud_files(tmp_path):
    cloud = sheet()
    np.save(tmp_path / "c.npy", cloud)
    np.savez(tmp_path / "c.npz", cloud=cloud)
    header = (
        f"ply\nformat ascii 1.0\nelement vertex {len(cloud)}\nproperty float x\n"
        "property float y\nproperty float z\nend_header\n"
    )
    (tmp_path / "a.ply").write_text(header + "\n".join(" ".join(map(str, p)) for p in cloud))
    binary = header.replace("ascii", "binary_little_endian").encode()
    (tmp_path / "b.ply").write_bytes(binary + cloud.astype("<f4").tobytes())
    for name in ("c.npy", "c.npz", "a.ply", "b.ply"):
        np.testing.assert_allclose(load_cloud(tmp_path / name), cloud, atol=1e-6)
    bad = {"nan.npy": np.full((5, 3), np.nan), "shape.npy": np.zeros((5, 2))}
    for name, arr in bad.items():
        np.save(tmp_path / name, arr)
        with pytest.raises(InputError, match=name):
            load_cloud(tmp_path / name)
    (tmp_path / "odd.ply").write_text(header.replace("float z", "quaternion z") + "0 0 0\n")
    with pytest.raises(InputError, match="unknown PLY property 'quaternion z'"):
        load_cloud(tmp_path / "odd.ply")
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    for name in ("junk.npz", "missing.npy", "x.txt"):
        with pytest.raises(InputError):
            load_cloud(tmp_path / name)


def test_person_file(tmp_path):
    good = tmp_path / "p.json"
    good.write_text(json.dumps({"pose": DEFAULT_POSE.tolist(), "body": DEFAULT_BODY.tolist()}))
    pose, body = load_person(good)
    np.testing.assert_array_equal(body, DEFAULT_BODY)
    np.testing.assert_array_equal(pose, DEFAULT_POSE)
    named = tmp_path / "n.json"
    joints = DEFAULT_POSE.reshape(14, 2)
    named.write_text(
        json.dumps(
            {
                "pose": {j: joints[k].tolist() for k, j in enumerate(JOINTS)},
                "body": DEFAULT_BODY.tolist(),
            }
        )
    )
    np.testing.assert_array_equal(load_person(named)[0], DEFAULT_POSE)
    for text, needle in (
        ("{", "not valid JSON"),
        ('{"pose": [1, 2]}', "pose"),
        ('{"pose": [1, 2], "body": [1]}', "28 values"),
    ):
        good.write_text(text)
        with pytest.raises(InputError, match=needle):
            load_person(good)


def test_plan_cli(tmp_path, model, capsys):
    def _cli(*args: str) -> subprocess.CompletedProcess:
        """``robe plan`` in this process (seven subprocesses would cost ~25 s of imports)."""
        code = main(["plan", *args])
        out = capsys.readouterr()
        return subprocess.CompletedProcess(args, code, out.out, out.err)

    np.save(tmp_path / "c.npy", sheet())
    (tmp_path / "p.json").write_text(
        json.dumps({"pose": DEFAULT_POSE.tolist(), "body": DEFAULT_BODY.tolist()})
    )
    save_model(model, tmp_path / "m.pt")
    torch.save({"weights": torch.zeros(3)}, tmp_path / "foreign.pt")
    base = ["--cloud", str(tmp_path / "c.npy"), "--pose", str(tmp_path / "p.json")]
    ok = _cli(
        *base,
        "--target",
        "right_arm",
        "--model",
        str(tmp_path / "m.pt"),
        "--iterations",
        "2",
        "--png",
        str(tmp_path / "plan.png"),
    )
    assert ok.returncode == 0, ok.stderr
    result = json.loads(ok.stdout)
    assert len(result["action"]) == 4
    assert result["evaluations"] == 1 + 16  # the geometric start, then 2 generations of 8
    assert (tmp_path / "plan.png").stat().st_size > 5000
    # The budget may come with the planner's name instead; given twice it must agree.
    named = ["--target", "right_arm", "--model", str(tmp_path / "m.pt")]
    short = _cli(*base, *named, "--planner", "fscore-warm-iterations2")
    assert json.loads(short.stdout)["evaluations"] == 1 + 16
    both = [*named, "--planner", "fscore-warm-iterations2"]
    assert _cli(*base, *both, "--iterations", "2").returncode == 0
    geo = _cli(*base, "--target", "upper_body", "--method", "geometric")
    assert json.loads(geo.stdout)["strategy"] == "upper_body"
    for args in (
        ["--target", "nose", "--model", str(tmp_path / "m.pt")],
        ["--target", "right_arm", "--model", str(tmp_path / "foreign.pt")],
        ["--target", "right_arm", "--model", str(tmp_path / "p.json")],
        ["--target", "right_arm", "--model", str(tmp_path / "none.pt")],
        ["--target", "upper_body", "--method", "ppo"],
        [*named, "--planner", "fscore-warm-iterations2", "--iterations", "3"],
        [*named, "--planner", "fscore-warm-iterations0"],
    ):
        bad = _cli(*base, *args)
        assert bad.returncode == 2, (args, bad.stderr)
        assert "Traceback" not in bad.stderr
        assert len(bad.stderr.strip().splitlines()) == 1, bad.stderr


def test_plan_cli_uses_the_shipped_model_by_default(tmp_path, model, capsys, monkeypatch):
    from robe.planning import shipped

    np.save(tmp_path / "c.npy", sheet())
    (tmp_path / "p.json").write_text(
        json.dumps({"pose": DEFAULT_POSE.tolist(), "body": DEFAULT_BODY.tolist()})
    )
    args = [
        "plan",
        "--cloud",
        str(tmp_path / "c.npy"),
        "--pose",
        str(tmp_path / "p.json"),
        "--target",
        "right_arm",
        "--iterations",
        "1",
    ]
    save_model(model, tmp_path / "shipped.pt")
    monkeypatch.setattr(shipped, "default_model", lambda: tmp_path / "shipped.pt")
    assert main(args) == 0
    assert json.loads(capsys.readouterr().out)["model"] == str(tmp_path / "shipped.pt")

    def none():
        raise FileNotFoundError("no model ships with this copy of robe: pass --model FILE")

    monkeypatch.setattr(shipped, "default_model", none)
    assert main(args) == 2
    assert "no model ships" in capsys.readouterr().err


@pytest.mark.slow
def test_planned_action_uncovers_both_lower_legs_in_simulation():
    """A small trained model (500 training-distribution samples, tests/fixtures/README.md) plans
    an easy target on an unseen scene; the simulator then executes the plan."""
    from robe.geometry.outcome import score_outcome
    from robe.model.loading import load_model
    from robe.sim import make_scene

    model = load_model(TRAINED)
    with make_scene("training", 424242) as scene:
        result = plan(
            model, scene.cloth, scene.pose, scene.body, "both_lower_legs", PlanConfig(seed=0)
        )
        outcome = scene.apply(result.action)
        scores = score_outcome(
            scene.cloth, outcome.cloth, scene.pose, scene.body, "both_lower_legs", result.action
        ).record()
    assert outcome.grasp_valid
    assert scores["tp"] / (scores["tp"] + scores["fn"]) > 0.6  # mostly uncovered
    assert scores["f1"] > 0.5


def test_plan_cli_refuses_misplaced_or_empty_inputs(tmp_path, model, capsys):
    np.save(tmp_path / "c.npy", sheet())
    np.save(tmp_path / "far.npy", sheet() + np.array([50.0, 0.0, 0.0]))  # a camera-frame cloud
    (tmp_path / "p.json").write_text(
        json.dumps({"pose": DEFAULT_POSE.tolist(), "body": DEFAULT_BODY.tolist()})
    )
    (tmp_path / "empty.json").write_text("")
    save_model(model, tmp_path / "m.pt")
    good = ["--target", "right_arm", "--model", str(tmp_path / "m.pt"), "--iterations", "1"]
    cases = {
        "not on the bed": [
            "--cloud",
            str(tmp_path / "far.npy"),
            "--pose",
            str(tmp_path / "p.json"),
        ],
        "the file is empty": ["--cloud", str(tmp_path / "c.npy"), "--pose", "/dev/null"],
        "is empty": ["--cloud", str(tmp_path / "c.npy"), "--pose", str(tmp_path / "empty.json")],
        "is a folder": ["--cloud", str(tmp_path), "--pose", str(tmp_path / "p.json")],
    }
    for needle, args in cases.items():
        code = main(["plan", *args, *good])
        err = capsys.readouterr().err
        assert code == 2, (needle, err)
        assert len(err.strip().splitlines()) == 1, err
        assert needle in err
    assert (
        main(
            ["plan", "--cloud", str(tmp_path / "c.npy"), "--pose", str(tmp_path / "p.json"), *good]
        )
        == 0
    )
    assert json.loads(capsys.readouterr().out)["model"] == str(tmp_path / "m.pt")


def test_the_shipped_model_plans_the_example_scene(tmp_path, capsys):
    """What the README's first command runs: the packaged model (with its metrics, whose
    checksum is the file's) plans the example scene and draws it, with no --model."""
    from robe.files import sha256
    from robe.planning.shipped import default_model

    shipped = default_model()
    info = json.loads(shipped.with_suffix(".metrics.json").read_text())
    assert info["model_sha256"] == sha256(shipped)
    assert shipped.stat().st_size < 1 << 20
    examples = EXAMPLES
    png = tmp_path / "plan.png"
    args = ["plan", "--cloud", str(examples / "cloud.npy"), "--pose"]
    args += [str(examples / "person.json"), "--target", "right_arm", "--iterations", "2"]
    assert main([*args, "--png", str(png)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["model"] == str(shipped)
    assert len(out["action"]) == 4
    assert png.stat().st_size > 10_000


def test_plan_with_keeps_the_callers_config_and_applies_only_the_overrides_given(model):
    from robe.planning.methods import plan_with

    cfg = PlanConfig(iterations=2, population=4, seed=5, action_space="robot")
    got = plan_with(
        "robe", model, sheet(), DEFAULT_POSE, DEFAULT_BODY, "right_arm", plan_config=cfg
    )
    want = plan(model, sheet(), DEFAULT_POSE, DEFAULT_BODY, "right_arm", cfg)
    assert got.extra["iterations"] == 2
    assert got.extra["evaluations"] == 8
    np.testing.assert_array_equal(got.action, want.action)
    over = plan_with(
        "robe",
        model,
        sheet(),
        DEFAULT_POSE,
        DEFAULT_BODY,
        "right_arm",
        iterations=1,
        seed=6,
        action_space="sim",
        plan_config=cfg,
    )
    again = plan(
        model,
        sheet(),
        DEFAULT_POSE,
        DEFAULT_BODY,
        "right_arm",
        PlanConfig(iterations=1, population=4, seed=6, action_space="sim"),
    )
    assert over.extra["evaluations"] == 4
    np.testing.assert_array_equal(over.action, again.action)
    # The baselines take the config's action space too.
    geo = plan_with(
        "geometric", None, sheet(), DEFAULT_POSE, DEFAULT_BODY, "right_arm", plan_config=cfg
    )
    low, high = ACTION_SPACES["robot"]
    assert np.all(geo.action >= low)
    assert np.all(geo.action <= high)


# --------------------------------------------------------------------------- known answers


def near(best: np.ndarray, width: float = 0.3):
    """A share that falls off as exp(-|a - best|^2 / (2 width^2)) with the action's distance
    (m) from ``best``: with ``helpers.carried_off``, one best action, O rising toward it."""
    return lambda actions: np.exp(-np.sum((actions - best) ** 2, axis=1) / (2 * width**2))


def test_cmaes_climbs_to_the_one_action_a_known_model_rewards():
    from helpers import StandInModel, carried_off

    target, best = "right_leg", np.array([0.05, 0.2, -0.1, -0.5])
    model = StandInModel(carried_off(target, near(best)))
    cloud = sheet()
    res = plan(model, cloud, DEFAULT_POSE, DEFAULT_BODY, target, PlanConfig(seed=0))
    problem = Problem(cloud, DEFAULT_POSE, DEFAULT_BODY, target, PlanConfig())

    def value(action: np.ndarray) -> float:
        disp = model.displace(problem.nodes, action[None])
        return float(problem.score(action[None], disp)[0][0])

    start = problem.to_metric(np.array([0.5, 0.5, 0.0, 0.0]))  # the reference's mean
    assert value(best) > value(start) + 20  # the search has somewhere to go
    assert res.objective == pytest.approx(value(best))  # ... and gets to the top
    assert res.objective == pytest.approx(value(res.action))
    assert np.linalg.norm(res.action - best) < 0.3 * np.sqrt(2 * np.log(1 / 0.9))


def test_a_grasp_with_no_cloth_under_it_moves_nothing():
    half = sheet()[sheet()[:, 0] < 0.0]  # cloth on the left half of the bed only
    problem = Problem(half, DEFAULT_POSE, DEFAULT_BODY, "left_arm", PlanConfig())
    actions = np.array([[-0.2, 0.3, 0.3, 0.3], [0.3, 0.3, -0.2, 0.3]])  # on, off the cloth
    np.testing.assert_array_equal(problem.grasp_valid(actions), [True, False])
    push = np.zeros((2, *problem.nodes.shape))
    push[..., 0] = 3.0  # the model would carry every node off the bed
    total, terms, final, after = problem.score(actions, push)
    np.testing.assert_array_equal(final[0], problem.nodes + push[0])
    np.testing.assert_array_equal(final[1], problem.nodes)  # no cloth grasped, none moved
    np.testing.assert_array_equal(after[1], problem.before)
    assert not after[0].any()
    still = problem.score(actions[1:], np.zeros((1, *problem.nodes.shape)))[0]
    assert total[1] == pytest.approx(still[0])
    assert terms.target[0] == pytest.approx(100.0)  # the grasped sheet bares the whole arm
    assert terms.target[1] == 0.0


def test_grasps_at_the_neck_are_forbidden_but_not_on_the_chest_below_it():
    """The head-chest segment is forbidden only on its head half (the neck); a pose with a
    long neck puts that half outside the head disc's clearance, so the neck rule itself is
    what refuses it."""
    from robe.planning.problem import FORBIDDEN

    joints = DEFAULT_POSE.reshape(14, 2).copy()
    chest = joints[JOINTS.index("upper_chest")].copy()
    joints[JOINTS.index("head")] = chest + np.array([0.0, -0.45])
    pose = joints.ravel()
    cfg = PlanConfig()
    problem = Problem(sheet(), pose, DEFAULT_BODY, "upper_body", cfg)
    head_radius = DEFAULT_BODY[8]

    def at(t: float, offset: float) -> np.ndarray:
        return np.array([chest[0] + offset, chest[1] - 0.45 * t, 0.3, 0.6])

    neck, chest_side, beside = at(0.6, 0.03), at(0.4, 0.03), at(0.6, cfg.head_clearance + 0.01)
    acts = np.stack([neck, chest_side, beside])
    d_head = np.linalg.norm(acts[:, :2] - joints[JOINTS.index("head")], axis=1) - head_radius
    assert np.all(d_head > cfg.head_clearance)  # the head disc refuses none of them
    np.testing.assert_array_equal(problem.forbidden(acts), [True, False, False])
    total = problem.score(acts, np.zeros((3, *problem.nodes.shape)))[0]
    assert total[0] == FORBIDDEN
    assert np.all(total[1:] > FORBIDDEN)


def test_a_model_that_predicts_nan_is_a_clear_error():
    from helpers import StandInModel

    model = StandInModel(lambda nodes, actions: np.full((len(actions), *nodes.shape), np.nan))
    with pytest.raises(ValueError, match="not finite"):
        plan(model, sheet(), DEFAULT_POSE, DEFAULT_BODY, "right_arm", PlanConfig(iterations=2))


def test_plan_cli_prints_the_calibrated_f1_from_the_file_beside_the_model(tmp_path, capsys):
    import shutil

    from robe.planning.calibration import Calibration, beside
    from robe.planning.shipped import default_model

    model = tmp_path / "m.pt"
    shutil.copy(default_model(), model)
    args = ["plan", "--cloud", str(EXAMPLES / "cloud.npy"), "--pose"]
    args += [str(EXAMPLES / "person.json"), "--target", "right_arm", "--iterations", "2"]
    args += ["--model", str(model)]
    assert main(args) == 0
    assert "predicted_f1_calibrated" not in json.loads(capsys.readouterr().out)
    # --iterations without --planner: the default planner with that budget
    Calibration("fscore-warm-iterations2", shift=-0.1, half_width=0.15, plans=100).save(
        beside(model)
    )
    assert main(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["predicted_f1_calibrated"] == pytest.approx(
        max(0.0, out["predicted_f1"] - 0.1), abs=1e-4
    )
    low, high = out["predicted_f1_interval"]
    assert low <= out["predicted_f1_calibrated"] <= high
    assert out["calibration"] == str(beside(model))
    # Another planner: the file beside is not its calibration; named, it is an error.
    assert main([*args, "--planner", "fscore"]) == 0
    assert "predicted_f1_calibrated" not in json.loads(capsys.readouterr().out)
    bad = [*args, "--planner", "fscore", "--calibration", str(beside(model))]
    assert main(bad) == 2
    assert "fitted for planner fscore-warm-iterations2, not fscore" in capsys.readouterr().err
