# The planner's objective readings judged by their ceiling, with the earlier shipped model
# (no data, no training): four readings on 20 paired scenes per distribution on training and
# combo, the ceilings (CMA-ES over the simulator itself, 6 iterations x 8) on the first 10.
# On top of the default configuration at config/full.yaml's sizes:
#   snakemake --cores 2 results/tables/readings.md --configfile config/full.yaml experiments/objective/objective.yaml
# Findings: experiments/objective/README.md.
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
