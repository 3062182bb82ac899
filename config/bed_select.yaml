# Which checkpoint plans best? (docs/model.md, "The kept checkpoint, and wider edges").
# Run on top of the default configuration, config/bed.yaml and config/bed_aggregate.yaml:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml config/bed.yaml config/bed_aggregate.yaml \
#     config/bed_select.yaml
# Every model so far keeps the epoch with the lowest validation loss, the mean squared error
# of every node's displacement. The one combo-trained model with a clear combo win,
# gnn2d_combo_bed, kept epoch 14 of 60; most of the others kept epochs 38-57. These three
# train as their twins do (the same data, settings and seed; data_of) and keep the epoch
# with the lowest F1 error on the validation split instead (train.select: val_f1; the mean
# |predicted - simulated| F1 over every target, what the planner ranks actions by):
# - gnn2d_combo_bed_f1: gnn2d_combo_bed (500 combo samples, seed 0);
# - gnn2d_combo_bed_s1_f1: the same with seed 1 (config/bed_more.yaml's gnn2d_combo_bed_s1);
# - gnn2d_combo_bed_r2_f1: config/bed_aggregate.yaml's second round (886 samples).
# Each is ranked on config/bed.yaml's 20 scenes of training and combo and planned with on
# the first 30 evaluation scenes of both, beside its twin.
models:
  gnn2d_combo_bed_f1: {mode: 2d, features: relative, bed: true, data_of: gnn2d_combo_bed, select: val_f1}
  gnn2d_combo_bed_s1_f1: {mode: 2d, features: relative, bed: true, data_of: gnn2d_combo_bed, seed: 1, select: val_f1}
  gnn2d_combo_bed_r2_f1: {mode: 2d, features: relative, bed: true, data_of: gnn2d_combo_bed_r2, select: val_f1}
evaluate:
  main_variant: gnn2d_combo_bed
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_r2, gnn2d_combo_bed_f1, gnn2d_combo_bed_s1_f1,
    gnn2d_combo_bed_r2_f1]
ranking:
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_r2, gnn2d_combo_bed_f1, gnn2d_combo_bed_s1_f1,
    gnn2d_combo_bed_r2_f1]
