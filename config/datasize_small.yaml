# What random data alone buys, and what 60 epochs (the default's) instead of 20 change, at the
# size of config/aggregate_small.yaml (on top of config/aggregate.yaml and it: the same data,
# rounds and evaluation scenes):
#
#   snakemake --cores 2 results/ablation/ablation.md --configfile config/full.yaml config/aggregate.yaml \
#       config/aggregate_small.yaml config/datasize_small.yaml
#
# Every model here trains 60 epochs: on 100, 400 and 960 random samples (prefixes of the
# base's training split, four pulls per settled scene), on 1,216 (the base's and the
# control's 8 more shards), and on the second round's dataset (960 random + 320 planned,
# the same budget as 1,216). gnn2d_e60 against shipped (960 samples at one pull per scene,
# 60 epochs) compares one and four pulls per scene at the same size and training.
models:
  gnn2d_n100_e60: {mode: 2d, features: relative, train_samples: 100, epochs: 60}
  gnn2d_n400_e60: {mode: 2d, features: relative, train_samples: 400, epochs: 60}
  gnn2d_e60: {mode: 2d, features: relative, epochs: 60}
  gnn2d_n1216_e60: {mode: 2d, features: relative, extra_shards: 8, epochs: 60}
  gnn2d_r2_e60: {mode: 2d, features: relative, data_of: gnn2d_r2, epochs: 60}
evaluate:
  variants: [gnn2d, gnn2d_r2, gnn2d_random, shipped, gnn2d_n100_e60, gnn2d_n400_e60, gnn2d_e60,
             gnn2d_n1216_e60, gnn2d_r2_e60]
