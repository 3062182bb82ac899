# On-policy data aggregation: two rounds of the planner's own actions, their equal-budget
# random control and two random data sizes, beside the earlier shipped model (one pull per
# scene). Every settled scene serves 4 random pulls; the base gnn2d trains on 30 shards; the
# main planner is the F-score from the geometric action, the base is also planned with the
# other readings and its headroom measured. On top of the default configuration at
# config/full.yaml's sizes:
#   snakemake --cores 2 results/ablation/ablation.md results/tables/readings.md \
#       --configfile config/full.yaml experiments/aggregate/aggregate.yaml
# Findings: experiments/aggregate/README.md.
data:
  samples_per_shard: 40
  actions_per_scene: 4
  shards: {training: 30, body: 2, pose: 2, blanket: 2, combo: 2}
models:
  gnn2d_n100: {recipe: gnn2d, train_samples: 100}
  gnn2d_n400: {recipe: gnn2d, train_samples: 400}
  shipped: {file: examples/models/gnn2d-3075fdcc8361.pt, heldout: true}
aggregation:
  rounds: 2
  base: gnn2d
  shards: 4
  scenes_per_shard: 10
  actions_per_scene: 4
  control_shards: 8
evaluate:
  methods: [robe, geometric, headroom]
  variants: [gnn2d, gnn2d_r1, gnn2d_r2, gnn2d_random, gnn2d_n400, gnn2d_n100, shipped]
  main_variant: gnn2d
  readings: [fscore-warm, fscore, reference, reference-cloth, fscore-warm-margin10]
  distributions: [training, blanket, combo]
  variant_distributions: [training, blanket, combo]
  shards: 2
  variant_shards: 2
  headroom:
    readings: [fscore-warm]
    distributions: [training, blanket, combo]
    shards: 2
