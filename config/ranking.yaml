# What the model learns from and what it sees, each variant ranked (the ranking measurement,
# results/tables/ranking.md) and planned with on paired scenes (docs/model.md, "Ranking the
# variants"). Run on top of the default configuration:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml config/ranking.yaml
# Every variant has the default gnn2d's settings and its sample budget (500 samples):
# - gnn2d_combo trains on the combo distribution's draws (blanket placement, body and pose
#   varied): 10 combo shards numbered after its held-out one, so none of its scenes is held
#   out or evaluated. combo and its parts are then no longer unseen shifts for it;
# - gnn2d_body sees the person under the blanket (models.<v>.body), on the training data;
# - gnn2d_cover also learns the body points' coverage after the pull (train.coverage_weight;
#   0.2 makes the two terms about equal for the default gnn2d on its validation graphs: MSE
#   0.10, coverage cross-entropy 0.51), on the training data.
# The ranking orders each model's actions on 20 scenes each of training and combo; the paired
# evaluation plans with each on the first 30 evaluation scenes of both (against geometric and
# gnn2d on the same scenes).
models:
  gnn2d_combo: {mode: 2d, features: relative, shards_of: {combo: 10}}
  gnn2d_body: {mode: 2d, features: relative, body: true}
  gnn2d_cover: {mode: 2d, features: relative, coverage_weight: 0.2}
evaluate:
  main_variant: gnn2d  # the cloth-only model these were measured beside
  variants: [gnn2d, gnn2d_combo, gnn2d_body, gnn2d_cover]
  row_rollouts: {variants: 30}
ranking:
  variants: [gnn2d, gnn2d_combo, gnn2d_body, gnn2d_cover]
