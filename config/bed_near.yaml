# Training data where the planner searches (docs/model.md, "Data where the planner looks").
# Run on top of the default configuration and config/bed.yaml:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml config/bed.yaml config/bed_near.yaml
# The warm-started planner searches near the geometric rule's action (CMA-ES from it with an
# initial step of 0.2 in the normalised action space), where the models order actions worst;
# of uniform random pulls on combo scenes 5.5% lie within 0.4 (normalised) of some target's
# rule action. Here half of each variant's pulls are the rule's action for a target drawn
# at random, moved by a Gaussian of that step (models.<v>.near_rule, robe.data.collect),
# the rest uniform, at the same budget of 500 samples:
# - gnn2d_combo_bed_near: gnn2d_combo_bed's recipe (bed features, 10 combo shards) on the
#   same scene-seed stream as gnn2d_combo_bed's data, the pulls differ;
# - gnn2d_bed_near: gnn2d_bed's recipe on 10 fresh training-distribution shards.
# gnn2d_combo_bed is the main row on 50 paired scenes of training and combo; the new models
# are ranked on the same 20 scenes and planned with on the first 30 of both.
models:
  gnn2d_combo_bed_near: {mode: 2d, features: relative, bed: true, shards_of: {combo: 10}, near_rule: 0.5}
  gnn2d_bed_near: {mode: 2d, features: relative, bed: true, shards_of: {training: 10}, near_rule: 0.5}
evaluate:
  main_variant: gnn2d_combo_bed
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_near, gnn2d_bed_near]
ranking:
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_near, gnn2d_bed_near]
