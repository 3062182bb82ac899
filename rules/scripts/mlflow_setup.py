"""Snakemake adapter: create the MLflow store and experiment before any job logs to it."""

import logging

from robe.workflow.tracking import TrackingConfig, setup_store

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
exp_id = setup_store(TrackingConfig(**snakemake.params.tracking), snakemake.output[0])
logging.info("experiment %s ready", exp_id)
