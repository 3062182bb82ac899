# Three trainings of the bed-aware combo model in one ensemble (docs/model.md, "More data,
# and three trainings at once"). Run on top of the default configuration and config/bed.yaml:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml config/bed.yaml config/bed_ensemble.yaml
# gnn2d_combo_bed's win on combo moves with its training: two seeds give +0.086 and +0.056
# on the same 30 scenes, and the same recipe on twice the data ties the rule. An ensemble of
# three of its trainings (gnn2d_combo_bed and seeds 1 and 2 of it, the same 500 combo
# samples) plans with the members' mean, and with mean - 1 x spread so that CMA-ES does not
# chase what one training gets wrong. Ranked on config/bed.yaml's 20 scenes of training and
# combo and planned with on the first 30 evaluation scenes of both.
models:
  gnn2d_combo_bed_ens: {ensemble_of: gnn2d_combo_bed, members: 3}
evaluate:
  variants: [gnn2d, gnn2d_bed, gnn2d_combo_bed, gnn2d_combo_bed_ens]
  risks: [1.0]
ranking:
  variants: [gnn2d, gnn2d_bed, gnn2d_combo_bed, gnn2d_combo_bed_ens]
