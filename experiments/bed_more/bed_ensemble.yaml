# Three trainings of the bed-aware combo model in one ensemble (gnn2d_combo_bed and seeds 1
# and 2 of it), planned with the members' mean and with mean - 1 x spread; ranked on bed.yaml's
# 20 scenes and planned with on the first 30 of training and combo. On top of the default
# configuration and bed.yaml:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml experiments/bed/bed.yaml experiments/bed_more/bed_ensemble.yaml
# Findings: experiments/bed_more/README.md.
models:
  gnn2d_combo_bed_ens: {ensemble_of: gnn2d_combo_bed, members: 3}
evaluate:
  main_variant: gnn2d_bed  # the main row these figures were measured against
  variants: [gnn2d, gnn2d_bed, gnn2d_combo_bed, gnn2d_combo_bed_ens]
  risks: [1.0]
ranking:
  variants: [gnn2d, gnn2d_bed, gnn2d_combo_bed, gnn2d_combo_bed_ens]
