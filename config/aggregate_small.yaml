# The aggregation experiment at the smallest size that measures the planned-action bias,
# on top of config/aggregate.yaml (the same data, rounds and control):
#
#   snakemake --cores 2 results/ablation/ablation.md \
#       --configfile config/full.yaml config/aggregate.yaml config/aggregate_small.yaml
#
# Two rounds (160 planned samples from 40 fresh scenes each) against their equal-budget
# control (320 more random samples), planned with the main planner on 20 training and 20
# combo scenes (gnn2d_r1 is measured by the second round's own plans on fresh scenes);
# the base also with grasps on the cloth, and its headroom (8 best distinct candidates
# simulated) on the first 10 of each; shipped (one pull per scene) beside gnn2d (four).
# 20 epochs instead of the default's 60 for the four trained models (base, rounds, control),
# so that the rounds fit in an afternoon on 2 cores (16 s per epoch on 960 graphs here,
# idle); the earlier shipped model (60 epochs) is therefore no like-for-like baseline of gnn2d.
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
