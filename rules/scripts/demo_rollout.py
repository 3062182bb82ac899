"""Snakemake adapter: simulate the configured demo rollout."""

import logging

from robe.sim.rollout import RolloutRequest, simulate_to_file

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
request = RolloutRequest(
    distribution=snakemake.params.distribution,
    seed=int(snakemake.params.seed),
    action=tuple(float(v) for v in snakemake.params.action),
    sim=dict(snakemake.params.sim),
)
simulate_to_file(request, snakemake.output.npz, snakemake.output.png)
