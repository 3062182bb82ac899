"""On-policy data aggregation: the planner's own actions as training data.

A model trained on uniform random pulls is unbiased on random pulls and over-optimistic on
the pulls CMA-ES picks: the optimiser goes where the model's errors flatter it. Data
aggregation for system identification (Ross and Bagnell, ICML 2012) fixes the mismatch by
training on the distribution the planner induces: in round r, plan with the round r-1 model
on fresh scenes (of the training distribution, or of the one the caller names, such as combo
where the model's plans are over-rated most), execute in the simulator, add (cloud, action,
final cloud) to the data and retrain on everything so far.

One shard of a round (``collect_round_shard``): ``scenes`` fresh scenes (seeds from
``SeedSequence([base seed, 200 + round, shard])``, a stream of their own: the data's are
``[seed, 0..4, shard]`` and the evaluation's ``[seed, 100 + distribution, shard]``), targets
cycling through the ten. Per scene the actions come from the planner the caller passes in
(``robe.workflow.aggregate.round_planner``: the plan itself, then the search's next best
distinct candidates, for exploration); this module only simulates them, each on a fork of
the settled scene (exact), so data collection never imports the planner. The shard has the
random data's format (``robe.data.collect.SHARD_KEYS``), so merging and training read it
unchanged; the sidecar adds the plans' predicted and simulated F1 (the round-(r-1) model's
planned-action bias on fresh scenes).
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from robe import __version__
from robe.data.collect import SHARD_KEYS
from robe.files import sha256, write_json, write_npz
from robe.geometry.body import TARGETS
from robe.geometry.outcome import Scorer
from robe.sim.distributions import DISTRIBUTIONS, make_scene
from robe.sim.scene import ClothExplodedError
from robe.sim.settings import DEFAULT

log = logging.getLogger(__name__)

#: Offset of aggregation rounds' seed streams (data: 0..4, evaluation: 100 + distribution).
ROUND_STREAM = 200


@dataclass(frozen=True)
class RoundParams:
    """One shard of aggregation round ``round`` (config key ``aggregation``)."""

    round: int
    shard: int
    scenes: int
    #: The planner's name (robe.planning.spec; the workflow's aggregation.planner).
    planner: str
    actions_per_scene: int = 4
    base_seed: int = 0
    action_space: str = "sim"
    plan: dict = field(default_factory=dict)
    sim: dict = field(default_factory=dict)
    distribution: str = "training"

    def __post_init__(self) -> None:
        if self.round < 1 or self.scenes < 1 or self.actions_per_scene < 1:
            raise ValueError("round, scenes and actions_per_scene must be at least 1")
        if self.distribution not in DISTRIBUTIONS:
            raise ValueError(
                f"distribution {self.distribution!r} is not one of {list(DISTRIBUTIONS)}"
            )


def round_seeds(base_seed: int, round_: int, shard: int, n: int) -> list[int]:
    """The first ``n`` scene seeds of a round's shard (more scenes extend the list)."""
    rng = np.random.default_rng(np.random.SeedSequence([base_seed, ROUND_STREAM + round_, shard]))
    return [int(rng.integers(0, 2**31 - 1)) for _ in range(n)]


#: What a round asks of its planner per settled scene (the scene, its target and seed): the
#: actions to execute, the plan first, and the plan's predicted F1.
Chooser = Callable[[Any, str, int], tuple[list[np.ndarray], float]]


def collect_round_shard(params: RoundParams, choose: Chooser, out, sidecar) -> dict:
    """Execute, on each of the round's scenes, the actions ``choose`` gives for it (the plan
    and the exploration candidates); write the shard and its sidecar."""
    settings = DEFAULT.with_overrides(params.sim)
    rows: dict[str, list] = {k: [] for k in SHARD_KEYS}
    planned, exploded = [], 0
    t0 = time.perf_counter()
    seeds = iter(round_seeds(params.base_seed, params.round, params.shard, 10 * params.scenes))
    k = 0
    while k < params.scenes:
        seed, target = next(seeds), TARGETS[k % len(TARGETS)]
        try:
            scene = make_scene(params.distribution, seed, settings)
        except ClothExplodedError as err:
            exploded += 1
            log.warning("scene %d exploded while settling, replaced: %s", seed, err)
            continue
        with scene:
            actions, predicted = choose(scene, target, seed)
            scorer = Scorer(scene.surface, scene.pose, scene.body, target)
            initial = scene.cloth.astype(np.float32)
            for j, action in enumerate(actions):
                try:
                    outcome = scene.apply(action)
                except ClothExplodedError as err:
                    exploded += 1
                    log.warning("scene %d exploded during an action, skipped: %s", seed, err)
                    continue
                if j == 0:
                    f1 = scorer.score(scene.samples.points(outcome.cloth), action).f1
                    planned.append(
                        {
                            "scene_seed": seed,
                            "target": target,
                            "predicted_f1": float(predicted),
                            "f1": float(f1),
                        }
                    )
                for key, value in (
                    ("cloth_initial", initial),
                    ("cloth_final", outcome.cloth.astype(np.float32)),
                    ("pose", scene.pose.astype(np.float32)),
                    ("body", scene.body.astype(np.float32)),
                    ("action", np.asarray(action, dtype=np.float32)),
                    ("scene_seed", seed),
                    ("retries", 0),
                ):
                    rows[key].append(value)
        k += 1
        elapsed = time.perf_counter() - t0
        log.info(
            "scene %d/%d (%s, seed %d): %d actions, planned F1 %.2f predicted %.2f; "
            "%.0f s elapsed, ~%.0f s left",
            k,
            params.scenes,
            target,
            seed,
            len(actions),
            planned[-1]["f1"] if planned else float("nan"),
            predicted,
            elapsed,
            elapsed / k * (params.scenes - k),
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
    bias = [p["predicted_f1"] - p["f1"] for p in planned]
    meta = {
        "distribution": params.distribution,
        "shard": params.shard,
        "samples": len(arrays["action"]),
        "vertices": int(arrays["cloth_initial"].shape[1]),
        "params": asdict(params),
        "settings": settings.as_dict(),
        "scene_seeds": sorted(set(arrays["scene_seed"].tolist())),
        "planned": planned,
        "planned_f1": float(np.mean([p["f1"] for p in planned])) if planned else None,
        "planned_bias": float(np.mean(bias)) if bias else None,
        "exploded": exploded,
        "seconds": round(time.perf_counter() - t0, 2),
        "sha256": sha256(out),
        "robe_version": __version__,
    }
    write_json(sidecar, meta)
    return meta
