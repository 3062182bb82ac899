# The warm start's acceptance margin, with the earlier shipped model (no data, no training):
# the main planner keeps the rule's action unless its best candidate is predicted better by
# m objective points (m = 0, 5, 10; the same search), on 50 paired scenes of training and
# combo. On top of the default configuration at config/full.yaml's sizes:
#   snakemake --cores 2 results/tables/table1.md --configfile config/full.yaml experiments/guards/margin.yaml
# Findings: experiments/guards/README.md.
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
