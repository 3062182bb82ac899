# Does the model need to see the drape? A 2D model sees the blanket from above, unfolded
# over the mattress's edges: how high the cloth lies over the person, and so where the body
# lies under it, is not in its graph (body features, which give it the person directly, did
# not help on combo: docs/model.md, "Seeing the bed"). A 3D model's nodes keep their height.
# Two 3D variants with the bed-aware, grasp-relative inputs of the main row, each with its
# budget of 500 samples (docs/model.md, "Seeing the drape"):
# - gnn3d_bed: on the training data, as the main row gnn2d_bed;
# - gnn3d_combo_bed: on the combo distribution's draws (10 combo shards numbered after its
#   held-out one, as gnn2d_combo_bed).
# Run on top of the default configuration:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml config/bed3d.yaml
# The ranking orders each model's actions on 20 scenes each of training and combo; the paired
# evaluation plans with each on the first 30 evaluation scenes of both, against geometric and
# the 2D twins on the same scenes.
models:
  gnn2d_combo_bed: {mode: 2d, features: relative, bed: true, shards_of: {combo: 10}}
  gnn3d_bed: {mode: 3d, features: relative, bed: true}
  gnn3d_combo_bed: {mode: 3d, features: relative, bed: true, shards_of: {combo: 10}}
evaluate:
  methods: [robe, geometric]
  readings: [fscore-warm]
  distributions: [training, combo]
  variants: [gnn2d_bed, gnn2d_combo_bed, gnn3d_bed, gnn3d_combo_bed]
  row_rollouts: {variants: 30}
ranking:
  variants: [gnn2d_bed, gnn2d_combo_bed, gnn3d_bed, gnn3d_combo_bed]
