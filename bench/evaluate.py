"""Where one evaluation job's time goes, phase by phase, against the rollouts themselves.

An evaluation job (``rules/evaluate.smk``) is a fresh Python process that imports the
package, loads its group's model, runs its rollouts (each: rebuild the settled scene, plan,
execute, score), writes its records and logs one MLflow run. This times each phase on one
core, in one run: the cold start of a process importing what the job imports (a subprocess,
median of ``--repeats``), loading the model, settling a scene (what every group paid per
scene before scenes were files) against restoring it from its file, planning (RoBE, the
default 38 x 8) and the geometric rule, executing an action in a fork, scoring, writing the
records and logging the run to a fresh SQLite store. The last line is one JSON object.

    .venv/bin/python bench/evaluate.py [--model robe/shipped/...pt] [--scenes 3]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MLFLOW_DISABLE_TELEMETRY", "true")

#: What an evaluation job's process imports before its first rollout.
_IMPORTS = (
    "import torch, numpy, pandas, pyarrow, mlflow, cma, pybullet;"
    "import robe.evaluation.rollouts, robe.workflow.evaluate, robe.model.loading"
)


def _timed(fn, *args, **kwargs):
    t0 = time.perf_counter()
    out = fn(*args, **kwargs)
    return out, time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", default=None, help="model file (default: the shipped one)")
    parser.add_argument("--scenes", type=int, default=3, help="scenes (rollouts) timed")
    parser.add_argument("--repeats", type=int, default=3, help="cold starts timed")
    parser.add_argument("--distribution", default="combo")
    args = parser.parse_args()

    import numpy as np
    import torch

    torch.set_num_threads(1)
    starts = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", _IMPORTS], check=True, capture_output=True)
        starts.append(time.perf_counter() - t0)

    from robe.evaluation.rollouts import write_records
    from robe.evaluation.scenes import settle_shard
    from robe.geometry.outcome import Scorer
    from robe.model.loading import load_model
    from robe.planning.methods import plan_with
    from robe.planning.shipped import default_model
    from robe.sim.distributions import make_scene
    from robe.workflow.tracking import TrackingConfig, run, setup_store

    path = args.model or str(default_model())
    model, load_s = _timed(load_model, path)
    times: dict[str, list[float]] = {
        k: [] for k in ("settle", "restore", "plan", "geometric", "action", "score")
    }
    records = []
    with tempfile.TemporaryDirectory() as tmp:
        scenes = Path(tmp) / "shard-0.npz"
        meta, _ = _timed(
            settle_shard, args.distribution, 0, args.scenes, scenes, scenes.with_suffix(".json")
        )
        times["settle"] = [meta["seconds"] / args.scenes] * args.scenes
        stored = np.load(scenes)
        from robe.evaluation.scenes import rollout_plan

        for k, (_, target) in enumerate(rollout_plan(0, args.distribution, 0, args.scenes)):
            seed, cloth = int(stored["scene_seed"][k]), stored["cloth"][k]
            scene, dt = _timed(make_scene, args.distribution, seed, None, cloth)
            times["restore"].append(dt)
            with scene:
                scorer = Scorer(scene.surface, scene.pose, scene.body, target)
                res, dt = _timed(
                    plan_with, "robe", model, scene.surface, scene.pose, scene.body, target
                )
                times["plan"].append(dt)
                _, dt = _timed(
                    plan_with, "geometric", None, scene.surface, scene.pose, scene.body, target
                )
                times["geometric"].append(dt)
                outcome, dt = _timed(scene.apply, res.action)
                times["action"].append(dt)
                score, dt = _timed(scorer.score, scene.samples.points(outcome.cloth), res.action)
                times["score"].append(dt)
                records.append({"f1": score.f1, "method": "robe", "target": target})
        _, write_s = _timed(write_records, records, Path(tmp) / "records.parquet")
        tracking = TrackingConfig(
            f"sqlite:///{tmp}/mlflow.db", str(Path(tmp) / "artifacts"), "bench"
        )
        setup_store(tracking, Path(tmp) / "experiment.json")  # once per workflow, not timed

        def log_run() -> None:
            with run(tracking, "bench-evaluate", tags={"rule": "evaluate"}):
                import mlflow

                mlflow.log_params({"group": "bench", "rollouts": len(records)})
                mlflow.log_metrics({"f1_mean": float(np.mean([r["f1"] for r in records]))})

        _, mlflow_s = _timed(log_run)

    med = {k: statistics.median(v) for k, v in times.items()}
    per_job = statistics.median(starts) + load_s + write_s + mlflow_s
    rollout = med["restore"] + med["plan"] + med["action"] + med["score"]
    out = {
        "process_start_s": round(statistics.median(starts), 3),
        "model_load_s": round(load_s, 3),
        "records_write_s": round(write_s, 3),
        "mlflow_run_s": round(mlflow_s, 3),
        **{f"{k}_s": round(v, 3) for k, v in med.items()},
        "per_job_overhead_s": round(per_job, 3),
        "robe_rollout_s": round(rollout, 3),
        "overhead_share_of_10_rollout_job": round(per_job / (per_job + 10 * rollout), 3),
        "settle_saved_per_scene_s": round(med["settle"] - med["restore"], 3),
        "scenes": args.scenes,
        "machine": f"{platform.machine()}, {os.cpu_count()} cores",
    }
    for k, v in out.items():
        print(f"{k:36s} {v}")
    print(json.dumps(out))


if __name__ == "__main__":
    main()
