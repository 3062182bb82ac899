# The planner's objective readings judged by their ceiling (docs/planning.md, "Choosing the
# objective").
# On top of the default configuration at config/full.yaml's sizes; plans with the earlier shipped model (examples/models) (no data, no training):
#
#   snakemake --cores 2 results/tables/readings.md --configfile config/full.yaml config/objective.yaml
#
# 20 paired scenes per distribution (2 shards x 10, each target twice) on training and combo
# for the model-planned rows; the ceilings (CMA-ES over the simulator itself, 6 iterations x 8
# = 48 simulated candidates per scene, the planner's start and reading) on the first 10.
models:
  shipped: {file: examples/models/gnn2d-3075fdcc8361.pt}
evaluate:
  methods: [robe, geometric, ceiling]
  variants: [shipped]
  main_variant: shipped
  readings: [reference, paper, fscore, fscore-warm]
  distributions: [training, combo]
  shards: 2
  ceiling:
    readings: [reference, fscore, fscore-warm]
    distributions: [training, combo]
    shards: 1
    iterations: 6
    population: 8
