"""Snakemake adapter: train the PPO policy of one target."""

import logging

from robe.workflow.jobs import train_ppo
from robe.workflow.tracking import TrackingConfig

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
train_ppo(
    snakemake.wildcards.target,
    dict(snakemake.params.ppo),
    TrackingConfig(**snakemake.params.tracking),
    snakemake.output.policy,
    snakemake.output.run,
    sim=dict(snakemake.params.sim),
)
