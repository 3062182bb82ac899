# The beyond-one-action comparison at laptop size, layered on config/beyond.yaml (about
# 3.4 core-hours, 1.7 h on 2 cores; docs/beyond.md quotes its figures):
#   snakemake results/tables/table1.md results/models/gnn2d_ens/model.pt --cores 2 \
#     --configfile config/full.yaml config/beyond.yaml config/beyond_small.yaml
# It keeps the default configuration's models, planner and scenes, with less of them:
# 400 training samples (8 shards; the held-out distributions keep one shard each), the
# RoBE rows only (single-step gnn2d; the five-member ensemble planned with the members'
# mean and with mean - 1 x spread; the closed loop on gnn2d), the reference objective, and
# 20 paired scenes per distribution (two shards of ten).
data:
  shards: {training: 8}
evaluate:
  methods: [robe, robe_multi]
  variants: [gnn2d, gnn2d_ens]
  variant_distributions: [training, body, pose, blanket, combo]
  readings: [reference]
  shards: 2
  variant_shards: 2
