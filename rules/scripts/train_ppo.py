"""Snakemake adapter: train the PPO policy of one target."""

import logging

from robe.workflow.tracking import TrackingConfig
from robe.workflow.train_ppo import train_ppo

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
train_ppo(
    snakemake.wildcards.target,
    dict(snakemake.params.ppo),
    TrackingConfig(**snakemake.params.tracking),
    snakemake.output.policy,
    snakemake.output.run,
    sim=dict(snakemake.params.sim),
)
