# Does planning on expected coverage stop the search from exploiting the hard 5 cm test? The
# main row (gnn2d_bed) plans with the main planner and with -expected<s> (each predicted
# node's position off by a Gaussian error of s m per coordinate) for two s derived from the
# shipped model's per-node error (README), paired with geometric, on 60 training and 100
# combo scenes of a scene stream of their own (evaluate.scene_seed: no training nor earlier
# choice saw them; the model trains on the default's data). On top of the default
# configuration:
#   snakemake results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml experiments/expected_coverage/expected.yaml
# Findings: experiments/expected_coverage/README.md.
evaluate:
  methods: [robe, geometric]
  readings: [fscore-warm, fscore-warm-expected0.088, fscore-warm-expected0.034]
  distributions: [training, combo]
  variants: [gnn2d_bed]
  shards: 2
  rollouts_per_shard: {training: 30, combo: 50}
  row_rollouts: {readings: null, variants: null}
  scene_seed: 1
