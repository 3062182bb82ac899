# A trust region around the geometric rule's action (docs/planning.md, "Margin, trust region
# and jitter").
# On top of the default configuration at config/full.yaml's sizes; plans with the earlier shipped model (examples/models) (no data, no training):
#
#   snakemake --cores 2 results/tables/table1.md --configfile config/full.yaml config/trust.yaml
#
# The main planner (F-score from the geometric action) searching the whole action space,
# and the same searching only within r = 0.05, 0.1 and 0.2 m of the rule's action on each
# coordinate (CMA-ES's sigma0 is relative to that box, so the search is finer, not shorter).
# The same 50 paired scenes per distribution as config/margin.yaml (5 shards x 10, each
# target five times) on training and combo.
models:
  shipped: {file: examples/models/gnn2d-3075fdcc8361.pt}
evaluate:
  methods: [robe, geometric]
  variants: [shipped]
  main_variant: shipped
  readings: [fscore-warm, fscore-warm-trust0.05, fscore-warm-trust0.1, fscore-warm-trust0.2]
  distributions: [training, combo]
  variant_distributions: [training, combo]
  shards: 5
