# What random data alone buys (docs/data.md, "What data size, training
# length and pulls per scene measured"): on top of
# config/aggregate.yaml, a model trained on 3,600 random samples (90 shards: the base's 30
# and 60 more, 2,880 in its training split) beside the base's 960 and the 100 / 400 prefixes.
#
#   snakemake --cores 2 results/ablation/ablation.md --configfile config/full.yaml config/aggregate.yaml \
#       config/datasize.yaml
models:
  gnn2d_n2880: {mode: 2d, features: relative, extra_shards: 60}
evaluate:
  variants: [gnn2d, gnn2d_r1, gnn2d_r2, gnn2d_random, gnn2d_n400, gnn2d_n100, shipped, gnn2d_n2880]
