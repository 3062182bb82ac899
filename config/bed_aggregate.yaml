# The bed-aware combo model trained on its own plans, on combo scenes (docs/model.md, "Its
# own plans, on combo"). Run on top of the default configuration and config/bed.yaml:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml config/bed.yaml config/bed_aggregate.yaml
# On combo the planner's picks are over-rated by about +0.2 F1: CMA-ES goes where the
# model's errors flatter it, and uniform random pulls rarely land there. Two rounds of
# on-policy data aggregation (robe.data.aggregate) start from gnn2d_combo_bed (500 samples
# on combo shards 1-10). Each round plans with the model before it on 50 fresh combo scenes
# and executes the plan and the search's 3 next-best candidates (200 samples); round r
# retrains on the base's 500 and every round so far: gnn2d_combo_bed_r1 (700 samples),
# gnn2d_combo_bed_r2 (900). The random models that bracket the budget are gnn2d_combo_bed
# (500) and config/bed_more.yaml's gnn2d_combo_bed_1k (1,000 on combo shards 1-20). Each
# round is ranked on config/bed.yaml's 20 scenes of training and combo and planned with on
# the first 30 evaluation scenes of both, beside gnn2d_combo_bed, the main row (50 scenes).
aggregation:
  rounds: 2
  base: gnn2d_combo_bed
  distribution: combo
  shards: 5
  scenes_per_shard: 10
  actions_per_scene: 4
evaluate:
  main_variant: gnn2d_combo_bed
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_r1, gnn2d_combo_bed_r2]
ranking:
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_r1, gnn2d_combo_bed_r2]
