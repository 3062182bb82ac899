"""Snakemake adapter: the ranking table of every ranked model."""

import logging
from pathlib import Path

from robe.workflow.ranking import ranking_table

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
files = {
    v: [f for f in snakemake.input if Path(f).parent.name == v] for v in snakemake.params.variants
}
table = ranking_table(
    files, snakemake.output.md, snakemake.output.csv, seed=int(snakemake.params.seed)
)
logging.info("%d ranking rows", len(table))
