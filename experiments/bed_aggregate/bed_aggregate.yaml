# Two rounds of on-policy data aggregation on combo scenes from gnn2d_combo_bed: each round
# plans with the model before it on 50 fresh combo scenes and executes the plan and the
# search's 3 next-best candidates; each round is ranked on bed.yaml's 20 scenes and planned
# with on the first 30 of training and combo. On top of the default configuration and
# bed.yaml:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml experiments/bed/bed.yaml experiments/bed_aggregate/bed_aggregate.yaml
# Findings: experiments/bed_aggregate/README.md.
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
