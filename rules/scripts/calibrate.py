"""Snakemake adapter: calibrate a variant's predicted F1 on its planned-and-simulated records."""

import logging

from robe.evaluation.protocol import calibrate
from robe.evaluation.records import load_records

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
cal = calibrate(
    load_records(list(snakemake.input)), snakemake.wildcards.variant, snakemake.params.planner
)
cal.save(snakemake.output[0])
logging.info(
    "%s: shift %+.3f, half width %.3f (%s)", cal.planner, cal.shift, cal.half_width, cal.source
)
