"""Snakemake adapter: a model variant read from a file instead of trained."""

import logging
from pathlib import Path

from robe.workflow.import_model import import_model
from robe.workflow.tracking import TrackingConfig

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
import_model(
    snakemake.wildcards.variant,
    snakemake.input.model,
    TrackingConfig(**snakemake.params.tracking),
    snakemake.output.model,
    snakemake.output.run,
    snakemake.output.metrics,
    heldout={Path(p).parent.name: p for p in snakemake.input.heldout},  # distribution -> manifest
)
