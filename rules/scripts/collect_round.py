"""Snakemake adapter: one shard of an aggregation round (the planner's own actions)."""

import logging

from robe.data.aggregate import RoundParams
from robe.workflow.aggregate import collect_round_tracked
from robe.workflow.tracking import TrackingConfig

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
params = RoundParams(
    round=int(snakemake.params.round),
    shard=int(snakemake.wildcards.shard),
    scenes=int(snakemake.params.scenes),
    actions_per_scene=int(snakemake.params.actions_per_scene),
    planner=snakemake.params.planner,
    base_seed=int(snakemake.params.seed),
    action_space=snakemake.params.action_space,
    plan=dict(snakemake.params.plan),
    sim=dict(snakemake.params.sim),
    distribution=snakemake.params.distribution,
)
collect_round_tracked(
    params,
    snakemake.wildcards.variant,
    snakemake.input.model,
    snakemake.input.run,
    TrackingConfig(**snakemake.params.tracking),
    snakemake.output.npz,
    snakemake.output.meta,
)
