"""Which jobs the workflow runs and which files they read, as functions of the config.

The ``.smk`` files stay wiring: their input functions and target lists call these.
"""

from __future__ import annotations

from robe.geometry.body import TARGETS
from robe.sim.distributions import DISTRIBUTIONS


def collected_distributions(config: dict) -> list[str]:
    """Distributions with at least one data shard configured, in the paper's order."""
    return [d for d in DISTRIBUTIONS if config["data"]["shards"].get(d, 0) > 0]


def shard_files(config: dict, distribution: str, ext: str) -> list[str]:
    """The shard files of one distribution."""
    n = config["data"]["shards"][distribution]
    return [f"results/data/{distribution}/shard-{k}.{ext}" for k in range(n)]


def heldout_manifests(config: dict) -> list[str]:
    """Manifests the training job measures model quality on (every collected distribution)."""
    return [f"results/data/{d}/manifest.json" for d in collected_distributions(config)]


def eval_methods(config: dict) -> list[str]:
    """Evaluation labels: robe-{variant} per evaluated variant, then the baselines."""
    ev = config["evaluate"]
    labels = [f"robe-{v}" for v in ev["variants"]] if "robe" in ev["methods"] else []
    return labels + [m for m in ("geometric", "ppo") if m in ev["methods"]]


def evaluation_inputs(method_label: str) -> dict[str, object]:
    """What one evaluated method needs: a model and its run (RoBE), or the ten policies."""
    method, _, variant = method_label.partition("-")
    if method == "robe":
        return {
            "model": f"results/models/{variant}/model.pt",
            "run": f"results/models/{variant}/run.json",
        }
    if method == "ppo":
        return {"policies": [f"results/ppo/{t}/policy.pt" for t in TARGETS]}
    return {}


def evaluation_outputs(config: dict) -> list[str]:
    """Every record file of the grid."""
    ev = config["evaluate"]
    return [
        f"results/eval/{m}/{d}/shard-{k}.parquet"
        for m in eval_methods(config)
        for d in ev["distributions"]
        for k in range(ev["shards"])
    ]


def example_distribution(config: dict) -> str:
    """The distribution drawn in the example figure: combo (as the paper's Fig. 3), else the
    last evaluated one."""
    dists = config["evaluate"]["distributions"]
    return "combo" if "combo" in dists else dists[-1]


def example_inputs(config: dict) -> list[str]:
    """The records the example figure draws from: its distribution, for the main RoBE
    variant and the baselines (so a change to another variant does not redraw it)."""
    ev = config["evaluate"]
    main = f"robe-{ev['main_variant']}"
    methods = [m for m in eval_methods(config) if not m.startswith("robe-") or m == main]
    return [
        f"results/eval/{m}/{example_distribution(config)}/shard-{k}.parquet"
        for m in methods
        for k in range(ev["shards"])
    ]
