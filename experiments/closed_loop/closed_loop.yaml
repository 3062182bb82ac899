# The closed loop (up to three actions) with the earlier shipped model and the main planner,
# beside single-step RoBE and the geometric rule, on 50 paired scenes of training and combo
# (shipped.yaml's scenes there; no data, no training). On top of the default configuration
# at config/full.yaml's sizes:
#   snakemake --cores 2 results/tables/table1.md --configfile config/full.yaml experiments/closed_loop/closed_loop.yaml
# Findings: experiments/closed_loop/README.md.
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
