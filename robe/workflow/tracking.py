"""MLflow tracking: one explicit store per workflow, never MLflow's CWD-dependent default.

Snakemake owns the artifacts (model files are rule outputs); MLflow indexes them. The store
is created once, by one rule, before any job logs to it: a fresh SQLite store migrates its
schema on first use, and parallel first uses race.
"""

from __future__ import annotations

import contextlib
import os
import re
import subprocess
from dataclasses import dataclass
from pathlib import Path

from robe.files import write_json

os.environ.setdefault("MLFLOW_DISABLE_TELEMETRY", "true")  # no internet on most nodes

#: MLflow's experiment kind tag: "custom_model_development" marks the experiment as model
#: training. MLflow 3.18's UI itself follows its ``workflowType`` URL parameter (else the
#: browser's last choice, GenAI at first): ``ui_url`` links the runs view.
EXPERIMENT_KIND_TAG = "mlflow.experimentKind"
EXPERIMENT_KIND = "custom_model_development"


@dataclass(frozen=True)
class TrackingConfig:
    """Where runs go. A relative SQLite path or artifact root is relative to the workdir."""

    uri: str = "sqlite:///results/mlflow/mlflow.db"
    artifact_root: str = "results/mlflow/artifacts"
    experiment: str = "robe"

    def resolved(self, workdir: str | Path = ".") -> TrackingConfig:
        """Absolute paths, so every job (whatever its CWD) talks to the same store."""
        workdir = Path(workdir).resolve()
        uri = self.uri
        prefix = "sqlite:///"
        if uri.startswith(prefix) and not uri.startswith(prefix + "/"):
            uri = prefix + str(workdir / uri[len(prefix) :])  # sqlite:////abs/path.db
        root = self.artifact_root
        if not _URI.match(root):  # a path, not a URI (file:, s3:, mlflow-artifacts:, ...)
            root = (workdir / root).resolve().as_uri()
        return TrackingConfig(uri, root, self.experiment)


_URI = re.compile(r"^[A-Za-z][A-Za-z0-9+.-]*:")


def ui_url(base: str, experiment_id: str) -> str:
    """The MLflow UI's runs view of an experiment (model-training mode, not GenAI)."""
    return f"{base.rstrip('/')}/#/experiments/{experiment_id}?workflowType=machine_learning"


def _mlflow():
    import mlflow

    return mlflow


def setup_store(cfg: TrackingConfig, out: str | Path) -> str:
    """Create the store and the experiment (idempotent); write {uri, experiment_id} to out."""
    mlflow = _mlflow()
    cfg = cfg.resolved()
    if cfg.uri.startswith("sqlite:///"):
        Path(cfg.uri[len("sqlite:///") :]).parent.mkdir(parents=True, exist_ok=True)
    if cfg.artifact_root.startswith("file://"):
        Path(cfg.artifact_root[len("file://") :]).mkdir(parents=True, exist_ok=True)
    client = mlflow.MlflowClient(tracking_uri=cfg.uri)
    exp = client.get_experiment_by_name(cfg.experiment)
    exp_id = (
        exp.experiment_id
        if exp
        else client.create_experiment(cfg.experiment, artifact_location=cfg.artifact_root)
    )
    client.set_experiment_tag(exp_id, EXPERIMENT_KIND_TAG, EXPERIMENT_KIND)
    write_json(out, {"uri": cfg.uri, "experiment": cfg.experiment, "experiment_id": exp_id})
    return exp_id


def git_commit() -> str:
    """The commit of the code running, or "unknown" outside a git checkout."""
    try:
        out = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=10,
            cwd=Path(__file__).resolve().parent,
            check=True,
        )
        return out.stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"


@contextlib.contextmanager
def run(
    cfg: TrackingConfig,
    name: str,
    *,
    tags: dict[str, str] | None = None,
    parent_run_id: str | None = None,
):
    """Start a run named ``name`` (deterministic, from wildcards) and yield it."""
    mlflow = _mlflow()
    cfg = cfg.resolved()
    mlflow.set_tracking_uri(cfg.uri)
    exp = mlflow.get_experiment_by_name(cfg.experiment)
    if exp is None:
        raise RuntimeError(
            f"MLflow experiment {cfg.experiment!r} is missing at {cfg.uri}; "
            "the mlflow_setup rule creates it"
        )
    all_tags = {"robe.git_commit": git_commit(), **(tags or {})}
    if parent_run_id:
        all_tags["mlflow.parentRunId"] = parent_run_id
    with mlflow.start_run(experiment_id=exp.experiment_id, run_name=name, tags=all_tags) as r:
        yield r


def write_run(path: str | Path, run_id: str, variant: str) -> Path:
    """A model variant's ``run.json``: its MLflow run, for evaluation runs to link to."""
    return write_json(path, {"run_id": run_id, "variant": variant, "run_name": f"train-{variant}"})
