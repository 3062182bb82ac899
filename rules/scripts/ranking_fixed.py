"""Snakemake adapter: simulate the fixed actions of one distribution's ranking scenes."""

import logging

from robe.evaluation.ranking import RankingParams, simulate_fixed

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
simulate_fixed(
    RankingParams(**snakemake.params.ranking), snakemake.input.scenes, snakemake.output[0]
)
