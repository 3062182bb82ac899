# The main planner with the earlier shipped model (examples/models) against the geometric rule on all five
# distributions (docs/planning.md, "Margin, trust region and jitter").
# On top of the default configuration at config/full.yaml's sizes (no data, no training):
#
#   snakemake --cores 2 results/tables/table1.md --configfile config/full.yaml config/shipped.yaml
#
# 50 paired scenes per distribution (5 shards x 10, each target five times; on training and
# combo the scenes of config/margin.yaml), planned with the default's main planner.
models:
  shipped: {file: examples/models/gnn2d-3075fdcc8361.pt}
evaluate:
  methods: [robe, geometric]
  variants: [shipped]
  main_variant: shipped
  readings: [fscore-warm]
  distributions: [training, body, pose, blanket, combo]
  variant_distributions: [training, body, pose, blanket, combo]
  shards: 5
