"""Snakemake adapter: train the PPO policy of one target (in the simulator or on the model)."""

import logging
from pathlib import Path

from robe.workflow.tracking import TrackingConfig
from robe.workflow.train_ppo import train_ppo

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
train_ppo(
    snakemake.wildcards.target,
    dict(snakemake.params.ppo),
    TrackingConfig(**snakemake.params.tracking),
    snakemake.output.policy,
    snakemake.output.run,
    env=Path(snakemake.output.policy).parent.parent.name,  # results/ppo/{env}/{target}/
    sim=dict(snakemake.params.sim),
    model_path=snakemake.input.get("model"),
    manifest=snakemake.input.get("manifest"),
    outcomes=snakemake.input.get("outcomes"),
)
