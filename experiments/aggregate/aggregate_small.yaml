# The aggregation experiment at the smallest size that measures the planned-action bias, on
# top of aggregate.yaml (the same data, rounds and control): the main planner on 20 training
# and 20 combo scenes, the base also with grasps on the cloth and its headroom on the first 10
# of each; 20 epochs for the four trained models:
#   snakemake --cores 2 results/ablation/ablation.md \
#       --configfile config/full.yaml experiments/aggregate/aggregate.yaml experiments/aggregate/aggregate_small.yaml
# Findings: experiments/aggregate/README.md.
train:
  epochs: 20
evaluate:
  methods: [robe, geometric, headroom]
  variants: [gnn2d, gnn2d_r2, gnn2d_random, shipped]
  readings: [fscore-warm, fscore-warm-cloth]
  distributions: [training, combo]
  shards: 2
  variant_shards: 2
  headroom:
    readings: [fscore-warm]
    distributions: [training, combo]
    shards: 1
