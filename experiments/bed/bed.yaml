# Does the model need to see where the bed ends? Three variants beside the default gnn2d,
# each with its budget of 500 samples: gnn2d_bed (signed distances to the mattress's edges,
# on the training data), gnn2d_combo_bed (the same on 10 combo shards), gnn2d_env
# (gnn2d_combo_bed that also sees the person). Ranked on 20 scenes each of training and combo,
# planned with on the first 30 evaluation scenes of both. On top of the default configuration:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml experiments/bed/bed.yaml
# Findings: experiments/bed/README.md.
models:
  gnn2d_bed: {recipe: gnn2d_bed}
  gnn2d_combo_bed: {recipe: gnn2d_combo_bed}
  gnn2d_env: {recipe: gnn2d_bed, body: true, shards_of: {combo: 10}}
evaluate:
  methods: [robe, geometric]
  main_variant: gnn2d  # the cloth-only model these were measured beside
  readings: [fscore-warm]
  distributions: [training, combo]
  variants: [gnn2d, gnn2d_bed, gnn2d_combo_bed, gnn2d_env]
  row_rollouts: {variants: 30}
ranking:
  variants: [gnn2d, gnn2d_bed, gnn2d_combo_bed, gnn2d_env]
