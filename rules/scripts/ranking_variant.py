"""Snakemake adapter: rank one model on one distribution's scenes; log it to its run."""

import logging

from robe.evaluation.ranking import RankingParams
from robe.workflow.ranking import rank_tracked
from robe.workflow.tracking import TrackingConfig

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
rank_tracked(
    RankingParams(**snakemake.params.ranking),
    snakemake.input.model,
    snakemake.input.run,
    snakemake.input.scenes,
    snakemake.input.fixed,
    snakemake.output[0],
    TrackingConfig(**snakemake.params.tracking),
    seed=int(snakemake.params.seed),
)
