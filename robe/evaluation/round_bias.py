"""Why the planner's plans are over-rated: models scored on an aggregation round's samples.

An aggregation round holds, per fresh scene, the plan of the round's planning model and the
search's next-best distinct candidates (ranks 1..3), each simulated. Scoring any model on
them separates two causes of the planned-action bias:

- the model is wrong where the planner goes: its predicted F1 is too high on all of a
  round's actions, and training on that round removes it there;
- selection (the optimiser's curse): the plan is the argmax of noisy predictions, so it is
  over-rated more than its neighbours, by a model that is unbiased on them on average, and
  even by a model trained on those very samples.

Each sample is scored for the target its scene was planned for, predicted and simulated F1
computed alike from the graph's nodes (as the held-out agreement in ``metrics.json``).

    .venv/bin/python -m robe.evaluation.round_bias \\
        --round results/data/rounds/gnn2d_r1 --round results/data/rounds/gnn2d_r2 \\
        --model results/models/gnn2d/model.pt --model results/models/gnn2d_r1/model.pt

The last line is one JSON object: per (round, model, rank group) the mean predicted minus
simulated F1 and its count.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import torch

from robe.data.collect import load_shard
from robe.data.dataset import Mesh, _graphs
from robe.model.files import graph_settings
from robe.model.loading import load_model
from robe.model.quality import sample_f1


def round_samples(folder: Path) -> tuple[dict, list[str], list[int], Mesh]:
    """Every sample of a round's shards, the target each was planned for and its rank within
    its scene (0: the plan), and the blanket's mesh (from the round's manifest)."""
    manifest = json.loads((folder / "manifest.json").read_text())
    arrays, targets, ranks = [], [], []
    for npz in sorted(folder.glob("shard-*.npz"), key=lambda p: int(p.stem.split("-")[1])):
        meta = json.loads(npz.with_suffix(".json").read_text())
        target_of = {p["scene_seed"]: p["target"] for p in meta["planned"]}
        shard = load_shard(npz)
        seen: dict[int, int] = {}
        for seed in shard["scene_seed"].tolist():
            targets.append(target_of[seed])
            ranks.append(seen.get(seed, 0))
            seen[seed] = seen.get(seed, 0) + 1
        arrays.append(shard)
    if not arrays:
        raise ValueError(f"{folder}: no round shards")
    joined = {k: np.concatenate([a[k] for a in arrays]) for k in arrays[0]}
    return joined, targets, ranks, Mesh(**manifest["mesh"])


def scored(model, arrays: dict, targets: list[str], mesh: Mesh) -> np.ndarray:
    """(n, 2): predicted and simulated F1 of each sample for its target."""
    graphs = _graphs(arrays, graph_settings(model), None, mesh)
    model.eval()
    with torch.no_grad():
        return np.asarray(
            [
                sample_f1(model, graph, arrays["pose"][k], arrays["body"][k], [target])[0]
                for k, (graph, target) in enumerate(zip(graphs, targets, strict=True))
            ],
            dtype=float,
        )


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--round", action="append", required=True, help="round folder")
    parser.add_argument("--model", action="append", required=True, help="model file")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    models = {Path(m).parent.name: load_model(m) for m in args.model}
    result = {}
    for folder in map(Path, args.round):
        arrays, targets, ranks, mesh = round_samples(folder)
        ranks = np.asarray(ranks)
        for name, model in models.items():
            f1 = scored(model, arrays, targets, mesh)
            bias = f1[:, 0] - f1[:, 1]
            for group, mask in (("plan", ranks == 0), ("next-best", ranks > 0)):
                key = f"{folder.name}/{name}/{group}"
                result[key] = {
                    "bias": round(float(bias[mask].mean()), 4),
                    "predicted": round(float(f1[mask, 0].mean()), 4),
                    "simulated": round(float(f1[mask, 1].mean()), 4),
                    "n": int(mask.sum()),
                }
                print(f"{key:40s} {result[key]}")
    print(json.dumps(result))
    return result


if __name__ == "__main__":
    main()
