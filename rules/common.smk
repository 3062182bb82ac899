# Config validation, wildcard constraints and named helpers; the logic lives in robe.workflow.
from pathlib import Path

from robe.evaluation.methods import group_pattern
from robe.geometry.body import TARGETS
from robe.sim.distributions import DISTRIBUTIONS
from robe.workflow import grid
from robe.workflow.codehash import code_hash
from robe.workflow.config import prepare
from robe.workflow.planners import main_planner, round_planner
from robe.workflow.variants import of_kind, variants

# Short messages for the user, the defaults filled in (from the schema and the code).
prepare(config, os.path.join(workflow.basedir, "config", "schema.yaml"))

VARIANTS = list(variants(config))
ENSEMBLES = of_kind(config, "ensemble")
IMPORTED = of_kind(config, "imported")
PAIRS = of_kind(config, "pair")
COVERAGE = of_kind(config, "coverage")
TRAINED = of_kind(config, "trained")
ROUNDS = grid.round_variants(config)
EXTRA = grid.extra_variants(config)
NEAR = grid.near_variants(config)


def constraint(names):
    """A wildcard constraint matching exactly these names (never-matching when empty)."""
    return "|".join(names) if names else "(?!x)x"


wildcard_constraints:
    distribution="|".join(DISTRIBUTIONS),
    shard=r"\d+",
    variant="|".join(VARIANTS),
    group=group_pattern(),
    target="|".join(TARGETS),


def script_hash(name):
    """A params entry: the content hash of a rule's script and every robe module it imports,
    so that changed code reruns its steps (Snakemake tracks only the script's own code)."""
    return code_hash(Path(workflow.basedir) / "rules" / "scripts" / f"{name}.py", workflow.basedir)


def shard_files(ext):
    """An input function: the shard files of the job's distribution."""
    return lambda wildcards: grid.shard_files(config, wildcards.distribution, ext)


def variant_config(wildcards):
    """A params function: the config of one model variant (the keys that say where its data
    comes from are the workflow's, not the training's)."""
    return variants(config)[wildcards.variant].training


def ppo_settings(section):
    """A params entry: a PPO config section (ppo, ppo_model) with the workflow's base seed,
    its keys of robe.baselines.ppo.config.PPOConfig only."""
    keys = ("model",)  # which trained model the model environment uses: not a PPO setting
    return {**{k: v for k, v in config[section].items() if k not in keys}, "seed": config["seed"]}


def ensemble_members(wildcards):
    """An input function: the model files of an ensemble's members."""
    return [f"results/models/{m}/model.pt" for m in grid.ensemble_members(config, wildcards.variant)]


def pair_model(role):
    """An input function: the model file of a search-and-choose variant's searcher or
    chooser (role: search_with, choose_with)."""
    return lambda wildcards: f"results/models/{config['models'][wildcards.variant][role]}/model.pt"


def coverage_trunk(wildcards):
    """An input function: the model file of a coverage variant's trunk."""
    return f"results/models/{config['models'][wildcards.variant]['coverage_of']}/model.pt"


def coverage_manifest(wildcards):
    """An input function: the dataset a coverage variant's head learns from."""
    return grid.coverage_manifest(config, wildcards.variant)


def coverage_shards(ext):
    """An input function: a coverage variant's own shards."""
    return lambda wildcards: grid.coverage_shards(config, wildcards.variant, ext)


def training_manifest(wildcards):
    """An input function: the dataset a variant trains on (an aggregation round's, or the
    random training data)."""
    return grid.training_manifest(config, wildcards.variant)


def previous_round(name):
    """An input function: the model file (name: model.pt) or run (run.json) that an
    aggregation round plans with."""
    return lambda wildcards: f"results/models/{grid.previous_model(config, wildcards.variant)}/{name}"


def round_shards(ext):
    """An input function: the shards an aggregation round's dataset merges."""
    return lambda wildcards: grid.round_shards(config, wildcards.variant, ext)


def round_number(wildcards):
    """A params function: the round of an aggregation round's variant."""
    return grid.round_of(config, wildcards.variant)


def imported_heldout(wildcards):
    """An input function: the held-out manifests an imported model is measured on (none
    unless its `heldout` key asks)."""
    if not config["models"][wildcards.variant].get("heldout", False):
        return []
    return [m for m in grid.heldout_manifests(config) if "/training/" not in m]


def model_file(wildcards):
    """An input function: the file an imported model variant is read from (a relative path
    is relative to the repository, where the shipped models are)."""
    return os.path.join(workflow.basedir, config["models"][wildcards.variant]["file"])


def group_methods(wildcards):
    """A params function: the methods of the job's evaluation group."""
    return grid.group_methods(config, wildcards.group)


def evaluation_inputs(wildcards):
    """An input function: what the job's group needs (a model and its run, or policies)."""
    return grid.evaluation_inputs(wildcards.group)


def ranking_params(wildcards):
    """A params function: the ranking measurement's settings of one distribution
    (``robe.evaluation.ranking.RankingParams``), planned as the main rows plan."""
    rk = config["ranking"]
    keys = ("scenes", "radii", "directions", "random", "candidates")
    return {
        "distribution": wildcards.distribution,
        **{k: rk[k] for k in keys},
        "planner": main_planner(config),
        "base_seed": config["seed"],
        "plan": config["plan"],
        "sim": config["sim"],
    }
