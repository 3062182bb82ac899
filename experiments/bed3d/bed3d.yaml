# Does the model need to see the drape? Two 3D variants with the main row's bed-aware,
# grasp-relative inputs, each with its budget of 500 samples: gnn3d_bed on the training data,
# gnn3d_combo_bed on 10 combo shards. Ranked on 20 scenes each of training and combo and
# planned with on the first 30 of both, against geometric and the 2D twins. On top of the
# default configuration:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml experiments/bed3d/bed3d.yaml
# Findings: experiments/bed3d/README.md.
models:
  gnn2d_combo_bed: {recipe: gnn2d_combo_bed}
  gnn3d_bed: {mode: 3d, features: relative, bed: true}
  gnn3d_combo_bed: {mode: 3d, features: relative, bed: true, shards_of: {combo: 10}}
evaluate:
  main_variant: gnn2d_bed  # the main row these figures were measured against
  methods: [robe, geometric]
  readings: [fscore-warm]
  distributions: [training, combo]
  variants: [gnn2d_bed, gnn2d_combo_bed, gnn3d_bed, gnn3d_combo_bed]
  row_rollouts: {variants: 30}
ranking:
  variants: [gnn2d_bed, gnn2d_combo_bed, gnn3d_bed, gnn3d_combo_bed]
