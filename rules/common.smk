# Config validation, wildcard constraints and a few named helpers.
import hashlib
from pathlib import Path

from snakemake.utils import validate

from robe.config import check_config

SCHEMA = os.path.join(workflow.basedir, "config", "schema.yaml")
check_config(config, SCHEMA)  # short messages for the user ...
validate(config, SCHEMA)  # ... and the schema's defaults filled in


def code_hash(*packages):
    """Content hash of robe/ modules: a params entry, so that changed code reruns its steps
    (Snakemake itself tracks only the script: file's time)."""
    digest = hashlib.sha256()
    root = Path(workflow.basedir) / "robe"
    for package in packages:
        base = root / package
        files = sorted(base.rglob("*.py")) if base.is_dir() else [base.with_suffix(".py")]
        for path in files:
            digest.update(str(path.relative_to(root)).encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


DISTRIBUTIONS = ["training", "body", "pose", "blanket", "combo"]


wildcard_constraints:
    distribution="|".join(DISTRIBUTIONS),
    shard=r"\d+",


def collected_distributions():
    """Distributions with at least one shard configured."""
    return [d for d in DISTRIBUTIONS if config["data"]["shards"].get(d, 0) > 0]


def shard_files(distribution, ext):
    """An input function: the shard files of one distribution."""

    def files(wildcards):
        dist = distribution.format(**wildcards)
        n = config["data"]["shards"][dist]
        return [f"results/data/{dist}/shard-{k}.{ext}" for k in range(n)]

    return files


VARIANTS = list(config["models"])


wildcard_constraints:
    variant="|".join(VARIANTS),


def variant_config(wildcards):
    """A params function: the config of one model variant."""
    return config["models"][wildcards.variant]


def heldout_manifests():
    """Manifests the training job measures model quality on (every collected distribution)."""
    return [f"results/data/{d}/manifest.json" for d in collected_distributions()]


TARGETS = [
    "right_arm", "right_lower_leg", "right_leg", "left_arm", "left_lower_leg", "left_leg",
    "both_lower_legs", "upper_body", "lower_body", "entire_body",
]


def eval_methods():
    """Evaluation labels: robe-{variant} per evaluated variant, then the baselines."""
    ev = config["evaluate"]
    unknown = [v for v in ev["variants"] if v not in config["models"]]
    if unknown:
        raise ValueError(f"evaluate.variants names unknown models: {unknown}")
    labels = [f"robe-{v}" for v in ev["variants"]] if "robe" in ev["methods"] else []
    return labels + [m for m in ("geometric", "ppo") if m in ev["methods"]]


wildcard_constraints:
    method="|".join(["robe-[A-Za-z0-9_]+", "geometric", "ppo"]),
    target="|".join(TARGETS),


def ppo_settings(wildcards):
    """A params function: the PPO config with the workflow's base seed."""
    return {**config["ppo"], "seed": config["seed"]}


def evaluation_inputs(wildcards):
    """An input function: what a method needs (a model and its run, or the ten policies)."""
    method, _, variant = wildcards.method.partition("-")
    if method == "robe":
        return {"model": f"results/models/{variant}/model.pt",
                "run": f"results/models/{variant}/run.json"}
    if method == "ppo":
        return {"policies": [f"results/ppo/{t}/policy.pt" for t in TARGETS]}
    return {}


def example_distribution():
    """The distribution drawn in the example figure: combo (as the paper's Fig. 3), else the
    last evaluated one."""
    dists = config["evaluate"]["distributions"]
    return "combo" if "combo" in dists else dists[-1]


def example_inputs():
    """The records the example figure draws from: its distribution, for the main RoBE
    variant and the baselines (so a change to another variant does not redraw it)."""
    ev = config["evaluate"]
    main = f"robe-{ev['main_variant']}"
    methods = [m for m in eval_methods() if not m.startswith("robe-") or m == main]
    return [f"results/eval/{m}/{example_distribution()}/shard-{k}.parquet" for m in methods
            for k in range(ev["shards"])]


def evaluation_outputs():
    ev = config["evaluate"]
    return [f"results/eval/{m}/{d}/shard-{k}.parquet" for m in eval_methods()
            for d in ev["distributions"] for k in range(ev["shards"])]
