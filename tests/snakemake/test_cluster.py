"""The workflow on a real Slurm cluster through ``profiles/slurm``.

The run needs a cluster: the one-node one of ``scripts/slurm-up.sh`` (partition ``local``,
account ``robe``; other names through ROBE_SLURM_PARTITION and ROBE_SLURM_ACCOUNT). Run it
with ``pytest -m cluster tests/snakemake/test_cluster.py``: asked for by its mark like that, a
missing or broken Slurm fails it, saying why. Selected some other way (``-m slow``, ``-m ""``) it is
skipped instead, saying why; by default (``-m "not cluster"`` in pyproject's addopts) it is
not selected at all. docs/cluster.md has the numbers.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import time

import pandas as pd
import pytest
import yaml
from helpers import CI_CONFIG, ROOT, workflow_cmd

from robe.data.collect import CollectParams, collect_shard
from robe.evaluation.records import DISTRIBUTION_NAMES
from robe.files import sha256
from robe.workflow import grid
from robe.workflow.config import effective_config

PROFILE = ROOT / "profiles" / "slurm"
SCHEMA = ROOT / "config" / "schema.yaml"
PARTITION = os.environ.get("ROBE_SLURM_PARTITION", "local")
ACCOUNT = os.environ.get("ROBE_SLURM_ACCOUNT", "robe")
#: Shards collected again in the test, outside Slurm, to compare bytes with the cluster's.
DIRECT_SHARDS = (("training", 1), ("combo", 0))
#: The marks of the Slurm test.
CLUSTER_MARKS = frozenset({"cluster", "slow"})


def profile() -> dict:
    return yaml.safe_load((PROFILE / "config.yaml").read_text())


def workflow_rules() -> dict[str, str]:
    """Every rule of rules/*.smk -> its body (up to the next rule)."""
    rules = {}
    for smk in sorted((ROOT / "rules").glob("*.smk")):
        parts = re.split(r"^rule (\w+):$", smk.read_text(), flags=re.M)
        rules.update(zip(parts[1::2], parts[2::2], strict=True))
    return rules


def test_profile_names_every_submitted_rule_and_only_rules():
    """Stale names in set-resources are silently ignored by Snakemake: check them here."""
    rules = workflow_rules()
    submitted = {name for name, body in rules.items() if "localrule: True" not in body}
    config = profile()
    assert set(config["set-resources"]) == submitted
    assert set(config.get("set-threads", {})) <= submitted
    for name, resources in config["set-resources"].items():
        assert {"runtime", "mem_mb"} <= set(resources), name
        # The plugin refuses --gres/--gpus in slurm_extra (it sets them from gpu=...).
        assert not re.search(r"--(gres|gpus)", str(resources.get("slurm_extra", ""))), name


def _run(*cmd: str, timeout: float = 30) -> subprocess.CompletedProcess:
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, check=False)


def slurm_node() -> dict[str, int] | str:
    """The partition's node (CPUs, MB of memory), or what is missing, in words."""
    if shutil.which("sinfo") is None:
        return "no Slurm here (sinfo not found): start one with scripts/slurm-up.sh"
    try:
        ping = _run("scontrol", "ping")
        if ping.returncode != 0 or "UP" not in ping.stdout:
            said = (ping.stdout + ping.stderr).strip().partition("\n")[0]
            return f"slurmctld does not answer (scripts/slurm-up.sh): {said}"
        info = _run("sinfo", "-h", "-p", PARTITION, "-o", "%a %c %m %T")
        sacct = _run("sacct", "-X", "-n", "--starttime", "now-1hours")
    except subprocess.TimeoutExpired as err:
        return f"Slurm does not answer within 30 s: {err.cmd}"
    fields = info.stdout.split()
    if info.returncode != 0 or len(fields) < 4:
        return f"no partition {PARTITION!r}: {info.stdout}{info.stderr}"
    avail, cpus, memory, state = fields[:4]
    if avail != "up" or not state.startswith(("idle", "mixed", "alloc", "compl")):
        return f"partition {PARTITION!r} is {avail}, its node {state}"
    if sacct.returncode != 0:
        return f"sacct fails (accounting off?), the executor plugin needs it: {sacct.stderr}"
    return {"cpus": int(cpus.rstrip("+")), "mem_mb": int(memory.rstrip("+"))}


def cluster_requested(markexpr: str, marks: frozenset[str] = CLUSTER_MARKS) -> bool:
    """Whether ``-m markexpr`` asks for the tests marked ``cluster`` by that mark: it selects
    a test with ``marks`` and would not select the same test without ``cluster``. True for
    ``-m cluster`` and ``-m "cluster and slow"``; False for the default ``not cluster``, for
    ``-m slow`` or ``-m "slow or cluster"`` (which pick the test for another mark) and for
    no expression."""
    if not markexpr.strip():
        return False
    # pytest's own parser of -m expressions: a private module, but the same since pytest 6
    # (pinned in environment.txt; test_cluster_requested checks it). Our marks take no
    # arguments, so a mark(...) call matches nothing.
    from _pytest.mark.expression import Expression

    expression = Expression.compile(markexpr)

    def selects(have: frozenset[str]) -> bool:
        return expression.evaluate(lambda name, /, **kwargs: not kwargs and name in have)

    return selects(marks) and not selects(marks - {"cluster"})


def missing_slurm(reason: str, requested: bool) -> None:
    """Fail (the cluster test was asked for) or skip, saying why."""
    if requested:
        pytest.fail(f"pytest -m cluster needs a working Slurm, and {reason}", pytrace=False)
    pytest.skip(reason)


@pytest.fixture(scope="module")
def node(request) -> dict[str, int]:
    """The partition's node (CPUs, MB of memory); without one a failure if the cluster tests
    were asked for (``-m cluster``), else a skip, saying what is missing."""
    found = slurm_node()
    if isinstance(found, str):
        missing_slurm(found, cluster_requested(request.config.getoption("markexpr")))
    return found


@pytest.mark.parametrize(
    ("markexpr", "requested"),
    [
        ("cluster", True),
        ("cluster and slow", True),
        ("(cluster)", True),
        ("not cluster", False),  # pyproject's default
        ("slow", False),
        ("slow or cluster", False),
        ("not slow", False),
        ("", False),
    ],
)
def test_cluster_requested(markexpr, requested):
    assert cluster_requested(markexpr) is requested


def test_missing_slurm_fails_when_asked_for_and_skips_otherwise(monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    reason = slurm_node()
    assert reason == "no Slurm here (sinfo not found): start one with scripts/slurm-up.sh"
    with pytest.raises(pytest.fail.Exception, match=r"-m cluster needs a working Slurm.*sinfo"):
        missing_slurm(reason, requested=True)
    with pytest.raises(pytest.skip.Exception, match="sinfo not found"):
        missing_slurm(reason, requested=False)


def test_pytest_m_cluster_without_slurm_fails(pytester, monkeypatch):
    """A pytest run of a test that uses ``node`` on a PATH without Slurm: ``-m cluster``
    fails it (an error in its setup, exit status 1) with the reason; selected otherwise, it
    is skipped; by default deselected."""
    monkeypatch.setenv("PATH", str(pytester.mkdir("empty-bin")))
    pytester.makeini("[pytest]\nmarkers =\n    cluster: Slurm\n    slow: slow\n")
    pytester.makepyfile(
        """
        import pytest
        from test_cluster import node  # the fixture

        @pytest.mark.cluster
        @pytest.mark.slow
        def test_on_slurm(node):
            pass
        """
    )
    asked = pytester.runpytest("-p", "no:cacheprovider", "-m", "cluster")
    asked.assert_outcomes(errors=1)  # the fixture fails: an error in the test's setup
    assert asked.ret == pytest.ExitCode.TESTS_FAILED
    asked.stdout.fnmatch_lines(["*pytest -m cluster needs a working Slurm*sinfo not found*"])
    pytester.runpytest("-p", "no:cacheprovider", "-m", "slow").assert_outcomes(skipped=1)
    default = pytester.runpytest("-p", "no:cacheprovider", "-m", "not cluster")
    default.assert_outcomes(deselected=1)


def one_node_overrides(node: dict[str, int]) -> list[str]:
    """The profile's resources, with only what one small node needs changed, as command-line
    options (each replaces the profile's whole key): our partition and account, memory capped
    so that every CPU can hold a job, no GPU (train_model declares gpu=1), threads capped to
    the node's CPUs, and no retry (a failure should show at once)."""
    config = profile()
    cap = node["mem_mb"] // node["cpus"]

    def fit(resources: dict) -> dict:
        return {**resources, "mem_mb": min(int(resources["mem_mb"]), cap)}

    default = {**fit(config["default-resources"]), "slurm_partition": PARTITION}
    default["slurm_account"] = ACCOUNT
    per_rule = {rule: fit(resources) for rule, resources in config["set-resources"].items()}
    per_rule["train_model"]["gpu"] = 0
    threads = {rule: min(int(n), node["cpus"]) for rule, n in config["set-threads"].items()}
    return [
        "--default-resources",
        *(f"{k}={v}" for k, v in default.items()),
        "--set-resources",
        *(f"{rule}:{k}={v}" for rule, res in per_rule.items() for k, v in res.items()),
        "--set-threads",
        *(f"{rule}={n}" for rule, n in threads.items()),
        "--retries",
        "0",
    ]


@pytest.mark.cluster
@pytest.mark.slow
def test_ci_workflow_on_slurm_matches_a_local_run(node, tmp_path):
    """The CI configuration to the tables, every job but mlflow_setup through sbatch; its
    shards are byte-identical to the same shards collected here, outside Slurm."""
    work = tmp_path / "run"
    work.mkdir()
    cmd = workflow_cmd(
        work,
        "--profile",
        str(PROFILE),
        # Else Snakemake takes profiles/default as the workflow profile, over this one.
        "--workflow-profile",
        "none",
        *one_node_overrides(node),
        # Slurm's logs beside the run; first status check after 5 s, not the plugin's 40 s.
        "--slurm-logdir",
        str(work / "slurm_logs"),
        "--slurm-init-seconds-before-status-checks",
        "5",
        "results/tables/table1.md",
        "results/tables/table2.md",
    )
    t0 = time.monotonic()
    proc = subprocess.run(cmd, cwd=work, capture_output=True, text=True, timeout=5400, check=False)
    elapsed = time.monotonic() - t0
    text = proc.stdout + proc.stderr
    (tmp_path / "snakemake.log").write_text(text)
    assert proc.returncode == 0, f"{' '.join(cmd)} failed after {elapsed:.0f} s:\n{text[-6000:]}"
    print(f"\nthe CI workflow to the tables on Slurm: {elapsed:.0f} s")
    assert "workflow specific profile" not in text  # profiles/slurm alone, as documented

    # Every job but the localrule went through Slurm, and sacct saw each one complete.
    run_id = re.search(r"SLURM run ID: (\S+)", text)[1]
    submitted = re.findall(r"has been submitted with SLURM jobid (\d+)", text)
    finished = re.findall(r"Finished jobid: \d+ \(Rule: (\w+)\)", text)
    assert len(submitted) == len(finished) - 1  # mlflow_setup ran here
    assert finished.count("mlflow_setup") == 1
    states = _run(
        "sacct", "-X", "-n", "-P", "--starttime", "now-2days", "--name", run_id, "-o", "JobID,State"
    ).stdout
    assert dict(line.split("|") for line in states.split()) == dict.fromkeys(submitted, "COMPLETED")

    # The shards: the sidecar's SHA-256 is the file's, and the same as a direct collection's.
    direct = tmp_path / "direct"
    config = effective_config([ROOT / "config" / "config.yaml", CI_CONFIG], SCHEMA)
    per_scene = config["data"]["actions_per_scene"]
    for distribution, shard in DIRECT_SHARDS:
        npz = work / f"results/data/{distribution}/shard-{shard}.npz"
        meta = json.loads(npz.with_suffix(".json").read_text())
        assert meta["samples"] == 3
        assert sha256(npz) == meta["sha256"]
        out = direct / f"{distribution}-{shard}.npz"
        params = CollectParams(distribution, shard, 3, actions_per_scene=per_scene)
        collect_shard(params, out, out.with_suffix(".json"))
        assert sha256(out) == sha256(npz), (distribution, shard)

    # The tables: one row per distribution in Table I, Table II down to its overall row.
    tables = work / "results/tables"
    table1 = (tables / "table1.md").read_text()
    for name in DISTRIBUTION_NAMES.values():
        assert re.search(rf"^\| {re.escape(name)} +\|", table1, re.M), name
    long = pd.read_csv(tables / "table1.csv")
    assert set(long["distribution"]) == set(DISTRIBUTION_NAMES)
    assert "| Overall " in (tables / "table2.md").read_text()
    records = sorted(str(p.relative_to(work)) for p in work.glob("results/eval/*/*/*.parquet"))
    assert records == sorted(grid.evaluation_outputs(config))
