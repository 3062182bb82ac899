"""Snakemake adapter: collect one shard of random pick-and-places."""

import logging

from robe.data.collect import collect_shard, job_params

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
collect_shard(
    job_params(snakemake.wildcards, snakemake.params), snakemake.output.npz, snakemake.output.meta
)
