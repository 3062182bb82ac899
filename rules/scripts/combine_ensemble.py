"""Snakemake adapter: combine an ensemble's members into one calibrated model file."""

import logging
from pathlib import Path

from robe.workflow.combine_ensemble import combine_ensemble
from robe.workflow.tracking import TrackingConfig

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
combine_ensemble(
    snakemake.wildcards.variant,
    list(snakemake.input.members),
    snakemake.input.manifest,
    {Path(p).parent.name: p for p in snakemake.input.heldout},  # distribution -> manifest
    TrackingConfig(**snakemake.params.tracking),
    snakemake.output.model,
    snakemake.output.run,
    snakemake.output.metrics,
)
