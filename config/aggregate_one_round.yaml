# The aggregation experiment at the smallest size that measures the planned-action bias,
# on top of config/aggregate.yaml (the same data and base model):
#
#   snakemake --cores 2 results/ablation/ablation.md \
#       --configfile config/aggregate.yaml config/aggregate_one_round.yaml
#
# One round (160 planned samples from 40 fresh scenes) against its equal-budget control
# (160 more random samples), planned with the main planner only on 20 training and 20 combo
# scenes: about 5 h of wall time on 2 cores instead of the full design's ~12.
aggregation:
  rounds: 1
  control_shards: 4
evaluate:
  methods: [robe, geometric]
  variants: [gnn2d, gnn2d_r1, gnn2d_random]
  readings: [fscore-warm]
  distributions: [training, combo]
  shards: 2
  variant_shards: 2
