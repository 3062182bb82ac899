"""Snakemake adapter: collect one shard of random pick-and-places (a share of them near the
geometric rule's action for a variant's own shards, rule collect_near)."""

import logging

from robe.baselines.geometric import geometric_action
from robe.data.collect import CollectParams, collect_shard

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
params = CollectParams(
    distribution=snakemake.wildcards.distribution,
    shard=int(snakemake.wildcards.shard),
    samples=int(snakemake.params.samples),
    base_seed=int(snakemake.params.seed),
    actions_per_scene=int(snakemake.params.actions_per_scene),
    max_retries=int(snakemake.params.max_retries),
    sim=dict(snakemake.params.sim),
    **dict(getattr(snakemake.params, "near", None) or {}),
)


def rule(pose, cloud, target):
    """The geometric baseline's action, where pulls near the rule are drawn."""
    return geometric_action(pose, cloud, target).action


collect_shard(params, snakemake.output.npz, snakemake.output.meta, rule=rule)
