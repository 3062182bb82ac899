# Training data where the planner searches: half of each variant's pulls are the rule's
# action for a random target moved by a Gaussian of the planner's initial step, the rest
# uniform, at 500 samples (gnn2d_combo_bed_near on combo, gnn2d_bed_near on training draws).
# gnn2d_combo_bed is the main row on 50 paired scenes of training and combo; the new models
# are ranked on 20 scenes and planned with on the first 30. On top of the default
# configuration and bed.yaml:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml experiments/bed/bed.yaml experiments/bed_near/bed_near.yaml
# Findings: experiments/bed_near/README.md.
models:
  gnn2d_combo_bed_near: {recipe: gnn2d_combo_bed, near_rule: 0.5}
  gnn2d_bed_near: {recipe: gnn2d_bed, shards_of: {training: 10}, near_rule: 0.5}
evaluate:
  main_variant: gnn2d_combo_bed
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_near, gnn2d_bed_near]
ranking:
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_near, gnn2d_bed_near]
