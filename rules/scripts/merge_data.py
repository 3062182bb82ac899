"""Snakemake adapter: check the shards of one distribution, write manifest and statistics."""

import logging

from robe.data.dataset import GraphSettings, SplitSettings, merge

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
manifest = merge(
    list(snakemake.input.npz),
    list(snakemake.input.meta),
    snakemake.output.manifest,
    snakemake.output.stats,
    split=SplitSettings(**snakemake.params.split),
    graph=GraphSettings(**snakemake.params.graph),
)
logging.info("merged %d samples from %d shards", manifest["samples"], len(manifest["shards"]))
