"""Code hashes follow what a rule's script really imports."""

from __future__ import annotations

import shutil
from pathlib import Path

from robe.workflow.codehash import code_hash, module_closure

ROOT = Path(__file__).resolve().parents[2]
SCRIPTS = ROOT / "rules" / "scripts"


def rel(paths: list[Path]) -> set[str]:
    return {str(p.relative_to(ROOT)) for p in paths}


def test_collection_covers_the_simulator_and_the_bed() -> None:
    files = rel(module_closure(SCRIPTS / "collect_shard.py", ROOT))
    for need in (
        "robe/__init__.py",
        "robe/data/collect.py",
        "robe/sim/scene.py",
        "robe/sim/human.py",
        "robe/geometry/bed.py",
        "robe/geometry/blanket.py",
        "robe/geometry/pose.py",
        "robe/files.py",
        "rules/scripts/collect_shard.py",
    ):
        assert need in files, need
    # Scoring and tables are not the collection's business.
    assert "robe/geometry/objective.py" not in files
    assert "robe/evaluation/tables.py" not in files
    # The rule the near pulls are drawn around is the near shards' business only.
    assert "robe/baselines/geometric.py" not in files
    assert "robe/baselines/geometric.py" in rel(module_closure(SCRIPTS / "collect_near.py", ROOT))


def test_names_a_package_exports_lazily_are_in_the_closure(tmp_path) -> None:
    script = tmp_path / "s.py"
    script.write_text("from robe.sim import make_scene\n")  # robe/sim/__init__.py: by name
    files = rel([p for p in module_closure(script, ROOT) if p != script.resolve()])
    assert "robe/sim/distributions.py" in files
    assert "robe/sim/scene.py" in files


def test_tables_do_not_depend_on_the_model_or_the_planner() -> None:
    files = rel(module_closure(SCRIPTS / "tables.py", ROOT))
    assert "robe/evaluation/tables.py" in files
    # Of the planner the tables read only its names' grammar, for their labels.
    grammar = {"robe/planning/__init__.py", "robe/planning/spec.py"}
    assert grammar <= files
    assert not any(f.startswith(("robe/model/", "robe/planning/")) for f in files - grammar)


def test_every_script_hash_changes_only_with_its_closure(tmp_path) -> None:
    copy = tmp_path / "repo"
    shutil.copytree(ROOT / "robe", copy / "robe", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(SCRIPTS, copy / "rules" / "scripts")
    scripts = sorted((copy / "rules" / "scripts").glob("*.py"))
    before = {s.name: code_hash(s, copy) for s in scripts}
    with (copy / "robe" / "geometry" / "bed.py").open("a") as f:
        f.write("\n# an edit\n")
    after = {s.name: code_hash(s, copy) for s in scripts}
    changed = {name for name in before if before[name] != after[name]}
    assert {"collect_shard.py", "demo_rollout.py", "evaluate.py", "train_ppo.py"} <= changed
    assert "mlflow_setup.py" not in changed
