# The warm start's acceptance margin (docs/planning.md, "Margin, trust region and jitter").
# On top of the default configuration at config/full.yaml's sizes; plans with the earlier shipped model (examples/models) (no data, no training):
#
#   snakemake --cores 2 results/tables/table1.md --configfile config/full.yaml config/margin.yaml
#
# The main planner (F-score from the geometric action) keeps the rule's action unless its
# best candidate is predicted better by m objective points (100 x F1): m = 0 (the default),
# 5 and 10, on the same search (same seed), so each row is either the m = 0 plan or the rule.
# 50 paired scenes per distribution (5 shards x 10, each target five times) on training and
# combo, the distributions where the plans were most over-rated.
models:
  shipped: {file: examples/models/gnn2d-3075fdcc8361.pt}
evaluate:
  methods: [robe, geometric]
  variants: [shipped]
  main_variant: shipped
  readings: [fscore-warm, fscore-warm-margin5, fscore-warm-margin10]
  distributions: [training, combo]
  variant_distributions: [training, combo]
  shards: 5
