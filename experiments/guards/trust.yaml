# A trust region around the geometric rule's action, with the earlier shipped model: the
# main planner searching the whole action space, and within r = 0.05, 0.1 and 0.2 m of the
# rule's action, on the same 50 paired scenes of training and combo as margin.yaml. On top of
# the default configuration at config/full.yaml's sizes:
#   snakemake --cores 2 results/tables/table1.md --configfile config/full.yaml experiments/guards/trust.yaml
# Findings: experiments/guards/README.md.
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
