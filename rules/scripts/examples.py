"""Snakemake adapter: the grid of example rollouts (re-simulated from the records)."""

import logging
from pathlib import Path

from robe.evaluation.examples import figure_examples
from robe.evaluation.records import load_records

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
figure_examples(
    load_records(list(snakemake.input.records)),
    snakemake.params.main_variant,
    snakemake.output[0],
    distribution=snakemake.params.distribution,
    sim=dict(snakemake.params.sim),
    main_planner=snakemake.params.main_planner,
    # shard -> its settled-scenes file (results/scenes/{distribution}/shard-{k}.npz)
    scenes={int(Path(p).stem.removeprefix("shard-")): p for p in snakemake.input.scenes},
)
