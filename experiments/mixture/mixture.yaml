# One displacement model for every distribution: the main row's recipe (gnn2d_bed) trained on
# an equal budget of 500 samples, half training draws and half combo draws (5 random
# training and 5 combo shards numbered after the default's, which neither the default's
# model nor its held-out sets used), with three seeds; and the main row itself with three
# seeds (the shipped model, the default's seed 0, and seeds 1 and 2 of its recipe on its
# data), so that the reference is a mean of trainings too. The protocol of
# experiments/coverage_model/protocol.yaml (50 training and 100 combo scenes of scene
# stream 2, paired with geometric) judges each recipe's three-seed mean against the main
# row's. On top of the default configuration and that overlay:
#   snakemake results/tables/protocol.md --cores 2 --configfile config/config.yaml \
#     experiments/coverage_model/protocol.yaml experiments/mixture/mixture.yaml
# Findings: experiments/mixture/README.md.
models:
  main_s1: {recipe: gnn2d_bed, seed: 1}
  main_s2: {recipe: gnn2d_bed, seed: 2}
  mix_s0: {recipe: gnn2d_bed, shards_of: {training: 5, combo: 5}, seed: 0}
  mix_s1: {recipe: gnn2d_bed, shards_of: {training: 5, combo: 5}, seed: 1}
  mix_s2: {recipe: gnn2d_bed, shards_of: {training: 5, combo: 5}, seed: 2}
evaluate:
  variants: [gnn2d_bed_shipped, main_s1, main_s2, cov_s0, cov_s1, cov_s2, mix_s0, mix_s1, mix_s2]
  protocol:
    recipes:
      shipped: [gnn2d_bed_shipped]
      main: [gnn2d_bed_shipped, main_s1, main_s2]
      coverage: [cov_s0, cov_s1, cov_s2]
      mixture: [mix_s0, mix_s1, mix_s2]
    reference: main
