"""Snakemake adapter: the comparison protocol's table (recipes by their seeds' mean)."""

import logging

from robe.evaluation.protocol import write_protocol
from robe.evaluation.records import load_records

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
protocol = snakemake.params.protocol
write_protocol(
    load_records(list(snakemake.input)),
    protocol["recipes"],
    protocol["reference"],
    snakemake.params.main_variant,
    snakemake.params.main_planner,
    snakemake.output.table,
    snakemake.output.csv,
    seed=int(snakemake.params.seed),
    planners=protocol.get("planners") or {},
)
