# Candidates scored over jittered copies, with the earlier shipped model: the main planner
# against the same with every candidate scored as the mean predicted objective of itself and
# 3 copies moved by Gaussian offsets of 3 cm, on the same 50 paired scenes as margin.yaml. On
# top of the default configuration at config/full.yaml's sizes:
#   snakemake --cores 2 results/tables/table1.md --configfile config/full.yaml experiments/guards/jitter.yaml
# Findings: experiments/guards/README.md.
models:
  shipped: {file: examples/models/gnn2d-3075fdcc8361.pt}
evaluate:
  methods: [robe, geometric]
  variants: [shipped]
  main_variant: shipped
  readings: [fscore-warm, fscore-warm-jitter0.03]
  distributions: [training, combo]
  variant_distributions: [training, combo]
  shards: 5
