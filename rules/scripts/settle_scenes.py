"""Snakemake adapter: settle one evaluation shard's scenes once, for every method."""

import logging

from robe.evaluation.scenes import settle_shard

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
settle_shard(
    snakemake.wildcards.distribution,
    int(snakemake.wildcards.shard),
    int(snakemake.params.rollouts),
    snakemake.output.scenes,
    snakemake.output.sidecar,
    base_seed=int(snakemake.params.seed),
    sim=dict(snakemake.params.sim),
)
