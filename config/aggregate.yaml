# Making the model learn where the planner goes (docs/data.md, "On-policy data aggregation").
# On top of the default configuration at config/full.yaml's sizes:
#
#   snakemake --cores 2 results/ablation/ablation.md results/tables/readings.md \
#       --configfile config/full.yaml config/aggregate.yaml
#
# Data: every settled scene serves 4 random pulls (forked, exact), 40 samples per shard.
# The base gnn2d trains on 30 shards (1,200 samples, 960 in its training split, as the
# default's); gnn2d_n100 / gnn2d_n400 on prefixes of that split (random data size);
# shipped is the default run's gnn2d (1,200 samples at one pull per scene), measured on this
# run's held-out sets (one pull per scene against four, at equal samples). Two aggregation
# rounds of 160 planned samples each (40 fresh scenes: the plan and the search's 3 next-best
# candidates) give gnn2d_r1 and gnn2d_r2; gnn2d_random, the equal-budget control, trains on
# the same random data plus 320 more random samples (8 more shards). The main planner is the
# F-score objective with the geometric warm start; the base model is also planned with the
# others (the reference objective, with grasps anywhere and on the cloth; a margin of 0.10
# F1 before leaving the rule), and its headroom measured.
data:
  samples_per_shard: 40
  actions_per_scene: 4
  shards: {training: 30, body: 2, pose: 2, blanket: 2, combo: 2}
models:
  gnn2d_n100: {mode: 2d, features: relative, train_samples: 100}
  gnn2d_n400: {mode: 2d, features: relative, train_samples: 400}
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
