"""Snakemake adapter: check the shards of one distribution, write its manifest."""

import logging

from robe.data.dataset import SplitSettings, merge

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
manifest = merge(
    list(snakemake.input.npz),
    list(snakemake.input.meta),
    snakemake.output.manifest,
    split=SplitSettings(**snakemake.params.split),
)
logging.info("merged %d samples from %d shards", manifest["samples"], len(manifest["shards"]))
