"""MLflow beyond one process: the workflow logging to a tracking server, and concurrent jobs
on the server and on the default SQLite store.

The server tests start ``mlflow server`` (SQLite backend, proxied artifacts) on a free port.
One runs part of the CI workflow against it with two jobs at a time and reads the runs back
through the REST API alone, as any other client of the server would; the barrier tests hold
four processes at a barrier so their runs open at the same moment.
"""

from __future__ import annotations

import json
import multiprocessing
import os
import socket
import subprocess
import sys
import time
import traceback
import urllib.error
import urllib.parse
import urllib.request
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml
from helpers import ROOT, load_screenshots, workflow_cmd

from robe.workflow.tracking import TrackingConfig, run, setup_store

MLFLOW = str(Path(sys.executable).with_name("mlflow"))
STARTUP_S = 180  # ~8 s on an idle machine; minutes when every core is busy

#: What the server test runs: two variants trained side by side, then one evaluation shard
#: of each (a child run of its training run).
VARIANTS = ("gnn2d", "gnn3d")
TARGETS = [f"results/models/{v}/run.json" for v in VARIANTS] + [
    f"results/eval/robe-{v}/training/shard-0.parquet" for v in VARIANTS
]


pytestmark = pytest.mark.usefixtures("isolated_mlflow")


# --------------------------------------------------------------------------- the server


@dataclass(frozen=True)
class Server:
    url: str  # http://127.0.0.1:PORT
    artifacts: Path  # --artifacts-destination
    log: Path


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_until_up(url: str, proc: subprocess.Popen, log: Path, timeout: float) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise AssertionError(f"mlflow server exited ({proc.returncode}):\n{tail(log)}")
        try:
            with urllib.request.urlopen(f"{url}/health", timeout=5) as r:
                if r.status == 200:
                    return
        except OSError:  # refused while starting, or a timeout
            pass
        time.sleep(0.5)
    raise AssertionError(f"mlflow server not up after {timeout} s:\n{tail(log)}")


stop = load_screenshots().stop  # by its process id, then its whole process group


def tail(path: Path, n: int = 3000) -> str:
    return path.read_text(errors="replace")[-n:] if path.exists() else ""


@pytest.fixture
def server(tmp_path) -> Iterator[Server]:
    """``mlflow server`` on a free port of 127.0.0.1, stopped whatever the test does."""
    base = tmp_path / "server"
    base.mkdir()
    port = free_port()
    url = f"http://127.0.0.1:{port}"
    log = base / "server.log"
    env = {
        **os.environ,
        "MLFLOW_DISABLE_TELEMETRY": "true",
        "MLFLOW_SERVER_ENABLE_JOB_EXECUTION": "false",  # no GenAI job runner (8 processes)
    }
    env.pop("MLFLOW_TRACKING_URI", None)
    cmd = [
        MLFLOW,
        "server",
        "--host",
        "127.0.0.1",
        "--port",
        str(port),
        "--backend-store-uri",
        f"sqlite:///{base / 'mlflow.db'}",
        "--artifacts-destination",
        str(base / "artifacts"),
        "--serve-artifacts",
        "--workers",
        "2",  # two processes writing one SQLite file
    ]
    with log.open("w") as out:
        proc = subprocess.Popen(
            cmd, cwd=base, env=env, stdout=out, stderr=subprocess.STDOUT, start_new_session=True
        )
    try:
        wait_until_up(url, proc, log, STARTUP_S)
        yield Server(url, base / "artifacts", log)
    finally:
        stop(proc)


# --------------------------------------------------------------------------- REST


def get(server: Server, endpoint: str, **params) -> dict:
    query = urllib.parse.urlencode(params, doseq=True)
    url = f"{server.url}/api/2.0/mlflow/{endpoint}?{query}"
    try:
        with urllib.request.urlopen(url, timeout=30) as r:
            return json.load(r)
    except urllib.error.HTTPError as e:
        raise AssertionError(f"GET {url}: {e.code} {e.read()[:500]!r}") from e


def post(server: Server, endpoint: str, body: dict) -> dict:
    url = f"{server.url}/api/2.0/mlflow/{endpoint}"
    req = urllib.request.Request(
        url,
        data=json.dumps(body).encode(),
        headers={"Content-Type": "application/json"},
        method="POST",
    )
    try:
        with urllib.request.urlopen(req, timeout=30) as r:
            return json.load(r)
    except urllib.error.HTTPError as e:
        raise AssertionError(f"POST {url}: {e.code} {e.read()[:500]!r}") from e


def search_runs(server: Server, experiment_id: str) -> list[dict]:
    runs, token = [], None
    while True:
        body = {"experiment_ids": [experiment_id], "max_results": 500}
        page = post(server, "runs/search", {**body, **({"page_token": token} if token else {})})
        runs += page.get("runs", [])
        token = page.get("next_page_token")
        if not token:
            return runs


def history(server: Server, run_id: str, key: str) -> list[dict]:
    return get(server, "metrics/get-history", run_id=run_id, metric_key=key)["metrics"]


def tags(run: dict) -> dict[str, str]:
    return {t["key"]: t["value"] for t in run["data"].get("tags", [])}


# --------------------------------------------------------------------------- the workflow


@pytest.mark.slow
def test_workflow_logs_to_a_tracking_server(server, tmp_path):
    work = tmp_path / "work"
    work.mkdir()
    override = tmp_path / "server.yaml"
    override.write_text(
        "# Sizes: the training data only, a short planner; the store: the server.\n"
        "data:\n"
        "  shards: {training: 2, body: 0, pose: 0, blanket: 0, combo: 0}\n"
        "plan: {iterations: 3, population: 4}\n"
        # gnn3d is config/full.yaml's, not the default's: defined and evaluated here.
        "models:\n"
        "  gnn3d: {mode: 3d}\n"
        "evaluate:\n"
        "  variants: [gnn2d_bed, gnn2d, gnn3d]\n"
        "  main_variant: gnn2d_bed\n"
        "mlflow:\n"
        f"  uri: {server.url}\n"
        # The server's proxied artifact store (--serve-artifacts). Written with an empty host:
        # a plain `mlflow-artifacts:/robe` would be taken for a relative path by
        # TrackingConfig.resolved (no "://"), and a host (mlflow-artifacts://host:port/robe)
        # is refused by the server.
        "  artifact_root: mlflow-artifacts:///robe\n"
        "  experiment: robe\n"
    )
    cmd = workflow_cmd(
        work,
        str(override),
        "--cores",
        "2",  # two jobs at a time: the trainings, then the evaluations, may log at once
        *TARGETS,
    )
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=1800)
    assert proc.returncode == 0, f"{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"

    exp = get(server, "experiments/get-by-name", experiment_name="robe")["experiment"]
    assert exp["artifact_location"] == "mlflow-artifacts:///robe"
    assert {t["key"]: t["value"] for t in exp["tags"]}["mlflow.experimentKind"] == (
        "custom_model_development"
    )
    runs = {r["info"]["run_name"]: r for r in search_runs(server, exp["experiment_id"])}
    assert set(runs) == {f"train-{v}" for v in VARIANTS} | {
        f"eval-robe-{v}-training-0" for v in VARIANTS
    }
    assert all(r["info"]["status"] == "FINISHED" for r in runs.values())

    epochs = 2  # tests/config/ci.yaml
    train_ids = {}
    for variant in VARIANTS:
        r = runs[f"train-{variant}"]
        run_id = r["info"]["run_id"]
        train_ids[variant] = run_id
        written = json.loads((work / f"results/models/{variant}/run.json").read_text())
        assert written["run_id"] == run_id
        for key in ("train_loss", "val_loss"):
            points = history(server, run_id, key)
            assert sorted(p["step"] for p in points) == list(range(1, epochs + 1)), (key, points)
            assert all(p["value"] > 0 for p in points)
        files = get(server, "artifacts/list", run_id=run_id).get("files", [])
        model = {f["path"]: f for f in files}.get("model.pt")
        assert model is not None, files
        assert not model["is_dir"]
        local = work / f"results/models/{variant}/model.pt"
        assert int(model["file_size"]) == local.stat().st_size
        # Proxied: the file went through the server into its --artifacts-destination.
        stored = server.artifacts / "robe" / run_id / "artifacts" / "model.pt"
        assert stored.read_bytes() == local.read_bytes()

    main_planner = yaml.safe_load((ROOT / "config/config.yaml").read_text())["evaluate"][
        "readings"
    ][0]
    for variant in VARIANTS:
        r = runs[f"eval-robe-{variant}-training-0"]
        assert tags(r)["mlflow.parentRunId"] == train_ids[variant]
        assert tags(r)["group"] == f"robe-{variant}"
        metrics = {m["key"] for m in r["data"]["metrics"]}
        assert f"robe_{variant}_{main_planner}.f1_mean" in metrics  # every variant's planner

    # Whether the two trainings' runs overlapped is up to the scheduler (one can finish before
    # the other starts); runs open at once for certain are the barrier test below.
    assert "database is locked" not in server.log.read_text()


# --------------------------------------------------------------------------- SQLite


JOBS = 4
METRICS = 50


def log_job(cfg: TrackingConfig, index: int, barrier, errors: Path) -> None:
    """One job (a spawned process): wait for the others, then open a run and log
    ``METRICS`` metrics one call at a time, as a training job logs its epochs."""
    try:
        import mlflow

        barrier.wait(timeout=300)
        with run(cfg, f"job-{index}", tags={"job": str(index)}):
            for step in range(METRICS):
                mlflow.log_metric("loss", 1.0 / (step + 1), step=step)
    except BaseException:
        errors.write_text(traceback.format_exc())
        raise


def assert_jobs_log_at_once(cfg: TrackingConfig, tmp_path: Path) -> None:
    """``JOBS`` spawned processes, held at a barrier so their runs open at the same moment,
    each log ``METRICS`` metrics; every run and every step must arrive."""
    exp_id = setup_store(cfg, tmp_path / "experiment.json")  # once, before the jobs
    ctx = multiprocessing.get_context("spawn")
    barrier = ctx.Barrier(JOBS)
    errors = [tmp_path / f"error-{i}.txt" for i in range(JOBS)]
    procs = [ctx.Process(target=log_job, args=(cfg, i, barrier, errors[i])) for i in range(JOBS)]
    for p in procs:
        p.start()
    try:
        for p in procs:
            p.join(timeout=600)
    finally:
        for p in procs:
            if p.is_alive():
                p.kill()
                p.join()
    text = "\n".join(e.read_text() for e in errors if e.exists())
    assert "database is locked" not in text
    assert not text
    assert [p.exitcode for p in procs] == [0] * JOBS

    import mlflow

    client = mlflow.MlflowClient(tracking_uri=cfg.resolved().uri)
    runs = client.search_runs([exp_id])
    assert sorted(r.info.run_name for r in runs) == [f"job-{i}" for i in range(JOBS)]
    for r in runs:
        assert r.info.status == "FINISHED"
        steps = [m.step for m in client.get_metric_history(r.info.run_id, "loss")]
        assert sorted(steps) == list(range(METRICS))


@pytest.mark.slow
def test_sqlite_store_takes_four_jobs_logging_at_once(tmp_path):
    cfg = TrackingConfig(
        uri=f"sqlite:///{tmp_path / 'mlflow' / 'mlflow.db'}",
        artifact_root=str(tmp_path / "mlflow" / "artifacts"),
        experiment="robe",
    )
    assert_jobs_log_at_once(cfg, tmp_path)


@pytest.mark.slow
def test_tracking_server_takes_four_jobs_logging_at_once(server, tmp_path):
    cfg = TrackingConfig(
        uri=server.url, artifact_root="mlflow-artifacts:///robe", experiment="robe"
    )
    assert_jobs_log_at_once(cfg, tmp_path)
    assert "database is locked" not in server.log.read_text()
