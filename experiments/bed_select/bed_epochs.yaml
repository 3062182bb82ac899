# Do early checkpoints plan better? Two 60-epoch trainings that kept late epochs, stopped at
# 15 epochs instead (the same first 15 epochs at the constant learning rate); ranked and
# planned with beside the late checkpoints of the same trainings. On top of the default
# configuration, bed.yaml, bed_aggregate.yaml and bed_select.yaml:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml experiments/bed/bed.yaml experiments/bed_aggregate/bed_aggregate.yaml \
#     experiments/bed_select/bed_select.yaml experiments/bed_select/bed_epochs.yaml
# Findings: experiments/bed_select/README.md.
models:
  gnn2d_combo_bed_s1_e15: {recipe: gnn2d_bed, data_of: gnn2d_combo_bed, seed: 1, epochs: 15}
  gnn2d_combo_bed_r2_e15: {recipe: gnn2d_bed, data_of: gnn2d_combo_bed_r2, epochs: 15}
evaluate:
  main_variant: gnn2d_combo_bed
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_r2, gnn2d_combo_bed_s1_f1, gnn2d_combo_bed_s1_e15,
    gnn2d_combo_bed_r2_e15]
ranking:
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_r2, gnn2d_combo_bed_s1_f1, gnn2d_combo_bed_s1_e15,
    gnn2d_combo_bed_r2_e15]
