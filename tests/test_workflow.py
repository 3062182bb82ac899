"""The Snakemake workflow: config validation, dry run, lint, and a small end-to-end run."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CI_CONFIG = ROOT / "tests" / "config" / "ci.yaml"
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))


def snakemake(workdir: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    cmd = [
        SNAKEMAKE,
        "-s",
        str(ROOT / "Snakefile"),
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
    assert counts["collect_shard"] == 6
    assert counts["merge_data"] == 5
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


@pytest.mark.slow
def test_end_to_end_then_nothing_to_do(tmp_path):
    snakemake(tmp_path)
    assert (tmp_path / "results/demo/rollout.npz").stat().st_size > 0
    assert (tmp_path / "results/demo/rollout.png").stat().st_size > 0
    assert (tmp_path / "logs/demo_rollout/demo.log").exists()
    manifest = json.loads((tmp_path / "results/data/training/manifest.json").read_text())
    assert manifest["samples"] == 6
    again = snakemake(tmp_path, "-n")
    assert "Nothing to be done" in again.stdout + again.stderr
