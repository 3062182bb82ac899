"""Random-interaction data collection: one shard of (initial cloth, action, final cloth).

Pulls are drawn uniformly from the action space (the paper's), or a share of them near the
geometric rule's action (``near_rule``): where the warm-started planner searches, so that
the model learns the fine order of actions there rather than over the whole space.

A shard's randomness derives from (base seed, distribution, shard) through
``numpy.random.SeedSequence``: the same config gives bit-identical shards on any machine
and in any order of execution.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from robe import __version__
from robe.files import sha256, write_json, write_npz
from robe.geometry.bed import ACTION_HIGH, ACTION_LOW, scale_action, unscale_action
from robe.geometry.body import TARGETS
from robe.sim.distributions import DISTRIBUTIONS, make_scene
from robe.sim.scene import ClothExplodedError
from robe.sim.settings import DEFAULT

log = logging.getLogger(__name__)

#: Arrays of a shard file; the first axis is the sample.
SHARD_KEYS = ("cloth_initial", "cloth_final", "pose", "body", "action", "scene_seed", "retries")


class ShardError(ValueError):
    """A shard file that is missing, unreadable or inconsistent."""


@dataclass(frozen=True)
class CollectParams:
    """What one collection job makes (see config/schema.yaml, key ``data``)."""

    distribution: str
    shard: int
    samples: int
    base_seed: int = 0
    actions_per_scene: int = 1
    max_retries: int = 200
    sim: dict = field(default_factory=dict)
    #: Share of pulls drawn near the geometric rule's action for a target drawn at random.
    near_rule: float = 0.0
    #: Their Gaussian's standard deviation in the normalised [-1, 1]^4 action space (the
    #: planner's initial CMA-ES step, robe.planning.settings.PlanConfig.sigma0).
    near_sigma: float = 0.2


def job_params(wildcards, params, **near) -> CollectParams:
    """The settings of one collection job from its Snakemake wildcards (distribution, shard)
    and params (rules/collect.smk); ``near`` adds ``near_rule`` and ``near_sigma``."""
    return CollectParams(
        distribution=wildcards.distribution,
        shard=int(wildcards.shard),
        samples=int(params.samples),
        base_seed=int(params.seed),
        actions_per_scene=int(params.actions_per_scene),
        max_retries=int(params.max_retries),
        sim=dict(params.sim),
        **near,
    )


def shard_seed(base_seed: int, distribution: str, shard: int) -> np.random.SeedSequence:
    """The seed sequence of one shard: a function of (base seed, distribution, shard) only."""
    return np.random.SeedSequence([base_seed, DISTRIBUTIONS.index(distribution), shard])


def sample_action(rng: np.random.Generator) -> np.ndarray:
    """An action drawn uniformly from the simulation action space A."""
    return rng.uniform(ACTION_LOW, ACTION_HIGH)


#: The geometric rule as collection needs it: (pose, observed cloud, target) -> its action
#: (4,) in the simulation action space (``robe.baselines.geometric``; passed in, so that
#: collection never imports the baselines).
Rule = Callable[[np.ndarray, np.ndarray, str], np.ndarray]


def collect_shard(
    params: CollectParams, out: str | Path, sidecar: str | Path, rule: Rule | None = None
) -> dict:
    """Simulate ``params.samples`` random pick-and-places; write the shard and its sidecar.

    Each settled scene serves ``actions_per_scene`` actions (exactly, by forking the settled
    world). An action's grasp is re-drawn until there is cloth under it (the rule of
    ``robe.geometry.blanket``), at most ``max_retries`` times; a scene whose cloth explodes
    is skipped. Both are counted. Pulls near the rule's action (``params.near_rule``) need
    ``rule``.
    """
    if params.distribution not in DISTRIBUTIONS:
        raise ValueError(f"unknown distribution {params.distribution!r}")
    if params.samples < 1 or params.actions_per_scene < 1:
        raise ValueError("samples and actions_per_scene must be at least 1")
    if not 0.0 <= params.near_rule <= 1.0 or params.near_sigma <= 0:
        raise ValueError(
            f"near_rule must lie in [0, 1] and near_sigma be positive, got "
            f"{params.near_rule} and {params.near_sigma}"
        )
    if params.near_rule > 0 and rule is None:
        raise ValueError("near_rule > 0 needs the geometric rule (rule=...)")
    settings = DEFAULT.with_overrides(params.sim)
    ss = shard_seed(params.base_seed, params.distribution, params.shard)
    scene_ss, action_ss = ss.spawn(2)
    action_rng = np.random.default_rng(action_ss)
    # Scene seeds: a stream of 31-bit integers, consumed one scene at a time.
    scene_seeds = iter(np.random.default_rng(scene_ss).integers(0, 2**31 - 1, size=10**6))

    rows: dict[str, list] = {k: [] for k in SHARD_KEYS}
    exploded, skipped_scenes, total_retries, below, near = 0, 0, 0, 0, 0
    t0 = time.perf_counter()
    while len(rows["action"]) < params.samples:
        seed = int(next(scene_seeds))
        try:
            scene = make_scene(params.distribution, seed, settings)
        except ClothExplodedError as err:
            exploded += 1
            log.warning("scene %d exploded while settling, skipped: %s", seed, err)
            continue
        with scene:
            initial = scene.cloth.astype(np.float32)
            for _ in range(min(params.actions_per_scene, params.samples - len(rows["action"]))):
                # Drawn only with near_rule > 0, so random shards stay as they were.
                drawn_near = params.near_rule > 0 and action_rng.random() < params.near_rule
                if drawn_near:
                    action, retries = _near_action(
                        scene, rule, action_rng, params.near_sigma, params.max_retries
                    )
                else:
                    action, retries = _valid_action(scene, action_rng, params.max_retries)
                total_retries += retries
                if action is None:
                    skipped_scenes += 1
                    log.warning("scene %d: no valid grasp in %d draws, skipped", seed, retries)
                    break
                try:
                    outcome = scene.apply(action)
                except ClothExplodedError as err:
                    exploded += 1
                    log.warning("scene %d exploded during the action, skipped: %s", seed, err)
                    break
                below += outcome.info.get("below_mattress", 0)
                for key, value in (
                    ("cloth_initial", initial),
                    ("cloth_final", outcome.cloth.astype(np.float32)),
                    ("pose", scene.pose.astype(np.float32)),
                    ("body", scene.body.astype(np.float32)),
                    ("action", action.astype(np.float32)),
                    ("scene_seed", seed),
                    ("retries", retries),
                ):
                    rows[key].append(value)
                near += drawn_near
                done = len(rows["action"])
                elapsed = time.perf_counter() - t0
                log.info(
                    "sample %d/%d (scene %d, %d grasp re-draws) %.1f s elapsed, ~%.0f s left",
                    done,
                    params.samples,
                    seed,
                    retries,
                    elapsed,
                    elapsed / done * (params.samples - done),
                )
    arrays = {
        "cloth_initial": np.stack(rows["cloth_initial"]),
        "cloth_final": np.stack(rows["cloth_final"]),
        "pose": np.stack(rows["pose"]),
        "body": np.stack(rows["body"]),
        "action": np.stack(rows["action"]),
        "scene_seed": np.asarray(rows["scene_seed"], dtype=np.int64),
        "retries": np.asarray(rows["retries"], dtype=np.int32),
    }
    write_npz(out, **arrays)
    meta = {
        "distribution": params.distribution,
        "shard": params.shard,
        "samples": params.samples,
        "vertices": int(arrays["cloth_initial"].shape[1]),
        "params": asdict(params),
        "settings": settings.as_dict(),
        "scene_seeds": arrays["scene_seed"].tolist(),
        "grasp_retries": total_retries,
        "exploded": exploded,
        "skipped_scenes": skipped_scenes,
        "vertices_below_mattress": below,  # diagnostic, summed over samples
        "near_rule_pulls": near,
        "seconds": round(time.perf_counter() - t0, 2),
        "sha256": sha256(out),
        "robe_version": __version__,
    }
    write_json(sidecar, meta)
    return meta


def _valid_action(scene, rng: np.random.Generator, max_retries: int):
    """Draw actions until the grasp lands on the cloth; (action or None, re-draws used)."""
    for retries in range(max_retries + 1):
        action = sample_action(rng)
        if scene.grasp_point(action[:2]) is not None:
            return action, retries
    return None, max_retries


def _near_action(scene, rule: Rule, rng: np.random.Generator, sigma: float, max_retries: int):
    """The rule's action for a random target moved by a Gaussian of ``sigma`` (normalised
    space, clipped into it), re-drawn until the grasp lands on the cloth; (action or None,
    re-draws used)."""
    target = TARGETS[int(rng.integers(len(TARGETS)))]
    centre = np.clip(rule(scene.pose, scene.surface, target), ACTION_LOW, ACTION_HIGH)
    centre = unscale_action(centre)
    for retries in range(max_retries + 1):
        action = scale_action(np.clip(centre + sigma * rng.standard_normal(4), -1.0, 1.0))
        if scene.grasp_point(action[:2]) is not None:
            return action, retries
    return None, max_retries


def load_shard(path: str | Path) -> dict[str, np.ndarray]:
    """Read and check one shard; a damaged file raises ``ShardError`` naming it."""
    path = Path(path)
    try:
        # Our own file handle: np.load would leak its handle when the zip is damaged.
        with path.open("rb") as f, np.load(f, allow_pickle=False) as data:
            arrays = {k: data[k] for k in SHARD_KEYS}
    except (OSError, ValueError, KeyError, EOFError) as err:
        raise ShardError(f"shard {path} is unreadable or incomplete: {err}") from err
    except Exception as err:  # zipfile.BadZipFile and kin from a truncated file
        raise ShardError(f"shard {path} is corrupted: {type(err).__name__}: {err}") from err
    n = len(arrays["action"])
    shapes_ok = (
        arrays["cloth_initial"].ndim == 3
        and arrays["cloth_initial"].shape == arrays["cloth_final"].shape
        and arrays["cloth_initial"].shape[0] == n
        and arrays["pose"].shape == (n, 28)
        and arrays["body"].shape == (n, 9)
        and arrays["action"].shape == (n, 4)
    )
    if not shapes_ok:
        raise ShardError(f"shard {path} has inconsistent array shapes")
    for key in ("cloth_initial", "cloth_final", "action"):
        if not np.all(np.isfinite(arrays[key])):
            raise ShardError(f"shard {path} has NaN or infinite values in {key}")
    return arrays
