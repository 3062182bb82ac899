"""Snakemake adapter: the model ablation table."""

import logging

from robe.evaluation.ablation import write_ablation

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
long = write_ablation(
    list(snakemake.input.metrics),
    list(snakemake.input.records),
    snakemake.params.baseline,
    snakemake.output.md,
    snakemake.output.csv,
    seed=int(snakemake.params.seed),
    planner=snakemake.params.planner,
)
logging.info("%d ablation rows", len(long))
