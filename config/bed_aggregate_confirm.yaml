# The second aggregation round on 50 paired scenes (docs/model.md, "Its own plans, on
# combo"). Run on top of the default configuration, config/bed.yaml and
# config/bed_aggregate.yaml:
#   snakemake results/tables/differences.md --cores 2 --configfile config/config.yaml \
#     config/bed.yaml config/bed_aggregate.yaml config/bed_aggregate_confirm.yaml
# gnn2d_combo_bed_r2 becomes the main row: planned with on all 50 evaluation scenes of
# training and combo, paired with geometric and with gnn2d_combo_bed (the base, also 50).
evaluate:
  main_variant: gnn2d_combo_bed_r2
  variants: [gnn2d_combo_bed_r2, gnn2d_combo_bed]
  row_rollouts: {variants: null}
