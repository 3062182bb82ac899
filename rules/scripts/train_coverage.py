"""Snakemake adapter: train one coverage variant's head on its trunk and log it to MLflow."""

import logging
from pathlib import Path

import torch

from robe.workflow.tracking import TrackingConfig
from robe.workflow.train_coverage import CoverageParams, train_coverage

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
torch.set_num_threads(snakemake.threads)
train_coverage(
    CoverageParams.from_spec(snakemake.wildcards.variant, dict(snakemake.params.spec)),
    snakemake.input.trunk,
    snakemake.input.manifest,
    {Path(p).parent.name: p for p in snakemake.input.heldout},  # distribution -> manifest
    TrackingConfig(**snakemake.params.tracking),
    snakemake.output.model,
    snakemake.output.run,
    snakemake.output.metrics,
)
