# Does the coverage model plan better than the main row? The protocol: three trainings of
# the coverage head (seeds 0, 1, 2) on the shipped model's predictions, learning from four
# random training and four combo shards the trunk never saw (heads.yaml chose that data:
# the least regret among each scene's pulls on the test split and on combo), against the
# shipped model (the default run's gnn2d_bed, read in) planned with the main planner, paired
# with geometric, on 50 training and 100 combo scenes of a scene stream that no training
# nor earlier choice used (evaluate.scene_seed: 2). The protocol's table gives the heads'
# mean per scene against geometric and the main row, each seed's figure beside it. On top
# of the default configuration:
#   snakemake results/tables/protocol.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml experiments/coverage_model/protocol.yaml
# Findings: experiments/coverage_model/README.md.
data:
  shards: {training: 10, body: 0, pose: 0, blanket: 0, combo: 1}
models:
  gnn2d_bed_shipped: {file: examples/models/gnn2d_bed-526436522a76.pt}
  cov_s0: {coverage_of: gnn2d_bed_shipped, coverage_shards: {training: 4, combo: 4}, seed: 0}
  cov_s1: {coverage_of: gnn2d_bed_shipped, coverage_shards: {training: 4, combo: 4}, seed: 1}
  cov_s2: {coverage_of: gnn2d_bed_shipped, coverage_shards: {training: 4, combo: 4}, seed: 2}
evaluate:
  methods: [robe, geometric]
  readings: [fscore-warm]
  distributions: [training, combo]
  variants: [gnn2d_bed_shipped, cov_s0, cov_s1, cov_s2]
  variant_distributions: [training, combo]
  main_variant: gnn2d_bed_shipped
  shards: 2
  variant_shards: 2
  rollouts_per_shard: {training: 25, combo: 50}
  row_rollouts: {readings: null, variants: null}
  scene_seed: 2
  protocol:
    recipes:
      main: [gnn2d_bed_shipped]
      coverage: [cov_s0, cov_s1, cov_s2]
    reference: main
