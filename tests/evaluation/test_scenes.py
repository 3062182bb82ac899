"""Settled scenes as files: settled once per shard, restored exactly by every method."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from helpers import TRAINED

from robe.evaluation.examples import figure_examples
from robe.evaluation.records import load_records
from robe.evaluation.rollouts import EvalParams, MethodSpec, evaluate_shard, write_records
from robe.evaluation.scenes import (
    ScenesError,
    load_settled,
    rollout_plan,
    settle_shard,
    settled_cloth,
)
from robe.files import sha256, write_json, write_npz
from robe.sim.settings import DEFAULT

ROOT = Path(__file__).resolve().parents[2]


def fake_scenes(tmp_path: Path, n: int = 3, **meta) -> Path:
    """A settled-scenes file with made-up vertices (the format only, no simulation)."""
    out = tmp_path / "shard-0.npz"
    seeds = [s for s, _ in rollout_plan(0, "combo", 0, n)]
    cloth = np.zeros((n, DEFAULT.vertices, 3))
    write_npz(out, scene_seed=np.array(seeds, dtype=np.int64), cloth=cloth)
    info = {
        "distribution": "combo",
        "shard": 0,
        "rollouts": n,
        "base_seed": 0,
        "settings": DEFAULT.as_dict(),
        "scene_seeds": seeds,
        "sha256": sha256(out),
    }
    write_json(out.with_suffix(".json"), {**info, **meta})
    return out


def test_load_settled_checks_the_file_against_the_rollouts_asked_for(tmp_path):
    path = fake_scenes(tmp_path, 3)
    seeds, cloth = load_settled(path, "combo", 0, 0, 2)
    assert seeds.tolist() == [s for s, _ in rollout_plan(0, "combo", 0, 2)]
    assert cloth.shape == (2, DEFAULT.vertices, 3)
    with pytest.raises(ScenesError, match="not 4 of"):
        load_settled(path, "combo", 0, 0, 4)  # fewer scenes than rollouts
    with pytest.raises(
        ScenesError,
        match=r"\('combo', 0, 0, 'evaluation'\), not 1 of \('pose', 0, 0, 'evaluation'\)",
    ):
        load_settled(path, "pose", 0, 0, 1)
    with pytest.raises(ScenesError, match="'ranking'"):  # another stream's scenes
        load_settled(path, "combo", 0, 0, 1, stream="ranking")
    with pytest.raises(ScenesError, match="other simulator settings"):
        load_settled(path, "combo", 0, 0, 1, {"cloth_mass": 0.3})
    with pytest.raises(ScenesError, match="is scene"):
        settled_cloth(path, 1, 12345)


def test_a_damaged_or_missing_scenes_file_is_named(tmp_path):
    path = fake_scenes(tmp_path)
    path.write_bytes(path.read_bytes()[:-10])
    with pytest.raises(ScenesError, match="checksum"):
        load_settled(path, "combo", 0, 0, 1)
    with pytest.raises(ScenesError, match="not a readable settled-scenes file"):
        load_settled(tmp_path / "nope.npz", "combo", 0, 0, 1)


_RESTORE_AND_ACT = """
import sys, numpy as np
from robe.evaluation.scenes import load_settled
from robe.sim.distributions import make_scene
seeds, cloth = load_settled(sys.argv[1], "combo", 0, 0, 1)
with make_scene("combo", int(seeds[0]), cloth=cloth[0]) as scene:
    out = scene.apply(np.array([0.2, 0.3, 0.05, -0.2]), fork=False)
np.save(sys.argv[2], out.cloth)
"""


@pytest.mark.slow
def test_a_restored_scene_acts_bit_identically_in_two_processes(tmp_path):
    scenes = tmp_path / "shard-0.npz"
    meta = settle_shard("combo", 0, 1, scenes, scenes.with_suffix(".json"))
    assert meta["scene_seeds"] == [rollout_plan(0, "combo", 0, 1)[0][0]]
    finals = []
    for k in range(2):
        out = tmp_path / f"final-{k}.npy"
        subprocess.run(
            [sys.executable, "-c", _RESTORE_AND_ACT, str(scenes), str(out)],
            check=True,
            cwd=ROOT,
            capture_output=True,
        )
        finals.append(np.load(out))
    assert np.array_equal(finals[0], finals[1])  # bit for bit
    assert np.abs(finals[0] - np.load(scenes)["cloth"][0]).max() > 0.05  # the action moved it


@pytest.mark.slow
def test_groups_restoring_one_scenes_file_pair_row_for_row_and_replay_exactly(tmp_path):
    """Two evaluation jobs (separate groups, run apart) on one settled-scenes file see the
    same scenes in the same order, and the same method run twice gives the same records; the
    example grid replays a record from the file and gets its F1 exactly."""
    scenes = tmp_path / "scenes" / "shard-0.npz"
    settle_shard("combo", 0, 1, scenes, scenes.with_suffix(".json"))
    geo = EvalParams("geometric", (MethodSpec("geometric"),), "combo", 0, 1)
    robe = EvalParams(
        "robe-gnn2d",
        (MethodSpec("robe", "gnn2d", "reference"),),
        "combo",
        0,
        1,
        plan={"iterations": 1},
    )
    first = evaluate_shard(geo, scenes=str(scenes))
    again = evaluate_shard(geo, scenes=str(scenes))
    planned = evaluate_shard(robe, model_path=str(TRAINED), scenes=str(scenes))
    key = ("rollout", "scene_seed", "target")
    assert [[r[k] for k in key] for r in first] == [[r[k] for k in key] for r in planned]
    same = ("f1", "action_gx", "action_ry", "tp", "fp")
    assert [[r[k] for k in same] for r in first] == [[r[k] for k in same] for r in again]
    assert json.loads(scenes.with_suffix(".json").read_text())["scene_seeds"] == [
        r["scene_seed"] for r in first
    ]
    df = load_records([write_records(first, tmp_path / "geometric.parquet")])
    grid = figure_examples(
        df,
        "gnn2d",
        tmp_path / "examples.png",
        columns=1,
        main_planner="fscore-warm",
        scenes={0: str(scenes)},
    )
    (panel,) = grid[0]
    assert panel.f1 == first[0]["f1"]  # exactly: the scene restored, the action replayed
