# One model searches, another chooses (robe.model.pair; docs/model.md, "One model searches,
# another chooses"). Every recipe's plans are over-rated by +0.1 to +0.2: CMA-ES keeps the
# actions its model over-rates. A model trained on other data errs elsewhere, so rating the
# search's best distinct candidates (and the rule's action) by it removes that bias, as
# double Q-learning does. The two bed-aware models already measured are the pairs:
# gnn2d_bed (the default's main model, training draws) and gnn2d_combo_bed (combo draws,
# config/bed.yaml's).
# - gnn2d_bed_chosen: gnn2d_bed searches, gnn2d_combo_bed chooses among its 8 best;
# - gnn2d_bed_mean: the same, the pick by the two models' mean objective (weight 0.5);
# - gnn2d_combo_bed_chosen: the other way round.
# Each plans on the first 30 of the main row's paired scenes of training and combo (the
# size a variant is chosen at; 50 to adopt it), beside both models alone and
# geometric on the same scenes. Run on top of the default configuration:
#   snakemake results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml config/choose.yaml
models:
  gnn2d_combo_bed: {mode: 2d, features: relative, bed: true, shards_of: {combo: 10}}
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
