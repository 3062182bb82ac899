# Does planning on expected coverage stop the search from exploiting the hard 5 cm test? The
# shipped model (the default run's gnn2d_bed, read in: no data, no training) plans with the
# main planner and with -expected<s> (each predicted node's position off by a Gaussian error
# of s m per coordinate) for two s derived from its per-node error on its test split
# (README), paired with geometric, on 60 training and 100 combo scenes of a scene stream of
# their own (evaluate.scene_seed: no training nor earlier choice saw them). On top of the
# default configuration:
#   snakemake results/tables/differences.md results/tables/diagnostics.md --cores 2 \
#     --configfile config/config.yaml experiments/expected_coverage/expected.yaml
# Findings: experiments/expected_coverage/README.md.
models:
  gnn2d_bed_shipped: {file: examples/models/gnn2d_bed-526436522a76.pt}
evaluate:
  methods: [robe, geometric]
  readings: [fscore-warm, fscore-warm-expected0.08, fscore-warm-expected0.035]
  distributions: [training, combo]
  variants: [gnn2d_bed_shipped]
  variant_distributions: [training, combo]
  main_variant: gnn2d_bed_shipped
  shards: 2
  rollouts_per_shard: {training: 30, combo: 50}
  row_rollouts: {readings: null, variants: null}
  scene_seed: 1
