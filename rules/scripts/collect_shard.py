"""Snakemake adapter: collect one shard of random pick-and-places."""

import logging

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
)
collect_shard(params, snakemake.output.npz, snakemake.output.meta)
