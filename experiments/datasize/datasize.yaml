# What random data alone buys: on top of aggregate.yaml, a model trained on 90 random shards
# (the base's 30 and 60 more) beside the base and the 100 / 400 prefixes:
#   snakemake --cores 2 results/ablation/ablation.md --configfile config/full.yaml experiments/aggregate/aggregate.yaml \
#       experiments/datasize/datasize.yaml
# Findings: experiments/datasize/README.md.
models:
  gnn2d_n2880: {recipe: gnn2d, extra_shards: 60}
evaluate:
  variants: [gnn2d, gnn2d_r1, gnn2d_r2, gnn2d_random, gnn2d_n400, gnn2d_n100, shipped, gnn2d_n2880]
