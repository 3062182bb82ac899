"""Snakemake adapter: the planner readings judged by their ceiling (results/tables/readings)."""

import logging

from robe.evaluation.readings import write_readings
from robe.evaluation.records import load_records

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
records = load_records(list(snakemake.input))
long = write_readings(
    records,
    snakemake.params.main_variant,
    snakemake.output.table,
    snakemake.output.csv,
    main_planner=snakemake.params.main_planner,
    seed=int(snakemake.params.seed),
)
logging.info("%d rollouts -> %d rows", len(records), len(long))
