"""Where a workflow run's time went: Snakemake's per-job benchmark files, summed per rule.

Every expensive rule has a ``benchmark:`` directive, so a finished run leaves one TSV per job
under ``benchmarks/{rule}/``. This prints, per rule, the jobs, the summed and the longest
wall-clock seconds, core-seconds (wall x the rule's threads, given as RULE=N) and CPU
seconds (the job's own user + system time as Snakemake samples it: other load does not
inflate it, but processes a job forks and reaps between samples are missed, so quote
core-seconds), and the totals in core-hours. With ``--records`` it also divides the evaluation's
core-seconds by the rollouts recorded (a method's rollout, and a scene shared by a group), and it
estimates the wall time on ``--cores`` cores from the stages' jobs (each stage waits for the
one before; within a stage, jobs spread over the cores). Resumed runs add up: each job's
file is its last execution. ``--exclude`` leaves out jobs of another configuration that
share the directory (say the ablation's variants: ``--exclude '*gnn2d_relative*'``).

``--project FILE ...`` projects another configuration (files overlaid on the default, as
``--configfile`` would) from this run's jobs (the run's configuration: ``--run-config``):
each job's time scales with its work (collection per sample, settling per scene, an
evaluation group per method-rollout, training per training sample x epoch, PPO on the
model per timestep, PPO in the simulator per pool settle and simulated step, the shared first
rollout once; the other jobs as they took), then sums and spreads over ``--cores`` as above.
It is a projection, not a measurement: a job kind the run did not have is listed as missing.

    .venv/bin/python bench/workflow.py [--dir benchmarks] [--threads train_model=2]
        [--records results/eval] [--cores 2 16] [--exclude GLOB ...]
        [--project config/full.yaml [--run-config my.yaml ...]]

The last line is one JSON object.
"""

from __future__ import annotations

import argparse
import csv
import fnmatch
import json
import os
import platform
import sys
from collections.abc import Sequence
from pathlib import Path

#: The workflow's stages in order (a stage's jobs wait for the one before), for the wall-time
#: estimate; rules not listed count as one last stage.
STAGES = (
    ("demo_rollout", "collect_shard", "settle_scenes", "ppo_first_rollout"),
    ("merge_data", "import_model"),
    ("train_model", "train_ppo_sim"),
    ("combine_ensemble", "train_ppo_model"),
    ("evaluate",),
    ("tables", "examples", "learning_curves", "ablation", "readings"),
)


def read_times(path: Path) -> tuple[float, float]:
    """(wall-clock seconds, CPU seconds) of the job: the ``s`` and ``cpu_time`` columns."""
    with path.open(newline="") as fh:
        rows = list(csv.DictReader(fh, delimiter="\t"))
    if not rows or "s" not in rows[0]:
        raise ValueError(f"{path}: not a Snakemake benchmark file (no 's' column)")
    wall = float(rows[0]["s"])
    cpu = rows[0].get("cpu_time")
    return wall, float(cpu) if cpu not in (None, "", "NA", "-") else wall


def excluded(path: Path, patterns: Sequence[str]) -> bool:
    """Whether a benchmark file (matched as RULE/JOB, without .tsv) is left out."""
    name = f"{path.parent.name}/{path.stem}"
    return any(fnmatch.fnmatch(name, p) or fnmatch.fnmatch(path.stem, p) for p in patterns)


def summarise(root: Path, threads: dict[str, int], exclude: Sequence[str] = ()) -> dict:
    rules, core_jobs = {}, {}
    for rule_dir in sorted(p for p in root.iterdir() if p.is_dir()):
        files = [f for f in sorted(rule_dir.glob("*.tsv")) if not excluded(f, exclude)]
        times = [read_times(f) for f in files]
        if not times:
            continue
        n = threads.get(rule_dir.name, 1)
        wall = [t[0] for t in times]
        core_jobs[rule_dir.name] = {f.stem: n * w for f, w in zip(files, wall, strict=True)}
        rules[rule_dir.name] = {
            "jobs": len(times),
            "wall_s": round(sum(wall), 1),
            "max_s": round(max(wall), 1),
            "threads": n,
            "core_s": round(n * sum(wall), 1),
            "cpu_s": round(sum(t[1] for t in times), 1),
        }
    total = sum(r["core_s"] for r in rules.values())
    cpu = sum(r["cpu_s"] for r in rules.values())
    return {
        "rules": rules,
        "core_hours": round(total / 3600, 2),
        "cpu_hours": round(cpu / 3600, 2),
        "machine": machine(),
        "_core_jobs": core_jobs,
    }


def estimate_wall_h(
    core_jobs: dict[str, list[float]], threads: dict[str, int], cores: int
) -> float:
    """Hours on ``cores`` cores: per stage the larger of its longest job and its
    core-seconds spread over the cores (jobs of a rule with N threads take N cores)."""
    listed = {r for stage in STAGES for r in stage}
    stages = [*STAGES, tuple(r for r in core_jobs if r not in listed)]
    total = 0.0
    for stage in stages:
        jobs = [(t, threads.get(r, 1)) for r in stage for t in core_jobs.get(r, [])]
        if jobs:
            longest = max(t / min(n, cores) for t, n in jobs)
            total += max(longest, sum(t for t, _ in jobs) / cores)
    return round(total / 3600, 2)


def rollout_costs(records: Path, core_s: float, exclude: Sequence[str] = ()) -> dict:
    """Evaluation core-seconds (the evaluation jobs and the settling of their scenes) per
    recorded rollout and per evaluated scene; the records
    of results/eval/{group}/{distribution}/shard-{k} match ``--exclude`` as the job
    evaluate/{group}-{distribution}-{k}."""
    import pandas as pd

    files = [
        f
        for f in sorted(records.rglob("*.parquet"))
        if not excluded(
            Path("evaluate")
            / f"{f.parent.parent.name}-{f.parent.name}-{f.stem.removeprefix('shard-')}",
            exclude,
        )
    ]
    if not files:
        raise ValueError(f"{records}: no evaluation records")
    frames = [pd.read_parquet(f, columns=["distribution", "scene_seed"]) for f in files]
    rollouts = sum(len(f) for f in frames)
    scenes = sum(len(f.drop_duplicates()) for f in frames)  # a group's job restores each once
    return {
        "rollouts": rollouts,
        "scenes": scenes,
        "core_s_per_rollout": round(core_s / rollouts, 2),
        "core_s_per_scene": round(core_s / scenes, 2),
    }


def work(config: dict) -> dict[str, dict[str, float]]:
    """RULE -> {JOB: units of work} of a configuration's jobs (the units ``--project``
    scales by; a job whose time does not scale with the configuration counts 1)."""
    from robe.baselines.ppo.config import PPOConfig
    from robe.data.dataset import SplitSettings, split_indices
    from robe.geometry.body import TARGETS
    from robe.workflow import grid
    from robe.workflow.variants import TRAINED, of_kind

    data, ev = config["data"], config["evaluate"]
    per = data["samples_per_shard"]
    out: dict[str, dict[str, float]] = {"demo_rollout": {"demo": 1}}
    out["collect_shard"] = {
        f"{d}-{k}": per
        for d in grid.collected_distributions(config)
        for k in range(data["shards"][d])
    }
    split = data["split"]
    n_train = len(split_indices(data["shards"]["training"] * per, SplitSettings(**split))["train"])
    out["train_model"] = {}
    for v in of_kind(config, TRAINED):
        spec = config["models"][v]
        samples = min(spec.get("train_samples") or n_train, n_train)
        out["train_model"][v] = samples * spec.get("epochs", config["train"]["epochs"])
    methods = ev["methods"]
    for env in grid.PPO_ENVS:
        if f"ppo_{env}" not in methods:
            continue
        section = config["ppo" if env == "sim" else "ppo_model"]
        steps = section.get("timesteps", PPOConfig.timesteps)
        if env == "model":
            out["train_ppo_model"] = dict.fromkeys(TARGETS, steps)
            continue
        # In the simulator a pool settle costs about what a step does (~3 s each). The first
        # rollout is simulated once for every target (rule ppo_first_rollout); a training
        # settles its pool and simulates the steps after it.
        envs = section.get("n_envs", PPOConfig.n_envs)
        first = section.get("n_steps", PPOConfig.n_steps) * envs
        settles = section.get("pool_size", PPOConfig.pool_size) * envs
        out["ppo_first_rollout"] = {"sim": settles + first}
        later = -(-steps // first) * first - first  # PPO collects whole rollouts
        out["train_ppo_sim"] = dict.fromkeys(TARGETS, settles + max(later, 0))
    out["settle_scenes"] = {
        f"{d}-{k}": grid.shard_rollouts(config, d)
        for d in ev["distributions"]
        for k in range(ev["shards"])
    }
    out["evaluate"] = {}
    for g in grid.eval_groups(config):
        for d in grid.group_distributions(config, g):
            n = grid.group_rollouts(config, g, d)
            units = sum(min(n, m.get("rollouts") or n) for m in grid.group_methods(config, g))
            for k in range(grid.group_shards(config, g)):
                out["evaluate"][f"{g}-{d}-{k}"] = units
    return out


def _kind(rule: str, job: str) -> str:
    """What a job's cost per unit is shared with: its evaluation group, its model variant,
    or the whole rule."""
    if rule == "evaluate":
        return job.rsplit("-", 2)[0]
    return job if rule == "train_model" else rule


#: Rules whose jobs pay a process start beside their work (``--job-overhead`` each).
OVERHEAD_RULES = ("settle_scenes", "evaluate")


def project(
    times: dict[str, dict[str, float]], ran: dict, target: dict, overhead: float = 0.0
) -> tuple[dict[str, list[float]], list[str]]:
    """Projected core-seconds per job (RULE -> list) of ``target`` from a run of ``ran``,
    and the job kinds the run has no time for. ``overhead``: seconds an evaluation or
    settling job pays whatever its size (its process start), kept apart from the per-unit
    rate so that smaller jobs pay it more often."""
    done, want = work(ran), work(target)
    rate: dict[tuple[str, str], float] = {}
    for rule, jobs in times.items():
        units: dict[str, list[float]] = {}
        fixed = overhead if rule in OVERHEAD_RULES else 0.0
        for job, core_s in jobs.items():
            u = done.get(rule, {}).get(job)
            if u:
                units.setdefault(_kind(rule, job), []).append(max(core_s - fixed, 0.0) / u)
        for kind, rates in units.items():
            rate[(rule, kind)] = sum(rates) / len(rates)
    out: dict[str, list[float]] = {}
    missing = []
    for rule, jobs in want.items():
        for job, u in jobs.items():
            r = rate.get((rule, _kind(rule, job)))
            if r is None:
                missing.append(f"{rule}/{_kind(rule, job)}")
                continue
            out.setdefault(rule, []).append(r * u + (overhead if rule in OVERHEAD_RULES else 0))
    for rule, jobs in times.items():  # the rest (merges, tables, figures) as they took
        if rule not in want:
            out[rule] = list(jobs.values())
    return out, sorted(set(missing))


def _effective(files: Sequence[Path]) -> dict:
    from robe.workflow.config import effective_config

    root = Path(__file__).resolve().parents[1]
    return effective_config(
        [root / "config" / "config.yaml", *files], root / "config" / "schema.yaml"
    )


def machine() -> str:
    """CPU model and core count of this machine (the one reading the files)."""
    cpu = platform.processor() or platform.machine()
    info = Path("/proc/cpuinfo")
    if info.exists():
        names = [
            ln.split(":", 1)[1].strip()
            for ln in info.read_text().splitlines()
            if ln.startswith("model name")
        ]
        cpu = names[0] if names else cpu
    return f"{cpu}, {os.cpu_count()} cores"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dir", type=Path, default=Path("benchmarks"))
    parser.add_argument(
        "--threads",
        nargs="*",
        default=["train_model=2"],
        help="RULE=N: threads per job of a multi-threaded rule",
    )
    parser.add_argument("--records", type=Path, help="evaluation records (results/eval)")
    parser.add_argument(
        "--cores",
        type=int,
        nargs="*",
        default=[2, 16],
        help="core counts to estimate the wall time for",
    )
    parser.add_argument(
        "--exclude",
        nargs="*",
        default=[],
        help="GLOB: leave out jobs whose RULE/JOB name (or JOB name) matches",
    )
    parser.add_argument(
        "--project",
        type=Path,
        nargs="*",
        help="FILE: project this configuration (overlaid on the default) from the run's jobs",
    )
    parser.add_argument(
        "--job-overhead",
        type=float,
        default=7.1,
        help="seconds of process start per evaluation or settling job, for --project "
        "(bench/evaluate.py's per_job_overhead_s)",
    )
    parser.add_argument(
        "--run-config",
        type=Path,
        nargs="*",
        default=[],
        help="FILE: the run's configuration files (overlaid on the default)",
    )
    args = parser.parse_args()
    if not args.dir.is_dir():
        sys.exit(f"error: {args.dir} does not exist (run the workflow first)")
    try:
        threads = {k: int(v) for k, v in (t.split("=", 1) for t in args.threads)}
    except ValueError:
        sys.exit("error: --threads takes RULE=N entries, e.g. train_model=2")
    try:
        summary = summarise(args.dir, threads, args.exclude)
    except ValueError as err:
        sys.exit(f"error: {err}")
    times = summary.pop("_core_jobs")
    core_jobs = {rule: list(jobs.values()) for rule, jobs in times.items()}
    summary["wall_h_estimate"] = {
        str(n): estimate_wall_h(core_jobs, threads, n) for n in args.cores
    }
    if args.records is not None and "evaluate" in summary["rules"]:
        # The evaluation's cost includes settling its scenes once (settle_scenes).
        core_s = sum(
            summary["rules"][r]["core_s"]
            for r in ("evaluate", "settle_scenes")
            if r in summary["rules"]
        )
        try:
            summary["evaluation"] = rollout_costs(args.records, core_s, args.exclude)
        except ValueError as err:
            sys.exit(f"error: {err}")
    if args.project:
        try:
            ran, target = _effective(args.run_config), _effective(args.project)
        except (OSError, ValueError) as err:
            sys.exit(f"error: {err}")
        jobs, missing = project(times, ran, target, args.job_overhead)
        summary["projection"] = {
            "config": [str(p) for p in args.project],
            "core_hours": round(sum(map(sum, jobs.values())) / 3600, 2),
            "rules_core_hours": {r: round(sum(t) / 3600, 2) for r, t in jobs.items()},
            "wall_h_estimate": {str(n): estimate_wall_h(jobs, threads, n) for n in args.cores},
            "missing": missing,
        }
    for rule, r in summary["rules"].items():
        print(
            f"{rule:16s} {r['jobs']:4d} jobs  {r['wall_s'] / 60:8.1f} min wall "
            f"(longest {r['max_s'] / 60:.1f})  {r['core_s'] / 3600:6.2f} core-h  "
            f"{r['cpu_s'] / 3600:6.2f} CPU-h"
        )
    print(
        f"total {summary['core_hours']:.2f} core-hours (wall x threads), "
        f"{summary['cpu_hours']:.2f} CPU-hours"
    )
    for n, h in summary["wall_h_estimate"].items():
        print(f"estimated wall time on {n} cores: {h:.2f} h")
    if "evaluation" in summary:
        e = summary["evaluation"]
        print(
            f"evaluation: {e['core_s_per_rollout']} core-s per rollout ({e['rollouts']}), "
            f"{e['core_s_per_scene']} per scene ({e['scenes']})"
        )
    if "projection" in summary:
        pr = summary["projection"]
        print(
            f"projected {' '.join(pr['config'])}: {pr['core_hours']:.2f} core-hours, "
            + ", ".join(f"{h:.2f} h on {n} cores" for n, h in pr["wall_h_estimate"].items())
            + (f" (no time for {', '.join(pr['missing'])})" if pr["missing"] else "")
        )
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
