# Which data should the coverage head learn from, and does a ranking loss help it order the
# pulls of a scene? The shipped model (the default run's gnn2d_bed, read in) is the trunk;
# one head learns from the trunk's own training data (its train split, the kept epoch by its
# validation split), one from four random training shards the trunk never saw (200 samples,
# numbered after the trunk's), one from those with the ranking loss beside the
# cross-entropy (rank_weight); and two on the trunk's data that do not see where a point
# lies on the bed (place: false), with 8 and 16 neighbours; and two on a mixture the trunk
# never saw, the four training shards and four combo shards (numbered after the held-out
# one the metrics read), with and without place. Each head's metrics.json
# holds its cross-entropy, expected-F1 error and its order of the four pulls of each settled
# scene, beside the trunk's hard figures, on the trunk's test split and on combo. No
# planning: this chooses the head's data, the protocol (protocol.yaml) confirms. On top of
# the default configuration:
#   snakemake results/models/cov_trunkdata/metrics.json results/models/cov_heldout/metrics.json \
#     results/models/cov_rank/metrics.json results/models/cov_noplace/metrics.json \
#     results/models/cov_noplace_k16/metrics.json results/models/cov_mix/metrics.json \
#     results/models/cov_mix_noplace/metrics.json \
#     --cores 2 --configfile config/config.yaml experiments/coverage_model/heads.yaml
# Findings: experiments/coverage_model/README.md.
data:
  shards: {training: 10, body: 0, pose: 0, blanket: 0, combo: 1}
models:
  gnn2d_bed_shipped: {file: examples/models/gnn2d_bed-526436522a76.pt}
  cov_trunkdata: {coverage_of: gnn2d_bed_shipped}
  cov_heldout: {coverage_of: gnn2d_bed_shipped, coverage_shards: 4}
  cov_rank: {coverage_of: gnn2d_bed_shipped, coverage_shards: 4, rank_weight: 1.0}
  cov_noplace: {coverage_of: gnn2d_bed_shipped, place: false}
  cov_noplace_k16: {coverage_of: gnn2d_bed_shipped, place: false, neighbours: 16}
  cov_mix: {coverage_of: gnn2d_bed_shipped, coverage_shards: {training: 4, combo: 4}}
  cov_mix_noplace: {coverage_of: gnn2d_bed_shipped, coverage_shards: {training: 4, combo: 4}, place: false}
evaluate:
  methods: [robe, geometric]
  readings: [fscore-warm]
  distributions: [training, combo]
  variants: [gnn2d_bed_shipped]
  variant_distributions: [training, combo]
  main_variant: gnn2d_bed_shipped
