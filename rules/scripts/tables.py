"""Snakemake adapter: Tables I and II, paired differences, diagnostics and the F1 figure."""

import logging
from pathlib import Path

from robe.evaluation.figures import figure_f1_by_method, figure_f1_by_steps
from robe.evaluation.records import load_records
from robe.evaluation.tables import write_tables

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
records = load_records(list(snakemake.input))
main, planner = snakemake.params.main_variant, snakemake.params.main_planner
written = write_tables(
    records,
    main,
    Path(snakemake.output.table1).parent,
    seed=int(snakemake.params.seed),
    main_planner=planner,
)
figure_f1_by_method(records, main, snakemake.output.figure, main_planner=planner)
figure_f1_by_steps(records, snakemake.output.steps)
logging.info("%d rollouts -> %s", len(records), ", ".join(sorted(written)))
