# The second aggregation round as the main row on all 50 evaluation scenes of training and
# combo, paired with geometric and its base. On top of the default configuration, bed.yaml
# and bed_aggregate.yaml:
#   snakemake results/tables/differences.md --cores 2 --configfile config/config.yaml \
#     experiments/bed/bed.yaml experiments/bed_aggregate/bed_aggregate.yaml experiments/bed_aggregate/bed_aggregate_confirm.yaml
# Findings: experiments/bed_aggregate/README.md.
evaluate:
  main_variant: gnn2d_combo_bed_r2
  variants: [gnn2d_combo_bed_r2, gnn2d_combo_bed]
  row_rollouts: {variants: null}
