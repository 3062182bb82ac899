# The main planner with the earlier shipped model (examples/models) against the geometric
# rule on 50 paired scenes of all five distributions (no data, no training). On top of the
# default configuration at config/full.yaml's sizes:
#   snakemake --cores 2 results/tables/table1.md --configfile config/full.yaml experiments/shipped/shipped.yaml
# Findings: experiments/shipped/README.md.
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
