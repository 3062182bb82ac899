"""Snakemake adapter: collect one of a variant's own shards, a share of its pulls near the
geometric rule's action (models.<v>.near_rule). The rule comes from the baselines and is
passed in, so that the random shards' code hash does not follow the baseline's code."""

import logging

from robe.baselines.geometric import geometric_action
from robe.data.collect import collect_shard, job_params


def rule(pose, cloud, target):
    """The geometric baseline's action, where the near pulls are drawn."""
    return geometric_action(pose, cloud, target).action


logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
params = job_params(snakemake.wildcards, snakemake.params, **snakemake.params.near)
collect_shard(params, snakemake.output.npz, snakemake.output.meta, rule=rule)
