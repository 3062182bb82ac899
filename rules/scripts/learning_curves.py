"""Snakemake adapter: PPO learning curves (mean episode reward per update) of every policy."""

import logging
from pathlib import Path

from robe.evaluation.curves import figure_learning_curves

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
# results/ppo/{env}/{target}/policy.pt
policies = {(Path(p).parent.parent.name, Path(p).parent.name): p for p in snakemake.input}
figure_learning_curves(policies, snakemake.output[0])
logging.info("%d learning curves", len(policies))
