# The closed loop (up to three actions, docs/beyond.md) with the earlier shipped model (examples/models) and the main
# planner, beside single-step RoBE and the geometric rule, on training and combo.
# On top of the default configuration at config/full.yaml's sizes (no data, no training):
#
#   snakemake --cores 2 results/tables/table1.md --configfile config/full.yaml config/closed_loop.yaml
#
# 50 paired scenes per distribution (5 shards x 10, each target five times; the scenes of
# config/shipped.yaml on these two distributions).
models:
  shipped: {file: examples/models/gnn2d-3075fdcc8361.pt}
evaluate:
  methods: [robe, robe_multi, geometric]
  variants: [shipped]
  main_variant: shipped
  readings: [fscore-warm]
  distributions: [training, combo]
  variant_distributions: [training, combo]
  shards: 5
