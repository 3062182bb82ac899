"""The evaluation's scenes: which scene and target each rollout has, and the settled scenes
themselves as files, settled once per (distribution, shard) and restored by every method.

Rollout k of a shard has scene seed ``rollout_plan(...)[k]`` and target ``TARGETS[k % 10]``
in every method, distribution and shard, so the grid is paired. Settling a scene costs most
of a rollout's simulation besides the action itself, and each evaluation group (each model,
the geometric rule, each PPO set) used to settle its own copy. Instead, ``settle_shard``
settles every scene of a shard once and writes the blanket's vertices (``SCENE_KEYS``, with a
checksummed JSON sidecar, like a data shard); every group then rebuilds each scene with the
blanket at those vertices, at rest (``robe.sim.scene.Scene._restore``). A restored world is a
function of the file alone, so every method starts from the same state by construction,
whichever job ran first and on whichever machine.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path

import numpy as np

from robe import __version__
from robe.files import sha256, write_json, write_npz
from robe.geometry.body import TARGETS
from robe.sim.distributions import DISTRIBUTIONS, make_scene
from robe.sim.scene import ClothExplodedError
from robe.sim.settings import DEFAULT

log = logging.getLogger(__name__)

#: Scenes tried for one rollout before the shard gives up (a settle explodes rarely).
MAX_SCENE_ATTEMPTS = 10
#: Arrays of a settled-scenes file; the first axis is the rollout.
SCENE_KEYS = ("scene_seed", "cloth")


class ScenesError(ValueError):
    """A settled-scenes file that is missing, damaged or made for other rollouts."""


#: Streams of settled scenes, each its own seeds: the evaluation's, and the ranking
#: measurement's (``robe.evaluation.ranking``), so the scenes a model is chosen on are never
#: the scenes it is evaluated on. Data collection's seeds are a third stream.
STREAMS = {"evaluation": 100, "ranking": 200}


def rollout_plan(
    base_seed: int, distribution: str, shard: int, n: int, stream: str = "evaluation"
) -> list[tuple[int, str]]:
    """(scene seed, target) of each rollout of a shard: the same for every method. Rollout k
    has target ``TARGETS[k % 10]`` in every shard and distribution; scene seeds are drawn
    rollout by rollout, so more rollouts per shard extend the list unchanged."""
    rng = np.random.default_rng(_seed_sequence(base_seed, distribution, shard, stream=stream))
    return [(int(rng.integers(0, 2**31 - 1)), TARGETS[k % len(TARGETS)]) for k in range(n)]


def _seed_sequence(
    base_seed: int, distribution: str, shard: int, *more: int, stream: str = "evaluation"
):
    # An offset + index keeps each stream's seeds apart from data collection's SeedSequences.
    return np.random.SeedSequence(
        [base_seed, STREAMS[stream] + DISTRIBUTIONS.index(distribution), shard, *more]
    )


def settled_scene(
    distribution: str,
    seed: int,
    base_seed: int,
    shard: int,
    rollout: int,
    sim: dict | None = None,
    stream: str = "evaluation",
):
    """(scene, seed used): scene ``seed``, or when its cloth explodes while settling, the
    first of the rollout's replacement seeds that settles (the same for every method)."""
    replacements = np.random.default_rng(
        _seed_sequence(base_seed, distribution, shard, rollout, stream=stream)
    )
    for _ in range(MAX_SCENE_ATTEMPTS):
        try:
            return make_scene(distribution, seed, sim), seed
        except ClothExplodedError as err:
            log.warning("scene %d exploded while settling (%s); replaced", seed, err)
            seed = int(replacements.integers(0, 2**31 - 1))
    raise RuntimeError(f"{MAX_SCENE_ATTEMPTS} scenes in a row exploded while settling")


def settle_shard(
    distribution: str,
    shard: int,
    rollouts: int,
    out: str | Path,
    sidecar: str | Path,
    base_seed: int = 0,
    sim: dict | None = None,
    stream: str = "evaluation",
) -> dict:
    """Settle every scene of a shard of ``stream`` once; write their vertices and the
    sidecar."""
    t0 = time.perf_counter()
    seeds, cloths, replaced = [], [], 0
    plan = rollout_plan(base_seed, distribution, shard, rollouts, stream)
    for k, (seed, target) in enumerate(plan):
        scene, used = settled_scene(distribution, seed, base_seed, shard, k, sim, stream)
        with scene:
            seeds.append(used)
            cloths.append(scene.cloth)
        replaced += used != seed
        elapsed = time.perf_counter() - t0
        log.info(
            "scene %d/%d (%s, seed %d) settled; %.0f s elapsed, ~%.0f s left",
            k + 1,
            rollouts,
            target,
            used,
            elapsed,
            elapsed / (k + 1) * (rollouts - k - 1),
        )
    write_npz(out, scene_seed=np.asarray(seeds, dtype=np.int64), cloth=np.stack(cloths))
    meta = {
        "distribution": distribution,
        "shard": shard,
        "rollouts": rollouts,
        "base_seed": base_seed,
        "stream": stream,
        "settings": DEFAULT.with_overrides(sim or {}).as_dict(),
        "scene_seeds": seeds,
        "replaced": replaced,
        "seconds": round(time.perf_counter() - t0, 2),
        "sha256": sha256(out),
        "robe_version": __version__,
    }
    write_json(sidecar, meta)
    return meta


def load_settled(
    path: str | Path,
    distribution: str,
    shard: int,
    base_seed: int,
    rollouts: int,
    sim: dict | None = None,
    stream: str = "evaluation",
):
    """(scene seeds (R,), vertices (R, N, 3)) of a ``settle_shard`` file, checked against its
    sidecar's checksum and against the rollouts asked for (at least ``rollouts`` scenes of
    this distribution, shard, base seed and stream, settled with these simulator settings);
    ``ScenesError`` naming the file otherwise."""
    import json

    path = Path(path)
    sidecar = path.with_suffix(".json")
    try:
        meta = json.loads(sidecar.read_text())
        if sha256(path) != meta["sha256"]:
            raise ScenesError(f"{path} does not match the checksum in {sidecar}: rebuild it")
        with path.open("rb") as f, np.load(f, allow_pickle=False) as data:
            seeds, cloth = (data[k] for k in SCENE_KEYS)
    except ScenesError:
        raise
    except Exception as err:  # missing, truncated or foreign files alike
        raise ScenesError(f"{path} is not a readable settled-scenes file: {err}") from err
    want = (distribution, shard, base_seed, stream)
    have = tuple(meta.get(k) for k in ("distribution", "shard", "base_seed"))
    have += (meta.get("stream", "evaluation"),)  # files from before streams: evaluation's
    if have != want or len(seeds) < rollouts or cloth.shape[:1] != seeds.shape:
        raise ScenesError(
            f"{path} holds {len(seeds)} scenes of (distribution, shard, seed, stream) {have}, "
            f"not {rollouts} of {want}"
        )
    if meta.get("settings") != DEFAULT.with_overrides(sim or {}).as_dict():
        raise ScenesError(f"{path} was settled with other simulator settings: rebuild it")
    return seeds[:rollouts], cloth[:rollouts]


def settled_cloth(path: str | Path, rollout: int, scene_seed: int) -> np.ndarray:
    """The vertices of one rollout's scene in a ``settle_shard`` file, checked to be scene
    ``scene_seed`` (a record's, when a rollout is replayed)."""
    import json

    meta = json.loads(Path(path).with_suffix(".json").read_text())
    seeds, cloth = load_settled(
        path,
        meta["distribution"],
        meta["shard"],
        meta["base_seed"],
        rollout + 1,
        stream=meta.get("stream", "evaluation"),
    )[:2]
    if int(seeds[rollout]) != int(scene_seed):
        raise ScenesError(f"{path}: rollout {rollout} is scene {seeds[rollout]}, not {scene_seed}")
    return cloth[rollout]
