"""The Snakemake workflow: config validation, dry run, lint, and a small end-to-end run."""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from helpers import overlay

from robe.data.collect import CollectParams, collect_shard

ROOT = Path(__file__).resolve().parents[2]
CI_CONFIG = ROOT / "tests" / "config" / "ci.yaml"
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))


def snakemake(
    workdir: Path, *args: str, check: bool = True, root: Path = ROOT
) -> subprocess.CompletedProcess:
    cmd = [
        SNAKEMAKE,
        "-s",
        str(root / "Snakefile"),
        "--directory",
        str(workdir),
        "--configfile",
        str(CI_CONFIG),
        "--cores",
        "2",
        *args,
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=1200)
    if check and proc.returncode != 0:
        raise AssertionError(
            f"{' '.join(cmd)} failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
        )
    return proc


def job_counts(output: str) -> dict[str, int]:
    """Parse Snakemake's 'Job stats' table."""
    table = output.split("Job stats:")[1]
    return {m[1]: int(m[2]) for m in re.finditer(r"^(\w+)\s+(\d+)$", table, re.M)}


def test_dry_run_lists_expected_jobs(tmp_path):
    proc = snakemake(tmp_path, "-n")
    counts = job_counts(proc.stdout + proc.stderr)
    assert counts["demo_rollout"] == 1
    assert counts["collect_shard"] == 6 + 2  # and the coverage head's own two
    assert counts["merge_data"] == 5
    assert counts["merge_coverage"] == counts["train_coverage"] == 1  # the main variant's head
    assert counts["train_model"] == 2  # its trunk and the paper's cloth-only model
    assert counts["train_ppo_sim"] == counts["train_ppo_model"] == 10
    assert counts["ppo_first_rollout"] == 1  # simulated once, read by every target's training
    # (RoBE + 3 baselines) x 5 distributions + the other two variants x (training, combo)
    assert counts["evaluate"] == 4 * 5 + 2 * 2
    assert counts["calibrate"] == 1  # the main variant's, for robe plan
    assert counts["tables"] == counts["examples"] == counts["learning_curves"] == 1
    assert counts["all"] == 1


def test_lint_only_complains_about_conda(tmp_path):
    proc = snakemake(tmp_path, "--lint", check=False)
    text = proc.stdout + proc.stderr
    lints = re.findall(r"^\s+\* (.+?):?$", text, re.M)
    # One virtual environment serves every rule: no per-rule conda env, by design.
    assert set(lints) <= {"Specify a conda environment or container for each rule."}, text


def test_bad_config_is_rejected(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("demo:\n  distribution: moon\nnot_a_key: 1\n")
    proc = snakemake(tmp_path, "-n", "--configfile", str(bad), check=False)
    assert proc.returncode != 0
    text = proc.stdout + proc.stderr
    assert "demo.distribution: 'moon' is not one of" in text
    assert "'not_a_key' was unexpected" in text


def copy_workflow(dest: Path) -> Path:
    """The workflow's files (Snakefile, rules, config, the robe package) in a folder of their
    own, so that a test can edit code without touching the checkout."""
    dest.mkdir(parents=True)
    for name in ("Snakefile", "rules", "config", "robe", "report", "profiles"):
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(src, dest / name)
    return dest


def planned(proc: subprocess.CompletedProcess) -> str:
    return proc.stdout + proc.stderr


def planned_overlay(tmp_path: Path, target: str, *overlays: str) -> str:
    """The dry run's plan for ``target`` with the named overlays on the default configuration."""
    files = [str(overlay(name)) for name in ("config.yaml", *overlays)]
    return planned(snakemake(tmp_path, "-n", target, "--configfile", *files))


def edit(path: Path) -> None:
    with path.open("a") as f:
        f.write("\n# an edit\n")


@pytest.mark.slow
def test_end_to_end_then_nothing_to_do(tmp_path, isolated_mlflow):
    snakemake(tmp_path)
    assert (tmp_path / "results/demo/rollout.npz").stat().st_size > 0
    assert (tmp_path / "results/demo/rollout.png").stat().st_size > 0
    assert (tmp_path / "logs/demo_rollout/demo.log").exists()
    manifest = json.loads((tmp_path / "results/data/training/manifest.json").read_text())
    assert manifest["samples"] == 6
    for variant in ("gnn2d_bed", "gnn2d"):
        run = json.loads((tmp_path / f"results/models/{variant}/run.json").read_text())
        assert len(run["run_id"]) == 32
        metrics = json.loads((tmp_path / f"results/models/{variant}/metrics.json").read_text())
        # the validation split's F1 error is scored every epoch, the default keeps by loss
        assert metrics["selected_by"] == "val_loss"
        assert 0.0 <= metrics["val_f1_error"] <= 1.0
    table1 = (tmp_path / "results/tables/table1.md").read_text()
    assert "0.77" in table1  # the paper's value beside ours
    records = pd.read_parquet(tmp_path / "results/eval/robe-coverage/combo/shard-0.parquet")
    # two readings, one scene
    assert list(records["planner"]) == ["fscore-warm-iterations6", "reference-iterations38"]
    assert records["scene_seed"].nunique() == 1
    assert ((records["f1"] >= 0.0) & (records["f1"] <= 1.0)).all()
    assert (tmp_path / "results/figures/ppo_learning_curves.png").stat().st_size > 10_000
    assert (tmp_path / "results/figures/examples.png").stat().st_size > 10_000
    again = snakemake(tmp_path, "-n")
    assert "Nothing to be done" in again.stdout + again.stderr
    snakemake(tmp_path, "--report", "results/report.html")
    report = (tmp_path / "results/report.html").read_text()
    assert "examples.png" in report
    assert "table1.md" in report

    # A changed model config reruns that model, its evaluations and the tables, nothing else.
    change = tmp_path / "change.yaml"
    change.write_text("models:\n  gnn2d: {mode: 2d, features: relative, hidden: 32}\n")
    proc = snakemake(tmp_path, "-n", "--configfile", str(CI_CONFIG), str(change))
    counts = job_counts(proc.stdout + proc.stderr)
    assert counts == {"train_model": 1, "evaluate": 2, "tables": 1, "all": 1, "total": 5}

    # Changed code reruns exactly what runs it: the hashes follow each script's imports. The
    # finished run is read through a copy of the workflow whose code the test edits.
    wf = copy_workflow(tmp_path / "workflow")
    bed, tables = wf / "robe/geometry/bed.py", wf / "robe/evaluation/tables.py"
    original = {p: p.read_text() for p in (bed, tables)}
    assert "Nothing to be done" in planned(snakemake(tmp_path, "-n", root=wf))
    edit(bed)  # the bed reaches the simulator: every simulated step reruns
    counts = job_counts(planned(snakemake(tmp_path, "-n", root=wf)))
    assert counts == {
        "demo_rollout": 1,
        "collect_shard": 8,
        "merge_data": 5,
        "merge_coverage": 1,
        "settle_scenes": 5,
        "train_model": 2,
        "train_coverage": 1,
        "ppo_first_rollout": 1,
        "train_ppo_sim": 10,
        "train_ppo_model": 10,
        "evaluate": 24,
        "tables": 1,
        "examples": 1,
        "learning_curves": 1,
        "calibrate": 1,
        "all": 1,
        "total": 73,
    }
    bed.write_text(original[bed])
    edit(tables)  # only the tables (and their figure) read it
    counts = job_counts(planned(snakemake(tmp_path, "-n", root=wf)))
    assert counts == {"tables": 1, "all": 1, "total": 2}

    # The ranking measurement of a variant on data of its own, on the run's held-out sets.
    rank_a_body_aware_model(tmp_path)


@pytest.mark.slow
def test_killed_collection_job_is_completed_by_a_rerun(tmp_path):
    target = "results/data/training/shard-0.npz"
    cmd = [
        SNAKEMAKE,
        "-s",
        str(ROOT / "Snakefile"),
        "--directory",
        str(tmp_path),
        "--configfile",
        str(CI_CONFIG),
        "--cores",
        "1",
        target,
    ]
    proc = subprocess.Popen(
        cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    log = tmp_path / "logs/collect_shard/training-0.log"
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and "sample 1/" not in (
        log.read_text() if log.exists() else ""
    ):
        time.sleep(0.5)
    os.killpg(proc.pid, signal.SIGKILL)  # the whole job, mid-shard
    proc.wait()
    assert "sample 1/" in log.read_text()
    assert not (tmp_path / target).exists()  # nothing that looks complete

    snakemake(tmp_path, "--unlock")  # a killed Snakemake leaves its lock behind
    snakemake(tmp_path, target, "--rerun-incomplete")
    data = np.load(tmp_path / target, allow_pickle=False)
    meta = json.loads((tmp_path / "results/data/training/shard-0.json").read_text())
    assert len(data["action"]) == meta["samples"] == 3  # nothing lost, nothing duplicated
    per_scene = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["data"][
        "actions_per_scene"
    ]
    assert len(set(data["scene_seed"].tolist())) == -(-3 // per_scene)
    direct = tmp_path / "direct"
    params = CollectParams("training", 0, 3, actions_per_scene=per_scene)
    collect_shard(params, direct / "s.npz", direct / "s.json")
    np.testing.assert_array_equal(np.load(direct / "s.npz")["cloth_final"], data["cloth_final"])


def test_beyond_adds_the_ensemble_and_the_closed_loop_without_rerunning_the_rest(tmp_path):
    """beyond.yaml on top of the CI sizes: the ensemble's four extra members train
    (gnn2d is its first) beside gnn2d_n100 and gnn3d, which the default does not train, one
    job combines them, and two evaluation groups are added."""
    beyond = overlay("beyond.yaml")
    base = job_counts(planned(snakemake(tmp_path, "-n")))
    more = job_counts(
        planned(snakemake(tmp_path, "-n", "--configfile", str(CI_CONFIG), str(beyond)))
    )
    assert more["train_model"] == base["train_model"] + 4 + 2
    assert more["combine_ensemble"] == 1
    # robe_multi-gnn2d where the default evaluates its other variants; its other variants
    # (gnn3d, gnn2d_n100, gnn2d_ens) and the closed loop are two rows more than the
    # default's (gnn2d_bed, gnn2d), and its main row, gnn2d, is the default's coverage's
    variant_dists = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["evaluate"][
        "variant_distributions"
    ]
    assert more["evaluate"] == base["evaluate"] + 2 * len(variant_dists)


def test_beyond_small_plans_the_laptop_size_comparison(tmp_path):
    """beyond_small.yaml on top of beyond.yaml (as its header runs it): 8 + 4 data
    shards, the five ensemble members and their combination, and three RoBE groups of two
    shards per distribution; no baseline, no other model variant."""
    proc = snakemake(
        tmp_path,
        "-n",
        "results/tables/table1.md",
        "results/models/gnn2d_ens/model.pt",
        "--configfile",
        str(overlay("beyond.yaml")),
        str(overlay("beyond_small.yaml")),
    )
    counts = job_counts(planned(proc))
    assert counts["collect_shard"] == 8 + 4
    assert counts["train_model"] == 5
    assert counts["combine_ensemble"] == 1
    assert counts["evaluate"] == 3 * 5 * 2  # robe-gnn2d, robe-gnn2d_ens, robe_multi-gnn2d
    assert not [rule for rule in counts if rule.startswith("train_ppo")]
    assert "results/models/gnn3d/model.pt" not in planned(proc)


def test_the_objective_experiment_plans_no_data_and_no_training(tmp_path):
    """objective.yaml (as its header runs it): the shipped model is read in, the
    scenes of two shards per distribution settled once, and the ceilings run on the first."""
    proc = snakemake(
        tmp_path,
        "-n",
        "results/tables/readings.md",
        "--configfile",
        str(overlay("objective.yaml")),
    )
    counts = job_counts(planned(proc))
    assert counts["import_model"] == 1
    assert counts["settle_scenes"] == 2 * 2
    assert counts["evaluate"] == 2 * 2 + 2 * 2 + 3 * 2 * 1  # robe, geometric, 3 ceilings
    assert not {"collect_shard", "train_model"} & set(counts)


def test_the_aggregation_experiment_plans_rounds_and_the_equal_budget_control(tmp_path):
    """aggregate.yaml: 30 + 8 random training shards and 2 per held-out distribution;
    two rounds of four collection jobs, each round's dataset and the control's merged; the
    base, two data sizes, two rounds and the control trained; the shipped model read in."""
    proc = snakemake(
        tmp_path,
        "-n",
        "results/ablation/ablation.md",
        "results/tables/readings.md",
        "--configfile",
        str(overlay("aggregate.yaml")),
    )
    out = planned(proc)
    counts = job_counts(out)
    assert counts["collect_shard"] == 30 + 8 + 4 * 2
    assert counts["collect_round"] == 2 * 4
    assert counts["merge_round"] == 3  # gnn2d_r1, gnn2d_r2, gnn2d_random
    assert counts["train_model"] == 6
    assert counts["import_model"] == 1
    assert counts["evaluate"] == 7 * 3 * 2 + 3 * 2 + 3 * 2  # variants, geometric, headroom
    assert "results/data/rounds/gnn2d_r2/shard-3.npz" in out
    assert "results/data/training/shard-37.npz" in out


def test_the_ablation_reads_the_geometric_records_where_the_grid_has_them(tmp_path):
    """The ablation's columns against geometric need the geometric group's records as
    inputs: asked for the ablation table alone, aggregate.yaml plans them."""
    proc = snakemake(
        tmp_path,
        "-n",
        "results/ablation/ablation.md",
        "--configfile",
        str(overlay("aggregate.yaml")),
    )
    assert re.search(r"results/eval/geometric/\w+/shard-\d+\.parquet", planned(proc))


def test_the_ranking_experiment_collects_fresh_combo_shards_and_ranks_every_model(tmp_path):
    """ranking.yaml on the default: ten combo shards after the held-out one, their own
    dataset, four trainings; the ranking's scenes
    and fixed actions once per distribution, each model ranked on each."""
    out = planned_overlay(tmp_path, "results/tables/ranking.md", "ranking.yaml")
    counts = job_counts(out)
    assert counts["collect_shard"] == 10 + 4 + 10
    assert counts["merge_round"] == 1
    assert counts["train_model"] == 4
    assert counts["ranking_scenes"] == counts["ranking_fixed"] == 2
    assert counts["ranking_variant"] == 4 * 2
    assert "results/data/combo/shard-10.npz" in out
    assert "results/data/combo/shard-11.npz" not in out


def test_the_bed_experiment_shares_its_combo_shards_between_its_two_combo_models(tmp_path):
    """bed.yaml on the default: the ten fresh combo shards are collected once for
    the two bed-aware models trained on combo draws (a dataset each), four trainings, each
    model ranked on training and combo."""
    counts = job_counts(planned_overlay(tmp_path, "results/tables/ranking.md", "bed.yaml"))
    assert counts["collect_shard"] == 10 + 4 + 10
    assert counts["merge_round"] == 2
    assert counts["train_model"] == 4
    assert counts["ranking_variant"] == 4 * 2


def test_the_drape_experiment_trains_two_3d_models_beside_the_2d_twins(tmp_path):
    """bed3d.yaml on the default: the 3D bed-aware models train on the main row's
    training data and on the combo model's ten fresh shards (collected once for the 2D and
    the 3D combo model), four trainings, each ranked and planned with on training and combo."""
    out = planned_overlay(tmp_path, "results/tables/differences.md", "bed3d.yaml")
    counts = job_counts(out)
    assert counts["collect_shard"] == 10 + 4 + 10
    assert counts["merge_round"] == 2
    assert counts["train_model"] == 4
    assert counts["evaluate"] == (4 + 1) * 2
    assert "results/models/gnn3d_combo_bed/model.pt" in out
    assert "results/models/gnn2d/model.pt" not in out
    ranked = job_counts(planned_overlay(tmp_path, "results/tables/ranking.md", "bed3d.yaml"))
    assert ranked["ranking_variant"] == 4 * 2


def test_the_budget_experiment_plans_each_model_under_every_budget_in_one_job(tmp_path):
    """budget.yaml on the default: the two bed-aware models train, and each plans
    under its four budgets in one job per distribution, beside geometric."""
    out = planned_overlay(tmp_path, "results/tables/differences.md", "budget.yaml")
    counts = job_counts(out)
    assert counts["train_model"] == 2
    assert counts["evaluate"] == (2 + 1) * 2
    assert "results/eval/robe-gnn2d_combo_bed/combo/shard-0.parquet" in out


def test_the_expected_coverage_experiment_plans_the_shipped_model_on_fresh_scenes(tmp_path):
    """expected.yaml on the default: the shipped model is read in (nothing collected or
    trained), and its three planners share one job per shard beside geometric, on two shards
    of training and combo settled from a scene stream of their own."""
    out = planned_overlay(tmp_path, "results/tables/differences.md", "expected.yaml")
    counts = job_counts(out)
    assert "train_model" not in counts
    assert "collect_shard" not in counts
    assert counts["import_model"] == 1
    assert counts["settle_scenes"] == 2 * 2
    assert counts["evaluate"] == (1 + 1) * 2 * 2
    assert "results/eval/robe-gnn2d_bed_shipped/combo/shard-1.parquet" in out


def test_the_coverage_protocol_trains_three_heads_on_shards_the_trunk_never_saw(tmp_path):
    """protocol.yaml on the default: the shipped model is read in, four training and four
    combo shards beyond the configured ones are collected once for three heads, and the
    five rows plan on two
    shards each of training and combo from scene stream 2, then the protocol's table."""
    out = planned_overlay(tmp_path, "results/tables/protocol.md", "protocol.yaml")
    counts = job_counts(out)
    assert "train_model" not in counts
    assert counts["import_model"] == 1
    assert counts["train_coverage"] == 3
    assert counts["collect_shard"] == 10 + 4 + 1 + 4  # the trunk's data gives the heads' test
    assert counts["evaluate"] == (4 + 1) * 2 * 2
    assert counts["protocol"] == 1
    assert "results/data/training/shard-13.npz" in out
    assert "results/data/training/shard-14.npz" not in out
    assert "results/data/combo/shard-4.npz" in out


def test_the_choice_experiment_joins_trained_models_and_trains_no_pair(tmp_path):
    """choose.yaml on the default: the main model and the combo model train (the
    combo one on its ten fresh shards), three search-and-choose variants join them, and
    each of the five RoBE rows plans on training and combo beside geometric."""
    out = planned_overlay(tmp_path, "results/tables/differences.md", "choose.yaml")
    counts = job_counts(out)
    assert counts["collect_shard"] == 10 + 4 + 10
    assert counts["train_model"] == 2
    assert counts["combine_pair"] == 3
    assert counts["evaluate"] == (5 + 1) * 2
    assert "results/models/gnn2d_bed_chosen/model.pt" in out


def test_the_bed_data_experiment_extends_the_bed_experiments_shards(tmp_path):
    """bed_more.yaml on bed.yaml: the 1,000-sample combo model's 20 combo shards
    include the 500-sample one's 10, and the mixed model's 10 fresh training shards come after
    the default's; five trainings, each model ranked on training and combo."""
    out = planned_overlay(tmp_path, "results/tables/ranking.md", "bed.yaml", "bed_more.yaml")
    counts = job_counts(out)
    assert counts["collect_shard"] == 10 + 4 + 20 + 10
    assert counts["merge_round"] == 3
    assert counts["train_model"] == 5
    assert counts["ranking_variant"] == 5 * 2
    assert "results/data/combo/shard-20.npz" in out
    assert "results/data/combo/shard-21.npz" not in out
    assert "results/data/training/shard-19.npz" in out


def test_the_bed_ensemble_trains_two_more_seeds_of_the_combo_model(tmp_path):
    """bed_ensemble.yaml on bed.yaml: the ensemble's members are the combo
    model and two more seeds of it on the same combo shards, combined once; its planners
    (the members' mean, and mean - 1 x spread) share one evaluation job per distribution."""
    out = planned_overlay(
        tmp_path, "results/tables/differences.md", "bed.yaml", "bed_ensemble.yaml"
    )
    counts = job_counts(out)
    assert counts["collect_shard"] == 10 + 4 + 10
    assert counts["train_model"] == 5
    assert counts["combine_ensemble"] == 1
    assert "results/models/gnn2d_combo_bed_seed2/model.pt" in out
    assert "results/models/gnn2d_combo_bed_seed3/model.pt" not in out
    assert "results/eval/robe-gnn2d_combo_bed_ens/combo/shard-0.parquet" in out


def test_the_scored_loss_experiment_trains_five_combo_models_and_no_default(tmp_path):
    """bed_cover.yaml on bed.yaml: the combo model and its four twins with the
    coverage or the pair loss train on the same ten combo shards; the combo model is the
    main row, so the default gnn2d is neither trained nor planned with."""
    out = planned_overlay(tmp_path, "results/tables/differences.md", "bed.yaml", "bed_cover.yaml")
    counts = job_counts(out)
    assert counts["collect_shard"] == 10 + 4 + 10
    assert counts["train_model"] == 5
    assert "results/models/gnn2d_combo_bed_pair3/model.pt" in out
    assert "results/models/gnn2d/model.pt" not in out
    assert "results/eval/robe-gnn2d_combo_bed/combo/shard-0.parquet" in out


def test_the_near_rule_experiment_collects_its_own_shards_for_two_models(tmp_path):
    """bed_near.yaml on bed.yaml: each near variant collects ten shards of its
    own (half the pulls near the rule's action), the combo one on the scenes of the combo
    model's shards; three trainings, the combo model the main row."""
    out = planned_overlay(tmp_path, "results/tables/differences.md", "bed.yaml", "bed_near.yaml")
    counts = job_counts(out)
    assert counts["collect_shard"] == 10 + 4 + 10
    assert counts["collect_near"] == 10 + 10
    assert counts["train_model"] == 3
    assert "results/data/rounds/gnn2d_combo_bed_near/combo-10.npz" in out
    assert "results/data/rounds/gnn2d_bed_near/training-19.npz" in out
    assert "results/models/gnn2d/model.pt" not in out
    assert "results/eval/robe-gnn2d_combo_bed_near/combo/shard-0.parquet" in out


def rank_a_body_aware_model(tmp_path: Path) -> None:
    """A tiny ranking run in a finished run's folder: a body- and bed-aware model trained on
    fresh combo shards, ranked on one scene; its figures land in the table and in its
    training run, and its file says how its graphs are built."""
    import mlflow

    extra = tmp_path / "rank.yaml"
    extra.write_text(
        yaml.safe_dump(
            {
                "models": {
                    "gnn2d_body": {
                        "mode": "2d",
                        "features": "relative",
                        "body": True,
                        "bed": True,
                        "shards_of": {"combo": 2},
                        "near_rule": 0.5,
                    }
                },
                "plan": {"iterations": 2},
                "ranking": {
                    "variants": ["gnn2d_body"],
                    "distributions": ["combo"],
                    "scenes": 1,
                    "radii": [0.1],
                    "directions": 1,
                    "random": 1,
                    "candidates": 2,
                },
            }
        )
    )
    snakemake(tmp_path, "results/tables/ranking.md", "--configfile", str(CI_CONFIG), str(extra))
    table = pd.read_csv(tmp_path / "results/tables/ranking.csv")
    assert table[["variant", "distribution", "scenes", "actions"]].values.tolist() == [
        ["gnn2d_body", "combo", 1, 5.0]
    ]
    manifest = json.loads((tmp_path / "results/data/rounds/gnn2d_body/manifest.json").read_text())
    # Its own shards, half the pulls near the rule's action, on the random shards' scenes.
    assert [s["file"] for s in manifest["shards"]] == ["combo-1.npz", "combo-2.npz"]
    near = json.loads((tmp_path / "results/data/rounds/gnn2d_body/combo-1.json").read_text())
    assert near["params"]["near_rule"] == 0.5
    assert near["params"]["near_sigma"] == 0.2
    run_id = json.loads((tmp_path / "results/models/gnn2d_body/run.json").read_text())["run_id"]
    mlflow.set_tracking_uri(f"sqlite:///{tmp_path}/results/mlflow/mlflow.db")
    metrics = mlflow.get_run(run_id).data.metrics
    assert "ranking.combo.regret" in metrics
    from robe.model.files import graph_settings
    from robe.model.loading import load_model

    model = load_model(tmp_path / "results/models/gnn2d_body/model.pt")
    assert graph_settings(model).body
    assert graph_settings(model).bed
    assert model.config.node_in == 4 + 3 + 4
