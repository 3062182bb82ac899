"""The coverage model: the head's inputs, its file, its training and the planner's use."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from helpers import tiny_model

from robe.baselines.geometric import geometric_action
from robe.baselines.ppo.standin import PaperFoldScene
from robe.data.graph import build_graph
from robe.geometry.body import body_points
from robe.geometry.cloud import process_cloud
from robe.geometry.objective import f1_batch
from robe.geometry.pose import DEFAULT_BODY, DEFAULT_POSE
from robe.model.coverage_training import (
    HeadTrainConfig,
    agreement,
    examples,
    expected_f1,
    finds,
    finds_gap,
    train_head,
)
from robe.model.files import ModelFileError
from robe.model.loading import load_model
from robe.model.point_coverage import (
    EDGE_IN,
    POINT_IN,
    CoverageHead,
    CoverageModel,
    HeadConfig,
    features,
    save_coverage,
)
from robe.planning.cmaes import plan
from robe.planning.problem import Problem, predicted_coverage
from robe.planning.settings import PlanConfig

POSE, BODY = np.asarray(DEFAULT_POSE, dtype=float), np.asarray(DEFAULT_BODY, dtype=float)


def coverage_model(seed: int = 0) -> CoverageModel:
    torch.manual_seed(seed)
    return CoverageModel(tiny_model(), CoverageHead(HeadConfig(neighbours=4, hidden=16))).eval()


def test_features_read_the_nearest_predicted_nodes_relative_to_each_point():
    points = torch.tensor([[0.0, 0.0], [1.0, 0.0]])
    nodes = torch.tensor([[0.1, 0.0], [0.9, 0.0], [0.5, 0.5]])
    disp = torch.zeros(2, 3, 2)
    disp[1, 0] = torch.tensor([-0.1, 0.0])  # the second outcome moves node 0 onto point 0
    actions = torch.tensor([[0.1, 0.0, 0.0, 0.0]] * 2)
    edge, point = features(points, nodes, disp, actions, k=2)
    assert edge.shape == (2, 2, 2, EDGE_IN)
    assert point.shape == (2, 2, POINT_IN)
    # Distances in cover radii (0.05 m), nearest first.
    assert edge[0, 0, 0, 2] == pytest.approx(2.0)
    assert edge[1, 0, 0, 2] == pytest.approx(0.0, abs=1e-6)
    assert edge[1, 0, 0, 5] == pytest.approx(2.0)  # that node's displacement, 0.1 m
    assert point[0, 0, 6] == pytest.approx(2.0)  # nearest initial node, 0.1 m


def test_a_saved_coverage_model_loads_with_the_same_probabilities(tmp_path):
    model = coverage_model()
    path = save_coverage(model, tmp_path / "model.pt")
    again = load_model(path)
    assert isinstance(again, CoverageModel)
    points = body_points(POSE, BODY).points
    nodes = process_cloud(PaperFoldScene(0).surface).initial
    disp = np.random.default_rng(0).normal(0, 0.05, (3, len(nodes), 2))
    actions = np.tile([0.0, 0.2, 0.1, -0.3], (3, 1))
    p = model.coverage(points, nodes, disp, actions)
    assert p.shape == (3, len(points))
    assert ((p > 0) & (p < 1)).all()
    np.testing.assert_array_equal(p, again.coverage(points, nodes, disp, actions))


def test_a_coverage_file_without_its_head_is_refused(tmp_path):
    path = save_coverage(coverage_model(), tmp_path / "model.pt")
    payload = torch.load(path, weights_only=True)
    del payload["head"]
    torch.save(payload, path)
    with pytest.raises(ModelFileError, match="without its trunk or head"):
        load_model(path)


def test_the_plan_scores_and_reports_the_heads_expected_f1():
    model = coverage_model()
    scene = PaperFoldScene(0)
    cfg = PlanConfig(iterations=2, population=4, seed=0, reading="fscore", start="geometric")
    res = plan(model, scene.surface, POSE, BODY, "right_arm", cfg)
    problem = Problem(scene.surface, POSE, BODY, "right_arm", cfg, model.graph)
    disp = model.predict_actions(
        problem.graph, torch.as_tensor(res.action[None], dtype=torch.float32)
    )
    p = predicted_coverage(model, problem, res.action[None], disp.numpy())
    total, _, _, after = problem.score(res.action[None], disp.numpy(), p)
    assert res.objective == pytest.approx(float(total[0]), abs=1e-6)
    expected = f1_batch(problem.target_mask, problem.before, after, problem.head_mask)[0]
    assert res.predicted_f1 == pytest.approx(float(expected), abs=1e-6)


def test_the_score_reads_the_heads_coverage_and_a_grasp_off_the_cloth_the_observed():
    model = coverage_model()
    scene = PaperFoldScene(0)
    problem = Problem(scene.surface, POSE, BODY, "right_arm", PlanConfig(), model.graph)
    on = np.r_[problem.nodes[0, :2], 0.0, 0.0]
    actions = np.array([on, [5.0, 5.0, 0.0, 0.0]])
    disp = np.full((2, len(problem.nodes), 2), 0.3)
    p = predicted_coverage(model, problem, actions, disp)
    after = problem.score(actions, disp, p)[3]
    np.testing.assert_array_equal(after[0], p[0])
    np.testing.assert_array_equal(after[1], problem.before.astype(float))


class Samples(list):
    """A dataset as ``examples`` reads one: graphs, and the raw arrays beside them."""

    def __init__(self, graphs, raw):
        super().__init__(graphs)
        self.raw = raw


def paper_fold_samples(n: int, seed: int) -> Samples:
    """n samples of the paper-fold sheet under a known pull of its nodes near the grasp."""
    rng = np.random.default_rng(seed)
    nodes = process_cloud(PaperFoldScene(0).surface).initial
    graphs = []
    for _ in range(n):
        grasp = nodes[rng.integers(len(nodes))]
        release = grasp + rng.uniform(-0.5, 0.5, 2)
        w = np.exp(-((np.linalg.norm(nodes - grasp, axis=1) / 0.3) ** 2))
        y = w[:, None] * (release - grasp)[None]
        graphs.append(build_graph(nodes, np.concatenate([grasp, release]), target=y))
    return Samples(graphs, {"pose": np.tile(POSE, (n, 1)), "body": np.tile(BODY, (n, 1))})


def test_the_head_learns_the_simulated_coverage_and_reruns_the_same():
    trunk = tiny_model()  # untrained: its hard coverage is wrong, the head learns the truth
    fit, val = (
        examples(trunk, paper_fold_samples(12, 0), 4),
        examples(trunk, paper_fold_samples(6, 1), 4),
    )
    cfg = HeadTrainConfig(epochs=30, batch_size=4, lr=3e-3, seed=0)
    runs = [train_head(trunk, fit, val, HeadConfig(neighbours=4, hidden=16), cfg) for _ in range(2)]
    (model, history), (again, _) = runs
    assert history[-1]["train_loss"] < 0.6 * history[0]["train_loss"]
    for a, b in zip(
        model.head.state_dict().values(), again.head.state_dict().values(), strict=True
    ):
        assert torch.equal(a, b)
    scores = agreement(model.head, val)
    assert scores["brier"] < scores["trunk_brier"]
    assert 0 <= scores["f1_abs_error"] <= 1
    assert scores["samples"] == 6


def test_the_torch_f_score_of_expected_counts_is_the_objectives():
    ex = examples(tiny_model(), paper_fold_samples(3, 0), 4)
    p = torch.rand(
        3, ex.label.shape[1], dtype=torch.float64, generator=torch.Generator().manual_seed(0)
    )
    got = expected_f1(ex, p, slice(None)).numpy()
    for i in range(3):
        for j in range(got.shape[1]):
            want = f1_batch(ex.targets[i, j], ex.before[i], p[i : i + 1].numpy(), ex.head[i])[0]
            assert got[i, j] == pytest.approx(want, abs=1e-12)


def test_the_ranking_loss_trains_on_whole_scenes_and_reruns_the_same():
    trunk = tiny_model()
    samples = paper_fold_samples(8, 0)
    samples.raw["scene_seed"] = np.repeat([7, 8], 4)  # two scenes of four pulls
    fit, val = examples(trunk, samples, 4), examples(trunk, paper_fold_samples(4, 1), 4)
    cfg = HeadTrainConfig(epochs=3, batch_size=4, seed=0, rank_weight=1.0)
    runs = [train_head(trunk, fit, val, HeadConfig(neighbours=4, hidden=16), cfg) for _ in range(2)]
    assert runs[0][1] == [
        {**r, "seconds": runs[0][1][k]["seconds"]} for k, r in enumerate(runs[1][1])
    ]
    assert all(np.isfinite(r["train_loss"]) for r in runs[0][1])


def test_conservative_training_rates_its_picks_lower_against_the_data_and_reruns_the_same():
    trunk = tiny_model()
    samples = paper_fold_samples(8, 0)
    samples.raw["scene_seed"] = np.repeat([7, 8], 4)  # two scenes of four pulls
    fit, val = examples(trunk, samples, 4), examples(trunk, paper_fold_samples(4, 1), 4)
    rule = lambda pose, cloud, target: geometric_action(pose, cloud, target).action  # noqa: E731
    found = finds(trunk, samples, fit, 4, per_target=3, sigma=0.2, seed=0, rule=rule)
    assert found.edge.shape[:3] == (2, 10, 3)
    assert list(found.row) == [0, 4]
    head = HeadConfig(neighbours=4, hidden=16)
    plain = HeadTrainConfig(epochs=8, batch_size=4, lr=3e-3, seed=0)
    cautious = HeadTrainConfig(epochs=8, batch_size=4, lr=3e-3, seed=0, conservative=5.0)
    with pytest.raises(ValueError, match="needs the scenes' candidates"):
        train_head(trunk, fit, val, head, cautious)
    base = train_head(trunk, fit, val, head, plain)[0]
    runs = [train_head(trunk, fit, val, head, cautious, found=found)[0] for _ in range(2)]
    weights = [r.head.state_dict().values() for r in runs]
    assert all(torch.equal(a, b) for a, b in zip(*weights, strict=True))
    assert finds_gap(runs[0].head, fit, found) < finds_gap(base.head, fit, found)


def test_the_torch_f_score_guards_gamma_where_one_over_w_is_whole():
    ex = examples(tiny_model(), paper_fold_samples(1, 0), 4)
    n = ex.label.shape[1]
    ex.targets = np.zeros((1, 1, n), dtype=bool)
    ex.targets[0, 0, :3] = True
    ex.head = np.zeros((1, n), dtype=bool)
    ex.before = np.zeros((1, n), dtype=bool)
    ex.before[0, 3:6] = True  # w = 3 / (3 + 3) = 0.5: 1 / w is 2 exactly
    p = torch.zeros(1, n, dtype=torch.float64)
    p[0, :3] = torch.tensor([0.0, 0.2, 1.0])
    want = f1_batch(ex.targets[0, 0], ex.before[0], p.numpy(), ex.head[0])[0]
    assert float(expected_f1(ex, p, slice(None))[0, 0]) == pytest.approx(want, abs=1e-12)


def test_an_imported_coverage_model_is_measured_by_its_head():
    from robe.workflow.import_model import _measure

    scores = _measure(coverage_model(), paper_fold_samples(3, 0))
    assert scores["samples"] == 3
    assert {"cross_entropy", "f1_abs_error", "trunk_f1_abs_error"} <= set(scores)
