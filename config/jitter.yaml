# Candidates scored over jittered copies (docs/planning.md, "Margin, trust region and
# jitter").
# On top of the default configuration at config/full.yaml's sizes; plans with the earlier shipped model (examples/models) (no data, no training):
#
#   snakemake --cores 2 results/tables/table1.md --configfile config/full.yaml config/jitter.yaml
#
# The main planner (F-score from the geometric action) against the same with every
# candidate scored as the mean predicted objective of itself and 3 copies moved by Gaussian
# offsets of 3 cm on each coordinate (the same offsets for every candidate of a plan): the
# search then prefers actions whose neighbourhood the model also rates, not isolated peaks
# of its error. The same 50 paired scenes per distribution as config/margin.yaml.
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
