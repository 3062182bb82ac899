# The bed-aware model on the paper's protocol, confirmed as the main row (docs/model.md,
# "The main row: gnn2d_bed on every distribution"). gnn2d_bed is config/bed.yaml's: the default's gnn2d
# (the same 500 training samples, settings and seed) whose nodes also see their signed
# distance to the mattress's edges. Here it plans on 50 paired scenes of every distribution
# against geometric, the size an adopted main row is decided at. Run on top of the default
# configuration:
#   snakemake results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml config/bed_main.yaml
models:
  gnn2d_bed: {mode: 2d, features: relative, bed: true}
evaluate:
  methods: [robe, geometric]
  readings: [fscore-warm]
  main_variant: gnn2d_bed
  variants: [gnn2d_bed]
  distributions: [training, body, pose, blanket, combo]
  rollouts_per_shard: {training: 50, body: 50, pose: 50, blanket: 50, combo: 50}
