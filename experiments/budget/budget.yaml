# Does a shorter search plan better? Both bed-aware models plan with 3, 6 and 12 CMA-ES
# generations of 8 beside the paper's 38, on the first 30 of the main row's paired scenes of
# training and combo (gnn2d_bed's 38-generation row on all 50). On top of the default
# configuration:
#   snakemake results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml experiments/budget/budget.yaml
# Findings: experiments/budget/README.md.
models:
  gnn2d_combo_bed: {recipe: gnn2d_combo_bed}
evaluate:
  main_variant: gnn2d_bed  # the main row these figures were measured against
  methods: [robe, geometric]
  readings: [fscore-warm, fscore-warm-iterations3, fscore-warm-iterations6, fscore-warm-iterations12]
  variant_readings:
    gnn2d_combo_bed: [fscore-warm, fscore-warm-iterations3, fscore-warm-iterations6, fscore-warm-iterations12]
  distributions: [training, combo]
  variants: [gnn2d_bed, gnn2d_combo_bed]
  row_rollouts: {readings: 30, variants: 30}
