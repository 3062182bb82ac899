# Is the model's reach the limit? gnn2d_deep is the default gnn2d with 10 message-passing
# steps instead of 4, on the same 500 training samples; ranked on 20 scenes each of training
# and combo, planned with on the first 30 of both. On top of the default configuration:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml experiments/depth/depth.yaml
# Findings: experiments/depth/README.md.
models:
  gnn2d_deep: {recipe: gnn2d, steps: 10}
evaluate:
  methods: [robe, geometric]
  main_variant: gnn2d  # the cloth-only model these were measured beside
  readings: [fscore-warm]
  distributions: [training, combo]
  variants: [gnn2d, gnn2d_deep]
  row_rollouts: {variants: 30}
ranking:
  variants: [gnn2d, gnn2d_deep]
