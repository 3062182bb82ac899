"""Snakemake adapter: settle the ranking measurement's scenes of one distribution."""

import logging

from robe.evaluation.scenes import settle_shard

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
params = snakemake.params.ranking
settle_shard(
    snakemake.wildcards.distribution,
    0,
    int(params["scenes"]),
    snakemake.output.scenes,
    snakemake.output.sidecar,
    base_seed=int(params["base_seed"]),
    sim=dict(params["sim"]),
    stream="ranking",
)
