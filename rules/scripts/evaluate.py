"""Snakemake adapter: evaluate one group of methods on one shard of one distribution."""

import logging
from pathlib import Path

from robe.evaluation.rollouts import EvalParams, MethodSpec
from robe.workflow.evaluate import evaluate_tracked
from robe.workflow.tracking import TrackingConfig

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
params = EvalParams(
    group=snakemake.wildcards.group,
    methods=tuple(MethodSpec(**m) for m in snakemake.params.methods),
    distribution=snakemake.wildcards.distribution,
    shard=int(snakemake.wildcards.shard),
    rollouts=int(snakemake.params.rollouts),
    base_seed=int(snakemake.params.seed),
    action_space=snakemake.params.action_space,
    plan=dict(snakemake.params.plan),
    sim=dict(snakemake.params.sim),
    multistep=dict(snakemake.params.multistep),
    diagnostics=dict(snakemake.params.diagnostics),
)
inputs = snakemake.input
evaluate_tracked(
    params,
    TrackingConfig(**snakemake.params.tracking),
    snakemake.output[0],
    model_path=inputs.get("model"),
    policies={Path(p).parent.name: p for p in inputs.get("policies", [])},
    parent_run=inputs.get("run"),
    scenes=inputs.scenes,
)
