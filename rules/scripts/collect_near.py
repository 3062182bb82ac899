"""Snakemake adapter: collect one of a variant's own shards, a share of its pulls near the
geometric rule's action (models.<v>.near_rule). The rule comes from the baselines and is
passed in, so that the random shards' code hash does not follow the baseline's code."""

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
    **dict(snakemake.params.near),
)


def rule(pose, cloud, target):
    """The geometric baseline's action, where the near pulls are drawn."""
    return geometric_action(pose, cloud, target).action


collect_shard(params, snakemake.output.npz, snakemake.output.meta, rule=rule)
