"""Snakemake adapter: the grid of example rollouts (re-simulated from the records)."""

import logging

from robe.examples import figure_examples
from robe.tables import load_records

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
figure_examples(load_records(list(snakemake.input)), snakemake.params.main_variant,
                snakemake.output[0], distribution=snakemake.params.distribution,
                sim=dict(snakemake.params.sim))
