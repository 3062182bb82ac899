"""Snakemake adapter: train one model variant and log it to MLflow."""

import logging
from pathlib import Path

from robe.workflow.tracking import TrackingConfig
from robe.workflow.train_model import VariantParams, train_variant

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
params = VariantParams.from_config(
    snakemake.wildcards.variant,
    dict(snakemake.params.variant),
    {**snakemake.params.train, "threads": snakemake.threads},
    dict(snakemake.params.graph),
)
train_variant(
    params,
    snakemake.input.manifest,
    {Path(p).parent.name: p for p in snakemake.input.heldout},  # distribution -> manifest
    TrackingConfig(**snakemake.params.tracking),
    snakemake.output.model,
    snakemake.output.run,
    snakemake.output.metrics,
)
