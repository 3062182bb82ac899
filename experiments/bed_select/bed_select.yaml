# Which checkpoint plans best? Three models train as their twins do (data_of; the same
# settings and seed) and keep the epoch with the lowest validation F1 error (select: val_f1)
# instead of the lowest validation loss; each is ranked on bed.yaml's 20 scenes and planned
# with on the first 30 of training and combo, beside its twin. On top of the default
# configuration, bed.yaml and bed_aggregate.yaml:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml experiments/bed/bed.yaml experiments/bed_aggregate/bed_aggregate.yaml \
#     experiments/bed_select/bed_select.yaml
# Findings: experiments/bed_select/README.md.
models:
  gnn2d_combo_bed_f1: {recipe: gnn2d_bed, data_of: gnn2d_combo_bed, select: val_f1}
  gnn2d_combo_bed_s1_f1: {recipe: gnn2d_bed, data_of: gnn2d_combo_bed, seed: 1, select: val_f1}
  gnn2d_combo_bed_r2_f1: {recipe: gnn2d_bed, data_of: gnn2d_combo_bed_r2, select: val_f1}
evaluate:
  main_variant: gnn2d_combo_bed
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_r2, gnn2d_combo_bed_f1, gnn2d_combo_bed_s1_f1,
    gnn2d_combo_bed_r2_f1]
ranking:
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_r2, gnn2d_combo_bed_f1, gnn2d_combo_bed_s1_f1,
    gnn2d_combo_bed_r2_f1]
