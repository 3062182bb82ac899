# One model searches, another chooses (robe.model.pair): the two bed-aware models as pairs
# (gnn2d_bed searching and gnn2d_combo_bed choosing among its 8 best, the same picking by
# the two models' mean, and the other way round), each on the first 30 of the main row's
# paired scenes of training and combo beside both models alone and geometric. On top of the
# default configuration:
#   snakemake results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml experiments/choose/choose.yaml
# Findings: experiments/choose/README.md.
models:
  gnn2d_combo_bed: {recipe: gnn2d_combo_bed}
  gnn2d_bed_chosen: {search_with: gnn2d_bed, choose_with: gnn2d_combo_bed}
  gnn2d_bed_mean: {search_with: gnn2d_bed, choose_with: gnn2d_combo_bed, choose_weight: 0.5}
  gnn2d_combo_bed_chosen: {search_with: gnn2d_combo_bed, choose_with: gnn2d_bed}
evaluate:
  methods: [robe, geometric]
  readings: [fscore-warm]
  main_variant: gnn2d_bed
  variants: [gnn2d_bed, gnn2d_bed_chosen, gnn2d_bed_mean, gnn2d_combo_bed, gnn2d_combo_bed_chosen]
  distributions: [training, combo]
  rollouts_per_shard: {training: 50, combo: 50}
  row_rollouts: {variants: 30}
