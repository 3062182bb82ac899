"""A package that installs: ``pyproject.toml`` declares what ``robe`` needs, in ranges that
``environment.txt``'s pins (what ``make env`` installs) satisfy, and ``pip install .`` in a
fresh virtual environment gives a ``robe plan`` that plans with the shipped model.

The slow test installs a copy of the repository (not editable) into a new venv with this
machine's own pip settings (its index and wheel folders), then plans from outside the
checkout, so that nothing is imported from the source tree. About two minutes here.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import sys
import tomllib
from importlib import metadata
from pathlib import Path

import pytest
from packaging.requirements import Requirement

ROOT = Path(__file__).resolve().parents[1]
#: The packages whose versions decide a plan's numbers.
NUMERIC = ("torch", "numpy", "scipy", "cma", "torch-geometric")


def declared() -> dict[str, list[Requirement]]:
    """The project's requirements: "dependencies", then each optional group."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    groups = {"dependencies": project["dependencies"], **project["optional-dependencies"]}
    return {name: [Requirement(r) for r in reqs] for name, reqs in groups.items()}


def pins() -> dict[str, str]:
    """environment.txt's ``name==version`` lines, by normalised name."""
    out = {}
    for line in (ROOT / "environment.txt").read_text().splitlines():
        line = line.split("#")[0].strip()
        if line:
            name, version = line.split("==")
            out[name.strip().lower().replace("_", "-")] = version.strip()
    return out


def test_every_pin_is_declared_and_satisfies_its_range():
    pinned = pins()
    seen = set()
    for group, requirements in declared().items():
        for req in requirements:
            name = req.name.lower().replace("_", "-")
            assert name in pinned, f"{group}: {req} has no pin in environment.txt"
            assert req.specifier.contains(pinned[name], prereleases=True), (
                f"{group}: environment.txt's {name}=={pinned[name]} is outside {req.specifier}"
            )
            seen.add(name)
    assert set(pinned) == seen, f"pinned but not declared: {sorted(set(pinned) - seen)}"


def test_torch_stays_on_the_pinned_minor_release():
    """A fresh venv takes the newest torch the range allows; a later minor release on the
    index is a CUDA build of several GB, where the pinned one resolves to the CPU build."""
    (torch,) = [r for r in declared()["dependencies"] if r.name == "torch"]
    major, minor = pins()["torch"].split(".")[:2]
    assert torch.specifier.contains(pins()["torch"])
    assert not torch.specifier.contains(f"{major}.{int(minor) + 1}.0")


def _copy_of_the_repository(dest: Path) -> Path:
    """The files a fresh clone has (no venv, results, caches or git metadata)."""
    skip = shutil.ignore_patterns(
        ".git", ".venv", "results", "logs", "benchmarks", ".snakemake", "__pycache__", "build",
        "*.egg-info", ".pytest_cache", ".ruff_cache",
    )  # fmt: skip
    return Path(shutil.copytree(ROOT, dest, ignore=skip))


@pytest.mark.slow
def test_pip_install_in_a_fresh_venv_gives_a_robe_plan_that_works(tmp_path):
    repo = _copy_of_the_repository(tmp_path / "repo")
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    pip = [str(venv / "bin" / "python"), "-m", "pip", "install", "--quiet", str(repo)]
    done = subprocess.run(pip, env=env, capture_output=True, text=True, timeout=1200)
    assert done.returncode == 0, done.stderr[-3000:]

    example = repo / "examples"
    command = [
        str(venv / "bin" / "robe"), "plan", "--cloud", str(example / "cloud.npy"),
        "--pose", str(example / "person.json"), "--target", "right_arm",
    ]  # fmt: skip
    # From outside the checkout: the package and its shipped model come from the venv.
    out = subprocess.run(
        command, env=env, cwd=tmp_path, capture_output=True, text=True, timeout=600
    )
    assert out.returncode == 0, out.stderr[-3000:]
    result = json.loads(out.stdout.strip().splitlines()[-1])
    assert (result["method"], result["target"]) == ("robe", "right_arm")
    assert len(result["action"]) == 4
    assert all(math.isfinite(a) for a in result["action"])
    assert 0.0 <= result["predicted_f1"] <= 1.0
    assert result["evaluations"] > 0
    shipped = Path(result["model"])
    assert shipped.is_file()
    assert (venv in shipped.parents, shipped.parent.name) == (True, "shipped")

    # With this environment's numeric packages the plan is this environment's, to the digit.
    report = "import sys, importlib.metadata as m; print(*map(m.version, sys.argv[1:]))"
    versions = subprocess.run(
        [str(venv / "bin" / "python"), "-c", report, *NUMERIC],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    if versions == [metadata.version(p) for p in NUMERIC]:
        here = subprocess.run(
            [sys.executable, "-m", "robe", *command[1:]],
            cwd=ROOT,
            capture_output=True,
            text=True,
            check=True,
            timeout=600,
        )
        mine = json.loads(here.stdout.strip().splitlines()[-1])
        assert (result["action"], result["predicted_f1"]) == (mine["action"], mine["predicted_f1"])
