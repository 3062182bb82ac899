# The bed-aware model on the paper's protocol: gnn2d_bed (the default's gnn2d whose nodes
# also see their signed distance to the mattress's edges) as the main row on 50 paired
# scenes of every distribution against geometric. On top of the default configuration:
#   snakemake results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml experiments/bed_main/bed_main.yaml
# Findings: experiments/bed_main/README.md.
models:
  gnn2d_bed: {recipe: gnn2d_bed}
evaluate:
  methods: [robe, geometric]
  readings: [fscore-warm]
  main_variant: gnn2d_bed
  variants: [gnn2d_bed]
  distributions: [training, body, pose, blanket, combo]
  rollouts_per_shard: {training: 50, body: 50, pose: 50, blanket: 50, combo: 50}
