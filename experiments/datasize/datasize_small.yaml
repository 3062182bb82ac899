# What random data alone buys, and what 60 epochs instead of 20 change, at the size of
# aggregate_small.yaml (on top of aggregate.yaml and it): models of 100, 400 and 960 random
# samples, of the base's and the control's shards, and of the second round's dataset, all
# trained 60 epochs:
#   snakemake --cores 2 results/ablation/ablation.md --configfile config/full.yaml experiments/aggregate/aggregate.yaml \
#       experiments/aggregate/aggregate_small.yaml experiments/datasize/datasize_small.yaml
# Findings: experiments/datasize/README.md.
models:
  gnn2d_n100_e60: {recipe: gnn2d, train_samples: 100, epochs: 60}
  gnn2d_n400_e60: {recipe: gnn2d, train_samples: 400, epochs: 60}
  gnn2d_e60: {recipe: gnn2d, epochs: 60}
  gnn2d_n1216_e60: {recipe: gnn2d, extra_shards: 8, epochs: 60}
  gnn2d_r2_e60: {recipe: gnn2d, data_of: gnn2d_r2, epochs: 60}
evaluate:
  variants: [gnn2d, gnn2d_r2, gnn2d_random, shipped, gnn2d_n100_e60, gnn2d_n400_e60, gnn2d_e60,
             gnn2d_n1216_e60, gnn2d_r2_e60]
