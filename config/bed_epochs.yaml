# Do early checkpoints plan better? (docs/model.md, "The kept checkpoint, and wider
# edges"). Run on top of the default configuration, config/bed.yaml,
# config/bed_aggregate.yaml and config/bed_select.yaml:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml config/bed.yaml config/bed_aggregate.yaml \
#     config/bed_select.yaml config/bed_epochs.yaml
# gnn2d_combo_bed kept epoch 14 of 60 and plans better on combo than the same training's
# epoch 54 (config/bed_select.yaml). These two stop two 60-epoch trainings that kept late
# epochs at 15 epochs instead. At the default constant learning rate the first 15 epochs
# are the same as the long run's, so each keeps its lowest validation loss of those:
# - gnn2d_combo_bed_s1_e15: config/bed_confirm.yaml's gnn2d_combo_bed_s1 (seed 1; kept
#   epoch 46 of 60), now epoch 13;
# - gnn2d_combo_bed_r2_e15: config/bed_aggregate.yaml's second round (886 samples; kept
#   epoch 57 of 60), now epoch 13.
# Each is ranked on config/bed.yaml's 20 scenes of training and combo and planned with on
# the first 30 evaluation scenes of both, beside the late checkpoints of the same trainings
# (gnn2d_combo_bed_r2, and gnn2d_combo_bed_s1_f1: seed 1 kept at epoch 44 by val_f1).
models:
  gnn2d_combo_bed_s1_e15: {mode: 2d, features: relative, bed: true, data_of: gnn2d_combo_bed, seed: 1, epochs: 15}
  gnn2d_combo_bed_r2_e15: {mode: 2d, features: relative, bed: true, data_of: gnn2d_combo_bed_r2, epochs: 15}
evaluate:
  main_variant: gnn2d_combo_bed
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_r2, gnn2d_combo_bed_s1_f1, gnn2d_combo_bed_s1_e15,
    gnn2d_combo_bed_r2_e15]
ranking:
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_r2, gnn2d_combo_bed_s1_f1, gnn2d_combo_bed_s1_e15,
    gnn2d_combo_bed_r2_e15]
