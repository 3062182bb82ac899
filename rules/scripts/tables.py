"""Snakemake adapter: Tables I and II, paired differences and the F1 figure."""

import logging
from pathlib import Path

from robe.evaluation.figures import figure_f1_by_method
from robe.evaluation.records import load_records
from robe.evaluation.tables import write_tables

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
records = load_records(list(snakemake.input))
written = write_tables(
    records,
    snakemake.params.main_variant,
    Path(snakemake.output.table1).parent,
    seed=int(snakemake.params.seed),
)
figure_f1_by_method(records, snakemake.params.main_variant, snakemake.output.figure)
logging.info("%d rollouts -> %s", len(records), ", ".join(sorted(written)))
