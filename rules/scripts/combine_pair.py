"""Snakemake adapter: join a searcher and a chooser model into one file."""

import logging

from robe.model.pair import AMONG, WEIGHT
from robe.workflow.combine_pair import combine_pair
from robe.workflow.tracking import TrackingConfig

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
spec = snakemake.params.spec
combine_pair(
    snakemake.wildcards.variant,
    snakemake.input.searcher,
    snakemake.input.chooser,
    int(spec.get("choose_among", AMONG)),
    float(spec.get("choose_weight", WEIGHT)),
    TrackingConfig(**snakemake.params.tracking),
    snakemake.output.model,
    snakemake.output.run,
    snakemake.output.metrics,
)
