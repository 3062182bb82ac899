"""Simulated outcomes of PPO's pick-and-places, kept so that policies can share them.

A pick-and-place on a pooled scene depends on the scene and the action only, never on the
target being rewarded. Every target's policy starts from the same weights (one seed) and
observes the same pooled scenes, so before its first update each one draws the same actions
on the same scenes: the first rollout is the same simulation for all ten targets. It is
simulated once (``robe.baselines.ppo.training.first_rollout``) and each target's training
reads it from here, scoring it with its own reward; any other step is simulated as before.
A policy trained so equals, weight for weight, one trained without the shared outcomes.
"""

from __future__ import annotations

import json
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

from robe.files import write_npz

FORMAT = "robe-ppo-outcomes-v1"


def _key(scene_seed: int, metric: np.ndarray) -> tuple[int, bytes]:
    return int(scene_seed), np.ascontiguousarray(metric, dtype=np.float64).tobytes()


class Outcomes:
    """(final cloth, grasp valid, exploded) by (scene seed, metric action), exact match.

    ``scene`` describes what a scene seed means (the distribution and the simulator's
    settings); a file made for another ``scene`` is refused on load. ``hits`` and ``misses``
    count the lookups. ``record``: whether the environment adds what it simulates (on for
    the shared rollout; off in a training, whose later steps are never asked for again and
    would only grow its memory).
    """

    def __init__(self, scene: dict[str, Any] | None = None, *, record: bool = False) -> None:
        self.scene = dict(scene or {})
        self.record = bool(record)
        self._kept: dict[tuple[int, bytes], tuple[np.ndarray, bool, bool]] = {}
        self.hits = 0
        self.misses = 0

    def __len__(self) -> int:
        return len(self._kept)

    def get(self, scene_seed: int, metric: np.ndarray) -> tuple[np.ndarray, bool, bool] | None:
        found = self._kept.get(_key(scene_seed, metric))
        if found is None:
            self.misses += 1
            return None
        self.hits += 1
        cloth, valid, exploded = found
        return cloth.copy(), valid, exploded

    def put(
        self, scene_seed: int, metric: np.ndarray, cloth: np.ndarray, valid: bool, exploded: bool
    ) -> None:
        self._kept[_key(scene_seed, metric)] = (
            np.array(cloth, dtype=np.float64),
            bool(valid),
            bool(exploded),
        )

    def save(self, path: str | Path) -> None:
        """Write every outcome to ``path`` (.npz), atomically."""
        keys = list(self._kept)
        seeds = np.array([k[0] for k in keys], dtype=np.int64)
        actions = np.array([np.frombuffer(k[1], dtype=np.float64) for k in keys]).reshape(-1, 4)
        values = [self._kept[k] for k in keys]
        cloth = np.array([v[0] for v in values], dtype=np.float64)
        header = json.dumps({"format": FORMAT, "scene": self.scene}, sort_keys=True)
        write_npz(
            path,
            header=np.array(header),
            seeds=seeds,
            actions=actions,
            cloth=cloth,
            valid=np.array([v[1] for v in values], dtype=bool),
            exploded=np.array([v[2] for v in values], dtype=bool),
        )

    @classmethod
    def load(cls, path: str | Path, scene: dict[str, Any] | None = None) -> Outcomes:
        """The outcomes in ``path``; ``ValueError`` for another file or another ``scene``."""
        try:
            # Our own handle: numpy leaves its own open when the zip is truncated.
            with Path(path).open("rb") as fh, np.load(fh, allow_pickle=False) as f:
                header = json.loads(str(f["header"]))
                arrays = {k: f[k] for k in ("seeds", "actions", "cloth", "valid", "exploded")}
        except (OSError, ValueError, KeyError, zipfile.BadZipFile) as err:
            raise ValueError(f"{path}: not a readable outcomes file ({err})") from err
        if not isinstance(header, dict) or header.get("format") != FORMAT:
            raise ValueError(f"{path}: not a {FORMAT} file")
        if scene is not None and header.get("scene") != dict(scene):
            raise ValueError(
                f"{path}: its outcomes are of scenes {header.get('scene')}, not {dict(scene)}"
            )
        n = len(arrays["seeds"])
        shapes_ok = (
            arrays["actions"].shape == (n, 4)
            and (n == 0 or (arrays["cloth"].ndim == 3 and arrays["cloth"].shape[::2] == (n, 3)))
            and arrays["valid"].shape == arrays["exploded"].shape == (n,)
        )
        if not shapes_ok:
            raise ValueError(f"{path}: its arrays do not hold {n} outcomes of one shape")
        out = cls(header.get("scene"))
        for i, seed in enumerate(arrays["seeds"]):
            out.put(
                seed,
                arrays["actions"][i],
                arrays["cloth"][i],
                arrays["valid"][i],
                arrays["exploded"][i],
            )
        return out
