"""bench/workflow.py: per-rule time of a run from Snakemake's benchmark files."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from helpers import CI_CONFIG

SCRIPT = Path(__file__).resolve().parents[2] / "bench" / "workflow.py"
HEADER = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"


def run(*args: str) -> subprocess.CompletedProcess:
    # A projection builds two dry-run DAGs (about 30 s idle); the limit only stops a hang,
    # and leaves room for a loaded machine.
    return subprocess.run(
        [sys.executable, str(SCRIPT), *args], capture_output=True, text=True, timeout=600
    )


def test_sums_per_rule_with_threads(tmp_path):
    for rule, seconds in (("collect_shard", [100.0, 200.0]), ("train_model", [900.0])):
        (tmp_path / rule).mkdir()
        for k, s in enumerate(seconds):
            row = f"{s}\t0:00:00\t1\t1\t1\t1\t0\t0\t90\t{s}\n"
            (tmp_path / rule / f"{k}.tsv").write_text(HEADER + row)
    proc = run("--dir", str(tmp_path), "--threads", "train_model=2")
    assert proc.returncode == 0, proc.stderr
    summary = json.loads(proc.stdout.splitlines()[-1])
    assert summary["rules"]["collect_shard"] == {
        "jobs": 2,
        "wall_s": 300.0,
        "max_s": 200.0,
        "threads": 1,
        "core_s": 300.0,
        "cpu_s": 300.0,
    }
    assert summary["rules"]["train_model"]["core_s"] == 1800.0
    assert summary["core_hours"] == 0.58
    # Two stages: collection (300 core-s on 2 cores: 150 s, but the longest job takes 200 s),
    # then training (900 s wall on its 2 threads, 1800 core-s).
    assert summary["wall_h_estimate"]["2"] == round((200 + 900) / 3600, 2)


def test_exclude_leaves_out_another_configurations_jobs(tmp_path):
    import pandas as pd

    (tmp_path / "bench" / "evaluate").mkdir(parents=True)
    for job, seconds in (("geometric-combo-0", 90.0), ("robe-gnn2d_relative-combo-0", 300.0)):
        row = f"{seconds}\t0:00:00\t1\t1\t1\t1\t0\t0\t90\t10\n"
        (tmp_path / "bench" / "evaluate" / f"{job}.tsv").write_text(HEADER + row)
        group = job.rsplit("-", 2)[0]
        (tmp_path / "eval" / group / "combo").mkdir(parents=True)
        records = pd.DataFrame({"distribution": ["combo"] * 10, "scene_seed": range(10)})
        records.to_parquet(tmp_path / "eval" / group / "combo" / "shard-0.parquet")
    args = ("--dir", str(tmp_path / "bench"), "--records", str(tmp_path / "eval"))
    proc = run(*args, "--exclude", "*gnn2d_relative*")
    assert proc.returncode == 0, proc.stderr
    summary = json.loads(proc.stdout.splitlines()[-1])
    assert summary["rules"]["evaluate"]["jobs"] == 1
    assert summary["evaluation"]["rollouts"] == 10
    assert summary["evaluation"]["core_s_per_rollout"] == 9.0
    everything = json.loads(run(*args).stdout.splitlines()[-1])
    assert everything["evaluation"]["core_s_per_rollout"] == round(390 / 20, 2)


def test_bad_input_is_one_line(tmp_path):
    missing = run("--dir", str(tmp_path / "nope"))
    assert missing.returncode != 0
    assert missing.stderr.strip().startswith("error:")
    (tmp_path / "rule").mkdir()
    (tmp_path / "rule" / "x.tsv").write_text("garbage\n")
    bad = run("--dir", str(tmp_path))
    assert "not a Snakemake benchmark file" in bad.stderr
    assert "Traceback" not in bad.stderr


def _load_bench():
    import importlib.util

    spec = importlib.util.spec_from_file_location("bench_workflow", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_projection_scales_each_job_by_its_work(tmp_path):
    """A fake run of the CI sizes, each job 10 s per unit of work (plus 5 s of process start
    for the evaluation and settling jobs): projecting the same sizes gives the run back, and
    twice the samples per shard twice the collection."""
    bench = _load_bench()
    ci = CI_CONFIG
    ran = bench._effective([ci])
    for rule, jobs in bench.work(ran).items():
        (tmp_path / rule).mkdir()
        for job, units in jobs.items():
            s = 10.0 * units + (5.0 if rule in bench.OVERHEAD_RULES else 0.0)
            (tmp_path / rule / f"{job}.tsv").write_text(
                HEADER + f"{s}\t0\t1\t1\t1\t1\t0\t0\t90\t{s}\n"
            )
    more = tmp_path / "more.yaml"
    more.write_text("data: {samples_per_shard: 6}\nevaluate: {rollouts_per_shard: 2}\n")
    proc = run(
        "--dir",
        str(tmp_path),
        "--threads",
        "train_model=1",
        "--project",
        str(ci),
        str(more),
        "--run-config",
        str(ci),
        "--job-overhead",
        "5",
    )
    assert proc.returncode == 0, proc.stderr
    summary = json.loads(proc.stdout.splitlines()[-1])
    rules = {r: v["core_s"] / 3600 for r, v in summary["rules"].items()}
    projected = summary["projection"]["rules_core_hours"]
    assert projected["collect_shard"] == round(2 * rules["collect_shard"], 2)
    assert projected["train_ppo_sim"] == round(rules["train_ppo_sim"], 2)
    # twice the rollouts per job: twice the work, the process start paid as often
    evaluate = bench.work(ran)["evaluate"]
    want = sum(10.0 * 2 * u + 5.0 for u in evaluate.values()) / 3600
    assert projected["evaluate"] == round(want, 2)
    assert summary["projection"]["missing"] == []
