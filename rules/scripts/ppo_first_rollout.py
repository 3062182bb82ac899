"""Snakemake adapter: simulate the rollout every PPO policy collects before its first update."""

import logging

from robe.workflow.train_ppo import record_first_rollout

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
record_first_rollout(
    dict(snakemake.params.ppo), snakemake.output.outcomes, sim=dict(snakemake.params.sim)
)
