"""Which jobs the workflow runs and which files they read, as functions of the config.

The ``.smk`` files stay wiring: their input functions and target lists call these.

Evaluation groups (one job per group x distribution x shard; ``robe.evaluation.rollouts``):
``robe-<variant>`` evaluates one trained model, under every planner reading of
``evaluate.readings`` for the main variant and under the first for the others (an ensemble
also with each risk weight); ``robe_multi-<main variant>`` RoBE's closed loop; ``geometric``;
``ppo-sim`` and ``ppo-model`` the PPO policies trained in the simulator and on the learned
model. Each is its own job, so adding or changing one reruns nothing else.
"""

from __future__ import annotations

from robe.evaluation.methods import (
    BY_NAME,
    METHODS,
    UPPER_BOUNDS,
    config_names,
    group_name,
    parse_group,
)
from robe.geometry.body import TARGETS
from robe.planning.settings import PlanConfig
from robe.planning.spec import with_risk
from robe.sim.distributions import DISTRIBUTIONS
from robe.workflow.planners import main_planner
from robe.workflow.variants import DATA_KEYS, control_variant, of_kind, round_variants, variants

#: Names of ``evaluate.methods`` (``robe.evaluation.methods``): robe_multi is RoBE in a
#: closed loop of up to three actions, on the main variant; ceiling and headroom are upper
#: bounds measured in the simulator (``robe.evaluation.ceiling``), configured under
#: ``evaluate.ceiling`` / ``evaluate.headroom``, each with its own section of planners,
#: distributions and shards.
EVAL_METHODS = config_names()
#: PPO training environments: the simulator, or the learned dynamics model.
PPO_ENVS = BY_NAME["ppo"].choices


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


def ensemble_members(config: dict, variant: str) -> list[str]:
    """The member variants of an ensemble variant: its base, then the base with seeds
    train.seed + 1, ... (added to ``models`` by ``expand_ensembles``)."""
    spec = config["models"][variant]
    base = spec["ensemble_of"]
    return [base] + [f"{base}_seed{k}" for k in range(1, int(spec["members"]))]


def expand_ensembles(config: dict) -> None:
    """Add every ensemble's member variants to ``config["models"]`` (in place): the base
    variant's settings with another seed."""
    models, seed = config["models"], int(config["train"].get("seed", 0))
    for name in of_kind(config, "ensemble"):
        base = models[name]["ensemble_of"]
        for k, member in enumerate(ensemble_members(config, name)[1:], start=1):
            models.setdefault(member, {**models[base], "seed": seed + k})


def expand_rounds(config: dict) -> None:
    """Add every aggregation round's variant, and the random control, to
    ``config["models"]`` (in place): the base variant's settings, trained on all of its
    dataset (the base's data and the rounds so far; the control: the base's data and
    ``control_shards`` more random shards, of the training distribution or, for a base with
    ``shards_of``, of ``aggregation.distribution``)."""
    agg = config["aggregation"]
    spec = {**config["models"][agg["base"]], "train_samples": None}
    base = {k: v for k, v in spec.items() if k not in DATA_KEYS}
    for name in round_variants(config):
        config["models"].setdefault(name, dict(base))
    for name in control_variant(config):
        extra = int(agg["control_shards"])
        if "shards_of" in spec:
            d = agg["distribution"]
            control = {**spec, "shards_of": {**spec["shards_of"]}}
            control["shards_of"][d] = int(control["shards_of"].get(d, 0)) + extra
        else:
            control = {**spec, "extra_shards": int(spec.get("extra_shards", 0)) + extra}
        config["models"].setdefault(name, control)


def extra_variants(config: dict) -> list[str]:
    """Variants with a random dataset of their own: the random data and ``extra_shards`` more
    random training shards (the aggregation's control, a larger random dataset), or
    ``shards_of`` other distributions (placements, bodies and poses varied in the data)."""
    return [v.name for v in variants(config).values() if v.own_data]


def near_variants(config: dict) -> list[str]:
    """``shards_of`` variants whose data draws a share of its pulls near the geometric rule's
    action (``near_rule``): shards of their own, ``results/data/rounds/<v>/<d>-<k>.npz``."""
    return [v.name for v in variants(config).values() if v.near]


def near_settings(config: dict, variant: str) -> dict:
    """A near variant's collection settings (``robe.data.collect.CollectParams``): its share
    of pulls near the rule and their spread (default: the planner's initial CMA-ES step)."""
    spec = config["models"][variant]
    sigma = spec.get("near_sigma", config["plan"].get("sigma0", PlanConfig.sigma0))
    return {"near_rule": float(spec["near_rule"]), "near_sigma": float(sigma)}


def round_of(config: dict, variant: str) -> int:
    """The round number of a round variant (``round_variants``)."""
    return round_variants(config).index(variant) + 1


def previous_model(config: dict, variant: str) -> str:
    """The model a round plans with: the round before's (round 1: the base variant's)."""
    r = round_of(config, variant)
    return config["aggregation"]["base"] if r == 1 else round_variants(config)[r - 2]


def round_shards(config: dict, variant: str, ext: str) -> list[str]:
    """What a variant's own dataset holds. A round's: the base's data (the random training
    shards, or the base's own dataset), then every round's shards up to this one (retrain on
    everything so far). A ``shards_of`` variant's: its own shards (``own_shards``). One with
    ``extra_shards`` (a larger random dataset, such as the rounds' random control): the
    random training shards and that many more (numbered after them, so their scenes and
    pulls are fresh draws of the same random process)."""
    agg, base = config["aggregation"], shard_files(config, "training", ext)
    if variant in round_variants(config):
        if agg["base"] in extra_variants(config):
            base = round_shards(config, agg["base"], ext)
        rounds = round_variants(config)[: round_of(config, variant)]
        return base + [
            f"results/data/rounds/{v}/shard-{k}.{ext}" for v in rounds for k in range(agg["shards"])
        ]
    spec = config["models"].get(variant, {})
    if spec.get("shards_of"):
        return own_shards(config, spec["shards_of"], ext, variant)
    n, extra = config["data"]["shards"]["training"], int(spec.get("extra_shards", 0))
    return base + [f"results/data/training/shard-{k}.{ext}" for k in range(n, n + extra)]


def coverage_shards(config: dict, variant: str, ext: str) -> list[str]:
    """The shards a coverage variant's head learns from: ``coverage_shards`` random shards
    of its own (a number: of the training distribution; or one per distribution), numbered
    after the configured ones (the training distribution's after the trunk's own, with its
    ``extra_shards``), so that the head sees the trunk's errors on samples it never trained
    on."""
    spec = config["models"][variant]
    trunk = config["models"][spec["coverage_of"]]
    own = spec["coverage_shards"]
    own = {"training": own} if isinstance(own, int) else own
    configured = config["data"]["shards"]
    extra = int(trunk.get("extra_shards", 0))
    out = []
    for d in DISTRIBUTIONS:
        start = configured.get(d, 0) + (extra if d == "training" else 0)
        out += [f"results/data/{d}/shard-{k}.{ext}" for k in range(start, start + own.get(d, 0))]
    return out


def coverage_manifest(config: dict, variant: str) -> str:
    """The dataset a coverage variant's head learns from: its own shards', or its trunk's
    training data (``training_manifest``)."""
    spec = config["models"][variant]
    if spec.get("coverage_shards"):
        return f"results/data/coverage/{variant}/manifest.json"
    return training_manifest(config, spec["coverage_of"])


def own_shards(config: dict, shards_of: dict, ext: str, variant: str | None = None) -> list[str]:
    """A ``shards_of`` dataset's shards: per distribution, that many random shards numbered
    after the ones ``data.shards`` configures. So they are fresh scenes, never in a
    distribution's held-out set (its configured shards), nor in the default's training data,
    nor in the evaluation (whose scene seeds are another stream). A variant with
    ``near_rule`` collects its own (``near_variants``), on the same scene seeds as the random
    shards of those numbers."""
    configured = config["data"]["shards"]
    if variant is not None and config["models"][variant].get("near_rule"):
        pattern = f"results/data/rounds/{variant}/{{d}}-{{k}}.{ext}"
    else:
        pattern = f"results/data/{{d}}/shard-{{k}}.{ext}"
    return [
        pattern.format(d=d, k=k)
        for d in DISTRIBUTIONS
        for k in range(configured.get(d, 0), configured.get(d, 0) + int(shards_of.get(d, 0)))
    ]


def training_manifest(config: dict, variant: str) -> str:
    """The dataset a variant trains on: its round's (or the control's), the one of the
    variant named by its ``data_of``, or the random training data."""
    source = config["models"].get(variant, {}).get("data_of", variant)
    if source in round_variants(config) + extra_variants(config):
        return f"results/data/rounds/{source}/manifest.json"
    return "results/data/training/manifest.json"


def eval_groups(config: dict) -> list[str]:
    """Evaluation groups: robe-{variant} per evaluated variant, then the baselines."""
    ev = config["evaluate"]
    keys = {"": [""], "variants": ev["variants"], "main_variant": [ev["main_variant"]]}
    groups = []
    for m in METHODS:
        if m.choices:
            groups += [group_name(m.name, c) for c in m.choices if f"{m.name}_{c}" in ev["methods"]]
        elif m.name in ev["methods"]:
            found = ev[m.name]["readings"] if m.key == "readings" else keys[m.key]
            groups += [group_name(m.name, k) for k in found]
    return groups


def variant_readings(config: dict, variant: str) -> list[str]:
    """The planners a RoBE variant is evaluated with: the main variant's every reading, any
    other variant's main planner, unless ``evaluate.variant_readings`` gives its own."""
    ev = config["evaluate"]
    default = ev["readings"] if variant == ev["main_variant"] else [main_planner(config)]
    return ev["variant_readings"].get(variant, default)


def group_methods(config: dict, group: str) -> list[dict]:
    """The methods one group evaluates (``robe.evaluation.runners.common.MethodSpec`` fields)."""
    ev = config["evaluate"]
    m, variant = parse_group(group)
    kind = m.name
    if kind == "robe":
        main = variant == ev["main_variant"]
        readings = variant_readings(config, variant)
        out = [{"method": "robe", "variant": variant, "planner": r} for r in readings]
        cap = ev["row_rollouts"].get("readings")
        for spec in out[1:] if main and cap else []:
            spec["rollouts"] = int(cap)  # the main reading's scenes, first N of each shard
        if variant in of_kind(config, "ensemble"):
            out += [
                {"method": "robe", "variant": variant, "planner": with_risk(readings[0], k)}
                for k in ev["risks"]
                if k > 0
            ]
        return out
    if kind == "robe_multi":
        return [{"method": "robe_multi", "variant": variant, "planner": main_planner(config)}]
    if kind == "ppo":
        return [{"method": "ppo", "variant": variant, "planner": ""}]
    if kind == "ceiling":
        return [{"method": "ceiling", "variant": "", "planner": variant}]
    if kind == "headroom":
        return [
            {"method": "headroom", "variant": variant, "planner": p}
            for p in ev["headroom"]["readings"]
        ]
    return [{"method": kind, "variant": "", "planner": ""}]


def _other_robe(config: dict, group: str) -> bool:
    """Whether a group is one of the other RoBE rows (not the main variant's one action)."""
    main = group_name("robe", config["evaluate"]["main_variant"])
    return parse_group(group)[0].robe_row and group != main


def group_shards(config: dict, group: str) -> int:
    """Shards of a group: every shard for the main rows, ``variant_shards`` for the other
    RoBE rows (at least 50 rollouts per cell by default)."""
    ev = config["evaluate"]
    kind = parse_group(group)[0].name
    if kind in UPPER_BOUNDS:
        return min(ev[kind]["shards"], ev["shards"])  # on the main rows' scenes
    return min(ev["variant_shards"], ev["shards"]) if _other_robe(config, group) else ev["shards"]


def shard_rollouts(config: dict, distribution: str) -> int:
    """Rollouts per shard of a distribution's cells (``evaluate.rollouts_per_shard``: one
    number, or one per distribution)."""
    n = config["evaluate"]["rollouts_per_shard"]
    return int(n[distribution]) if isinstance(n, dict) else int(n)


def _row_cap(config: dict, group: str) -> int | None:
    """The ``evaluate.row_rollouts`` cap of a whole group (None: every rollout)."""
    caps = config["evaluate"]["row_rollouts"]
    m, variant = parse_group(group)
    kind = m.name
    if m.choices:
        return caps.get(f"{kind}_{variant}")
    if kind in UPPER_BOUNDS:
        return caps.get(kind)
    return caps.get("variants") if _other_robe(config, group) else None


def group_rollouts(config: dict, group: str, distribution: str) -> int:
    """Rollouts of one job of a group: its shard's, or the first ``evaluate.row_rollouts``
    of them for a row that decides with fewer paired scenes (their scenes are a prefix of
    the shard's: ``robe.evaluation.scenes.rollout_plan``)."""
    n, cap = shard_rollouts(config, distribution), _row_cap(config, group)
    return min(n, cap) if cap else n


def group_distributions(config: dict, group: str) -> list[str]:
    """Distributions a group is evaluated on: the grid's, an upper bound's own, or
    ``variant_distributions`` for the other RoBE rows (always in the grid's order)."""
    ev = config["evaluate"]
    kind = parse_group(group)[0].name
    if kind in UPPER_BOUNDS:
        dists = ev[kind]["distributions"]
    elif _other_robe(config, group):
        dists = ev["variant_distributions"]
    else:
        dists = ev["distributions"]
    return [d for d in ev["distributions"] if d in dists]


def diagnostics(config: dict) -> dict:
    """The upper bounds' budgets (``robe.evaluation.runners.common.EvalParams.diagnostics``)."""
    ev = config["evaluate"]
    keys = {
        "ceiling": ("iterations", "population", "noise", "noise_samples"),
        "headroom": ("candidates",),
    }
    return {k: ev[kind][k] for kind, names in keys.items() for k in names}


def ppo_policies(env: str) -> list[str]:
    """The ten policy files of one PPO environment."""
    return [f"results/ppo/{env}/{t}/policy.pt" for t in TARGETS]


def evaluation_inputs(group: str) -> dict[str, object]:
    """What one group needs (its method's inputs): a model and its run (RoBE), or the ten
    policies (PPO)."""
    m, variant = parse_group(group)
    if m.inputs == "model":
        return {
            "model": f"results/models/{variant}/model.pt",
            "run": f"results/models/{variant}/run.json",
        }
    if m.inputs == "policies":
        return {"policies": ppo_policies(variant)}
    return {}


def evaluation_outputs(config: dict) -> list[str]:
    """Every record file of the grid."""
    return [
        f"results/eval/{g}/{d}/shard-{k}.parquet"
        for g in eval_groups(config)
        for d in group_distributions(config, g)
        for k in range(group_shards(config, g))
    ]


def method_outputs(config: dict) -> list[str]:
    """The record files of the methods' tables (every group but the upper bounds)."""
    return [f for f in evaluation_outputs(config) if not parse_group(f.split("/")[2])[0].bound]


def variant_outputs(config: dict, variant: str) -> list[str]:
    """The record files of ``variant``'s RoBE row (what its calibration is fitted on)."""
    group = group_name("robe", variant)
    return [f for f in evaluation_outputs(config) if f.split("/")[2] == group]


def readings_inputs(config: dict) -> list[str]:
    """The records the readings table compares: the upper bounds, the main variant's RoBE
    rows and geometric, on the upper bounds' distributions."""
    ev = config["evaluate"]
    groups = [g for g in eval_groups(config) if parse_group(g)[0].bound]
    dists = sorted({d for g in groups for d in group_distributions(config, g)})
    rows = (group_name("robe", ev["main_variant"]), group_name("geometric"))
    main = [g for g in rows if g in eval_groups(config)]
    return [f for f in evaluation_outputs(config) if f.split("/")[2] in groups] + [
        f"results/eval/{g}/{d}/shard-{k}.parquet"
        for g in main
        for d in dists
        for k in range(group_shards(config, g))
    ]


def readings_outputs(config: dict) -> list[str]:
    """The readings table, when an upper bound is evaluated."""
    methods = config["evaluate"]["methods"]
    return ["results/tables/readings.md"] if set(methods) & set(UPPER_BOUNDS) else []


def robe_outputs(config: dict) -> list[str]:
    """The record files of the RoBE groups (one per evaluated model variant)."""
    return [f for f in evaluation_outputs(config) if parse_group(f.split("/")[2])[0].name == "robe"]


def ppo_outputs(config: dict) -> list[str]:
    """The policy files of every PPO environment the evaluation uses."""
    methods = config["evaluate"]["methods"]
    return [p for env in PPO_ENVS if f"ppo_{env}" in methods for p in ppo_policies(env)]


def ranking_outputs(config: dict) -> list[str]:
    """The ranking measurement's files: every ranked variant on every ranking distribution."""
    rk = config["ranking"]
    return [
        f"results/ranking/models/{v}/{d}.parquet"
        for v in rk["variants"]
        for d in DISTRIBUTIONS
        if d in rk["distributions"]
    ]


def example_distribution(config: dict) -> str:
    """The distribution drawn in the example figure: combo (as the paper's Fig. 3), else the
    last evaluated one."""
    dists = config["evaluate"]["distributions"]
    return "combo" if "combo" in dists else dists[-1]


def example_inputs(config: dict) -> list[str]:
    """The records the example figure draws from: its distribution, for the main RoBE
    variant and the baselines (so a change to another variant does not redraw it)."""
    main = group_name("robe", config["evaluate"]["main_variant"])
    # One-action rows only: a multi-step rollout is not one action to replay.
    groups = [
        g
        for g in eval_groups(config)
        if (not parse_group(g)[0].robe_row or g == main) and not parse_group(g)[0].bound
    ]
    dist = example_distribution(config)
    return [
        f"results/eval/{g}/{dist}/shard-{k}.parquet"
        for g in groups
        for k in range(group_shards(config, g))
    ]


def scene_files(config: dict, distribution: str) -> list[str]:
    """The settled-scenes files of one distribution's evaluation shards."""
    n = config["evaluate"]["shards"]
    return [f"results/scenes/{distribution}/shard-{k}.npz" for k in range(n)]
