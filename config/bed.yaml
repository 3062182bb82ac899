# Does the model need to see where the bed ends? With grasp-relative node features
# (features: relative) a node cannot tell where the mattress's edges lie, so once the
# blanket is shifted or turned it cannot tell where the cloth drops over an edge, and data
# with varied placements cannot teach it that either. Three variants beside the default
# gnn2d, each with its settings and its budget of 500 samples (docs/model.md, "Seeing the
# bed"):
# - gnn2d_bed: every node also sees its signed distance to the four mattress edges, clipped
#   at 0.3 m (models.<v>.bed, robe.geometry.bed.bed_features), on the training data;
# - gnn2d_combo_bed: the same on the combo distribution's draws (10 combo shards numbered
#   after its held-out one, as config/ranking.yaml's gnn2d_combo), so the placements the bed
#   features tell apart vary in its data;
# - gnn2d_env: gnn2d_combo_bed that also sees the person under the blanket (body: true).
# Run on top of the default configuration:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml config/bed.yaml
# The ranking orders each model's actions on 20 scenes each of training and combo; the paired
# evaluation plans with each on the first 30 evaluation scenes of both (against geometric and
# gnn2d on the same scenes).
models:
  gnn2d_bed: {mode: 2d, features: relative, bed: true}
  gnn2d_combo_bed: {mode: 2d, features: relative, bed: true, shards_of: {combo: 10}}
  gnn2d_env: {mode: 2d, features: relative, bed: true, body: true, shards_of: {combo: 10}}
evaluate:
  methods: [robe, geometric]
  main_variant: gnn2d  # the cloth-only model these were measured beside
  readings: [fscore-warm]
  distributions: [training, combo]
  variants: [gnn2d, gnn2d_bed, gnn2d_combo_bed, gnn2d_env]
  row_rollouts: {variants: 30}
ranking:
  variants: [gnn2d, gnn2d_bed, gnn2d_combo_bed, gnn2d_env]
