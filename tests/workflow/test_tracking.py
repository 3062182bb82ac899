"""MLflow tracking: the explicit store, its setup rule and runs, on a SQLite store in tmp_path."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from robe.workflow.tracking import TrackingConfig, run, setup_store, ui_url

pytestmark = pytest.mark.usefixtures("isolated_mlflow")


@pytest.fixture(scope="module")
def base(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("tracking")


@pytest.fixture(scope="module")
def cfg(base) -> TrackingConfig:
    """A store with absolute paths (a fresh SQLite store migrates for seconds: one per module)."""
    return TrackingConfig(
        uri=f"sqlite:///{base / 'mlflow' / 'mlflow.db'}",
        artifact_root=str(base / "mlflow" / "artifacts"),
        experiment="robe-test",
    )


@pytest.fixture(scope="module")
def store(cfg, base) -> tuple[TrackingConfig, str]:
    """(config, experiment id) of the module's store, set up once."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("MLFLOW_DISABLE_TELEMETRY", "true")
        return cfg, setup_store(cfg, base / "info" / "mlflow.json")


def client(cfg: TrackingConfig):
    import mlflow

    return mlflow.MlflowClient(tracking_uri=cfg.resolved().uri)


# --------------------------------------------------------------------------- config


def test_resolved_makes_relative_paths_absolute(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    cfg = TrackingConfig(uri="sqlite:///x/y.db", artifact_root="art/root", experiment="e")
    out = cfg.resolved()
    root = tmp_path.resolve()
    assert out.uri == f"sqlite:///{root / 'x' / 'y.db'}"
    assert out.uri.startswith("sqlite:////")
    assert out.artifact_root == (root / "art" / "root").as_uri()
    assert out.artifact_root.startswith("file://")
    assert out.experiment == "e"


def test_resolved_against_an_explicit_workdir(tmp_path):
    cfg = TrackingConfig(uri="sqlite:///x/y.db", artifact_root="art")
    out = cfg.resolved(tmp_path)
    assert out.uri == f"sqlite:///{tmp_path.resolve() / 'x' / 'y.db'}"
    assert out.artifact_root == (tmp_path.resolve() / "art").as_uri()


def test_resolved_keeps_absolute_paths_and_uris(tmp_path):
    cfg = TrackingConfig(
        uri=f"sqlite:///{tmp_path}/z.db",
        artifact_root="s3://bucket/runs",
        experiment="e",
    )
    out = cfg.resolved("/somewhere/else")
    assert out.uri == cfg.uri
    assert out.artifact_root == "s3://bucket/runs"
    assert out.resolved() == out  # idempotent
    other = TrackingConfig(uri="http://localhost:5000", artifact_root="file:///data/a")
    assert other.resolved(tmp_path) == other


# --------------------------------------------------------------------------- setup


def test_setup_store_creates_experiment_and_writes_json(store, base):
    cfg, exp_id = store
    info = json.loads((base / "info" / "mlflow.json").read_text())
    assert info == {"uri": cfg.resolved().uri, "experiment": "robe-test", "experiment_id": exp_id}
    assert (base / "mlflow" / "mlflow.db").is_file()
    assert (base / "mlflow" / "artifacts").is_dir()
    exp = client(cfg).get_experiment_by_name("robe-test")
    assert exp is not None
    assert exp.experiment_id == exp_id
    assert exp.artifact_location == cfg.resolved().artifact_root
    # The UI opens it on the training runs (model-training mode), not the GenAI pages.
    assert exp.tags["mlflow.experimentKind"] == "custom_model_development"


def test_setup_store_is_idempotent(store, tmp_path):
    cfg, first = store
    second = setup_store(cfg, tmp_path / "again.json")
    assert second == first
    assert json.loads((tmp_path / "again.json").read_text())["experiment_id"] == first
    names = [e.name for e in client(cfg).search_experiments()]
    assert names.count("robe-test") == 1


def test_setup_store_and_run_with_relative_paths(store, base, monkeypatch):
    """The same store reached through paths relative to the workdir."""
    _, exp_id = store
    monkeypatch.chdir(base)
    rel = TrackingConfig(
        uri="sqlite:///mlflow/mlflow.db", artifact_root="mlflow/artifacts", experiment="robe-test"
    )
    assert setup_store(rel, "info/relative.json") == exp_id
    info = json.loads((base / "info" / "relative.json").read_text())
    assert info["uri"] == f"sqlite:///{base.resolve() / 'mlflow' / 'mlflow.db'}"
    assert info["experiment_id"] == exp_id
    with run(rel, "rel") as r:
        run_id = r.info.run_id
        assert r.info.experiment_id == exp_id
        assert r.info.artifact_uri.startswith((base.resolve() / "mlflow" / "artifacts").as_uri())
    assert client(rel).get_run(run_id).info.run_name == "rel"


# --------------------------------------------------------------------------- runs


def test_run_has_name_tags_and_commit(store):
    cfg, exp_id = store
    with run(cfg, "train-gnn2d-s0", tags={"robe.rule": "train", "robe.variant": "gnn2d"}) as r:
        run_id = r.info.run_id
    got = client(cfg).get_run(run_id)
    assert got.info.experiment_id == exp_id
    assert got.info.run_name == "train-gnn2d-s0"
    assert got.info.status == "FINISHED"
    tags = got.data.tags
    assert tags["mlflow.runName"] == "train-gnn2d-s0"
    assert tags["robe.rule"] == "train"
    assert tags["robe.variant"] == "gnn2d"
    assert tags["robe.git_commit"]  # a commit hash, or "unknown" outside a checkout
    assert "mlflow.parentRunId" not in tags


def test_run_with_parent(store):
    cfg, _ = store
    with run(cfg, "parent") as parent:
        parent_id = parent.info.run_id
    with run(cfg, "child", parent_run_id=parent_id, tags={"k": "v"}) as child:
        child_id = child.info.run_id
    tags = client(cfg).get_run(child_id).data.tags
    assert tags["mlflow.parentRunId"] == parent_id
    assert tags["k"] == "v"
    assert "robe.git_commit" in tags


def test_run_tags_override_the_commit(store):
    cfg, _ = store
    with run(cfg, "pinned", tags={"robe.git_commit": "abc123"}) as r:
        run_id = r.info.run_id
    assert client(cfg).get_run(run_id).data.tags["robe.git_commit"] == "abc123"


def test_run_failure_marks_the_run_failed(store):
    cfg, _ = store
    started = []

    def fail() -> None:
        with run(cfg, "broken") as r:
            started.append(r.info.run_id)
            raise KeyError("boom")

    with pytest.raises(KeyError, match="boom"):
        fail()
    assert client(cfg).get_run(started[0]).info.status == "FAILED"


def test_run_without_experiment_points_at_mlflow_setup(store):
    cfg, _ = store
    missing = TrackingConfig(cfg.uri, cfg.artifact_root, experiment="never-created")
    with pytest.raises(RuntimeError, match="mlflow_setup"), run(missing, "orphan"):
        pass  # pragma: no cover
    assert client(cfg).get_experiment_by_name("never-created") is None


def test_artifact_uris_of_any_scheme_are_kept_and_the_ui_link_opens_the_runs():
    for root in ("mlflow-artifacts:///robe", "s3://bucket/robe", "file:///data/robe"):
        assert TrackingConfig("sqlite:///x.db", root).resolved().artifact_root == root
    url = ui_url("http://127.0.0.1:5000/", "3")
    assert url == "http://127.0.0.1:5000/#/experiments/3?workflowType=machine_learning"


def test_a_variants_run_file_names_its_run_for_evaluations_to_link_to(tmp_path):
    import json

    from robe.workflow.tracking import write_run

    path = write_run(tmp_path / "run.json", "abc123", "gnn2d_bed")
    assert json.loads(path.read_text()) == {
        "run_id": "abc123",
        "variant": "gnn2d_bed",
        "run_name": "train-gnn2d_bed",
    }
