# Does a shorter search plan better? The planner's argmax over a learned model is optimistic
# (its plans are over-rated by +0.10 to +0.19 where random actions are not), and the more
# candidates a search compares, the further into the model's errors it can go. The
# warm-started planner scores the rule's action first, and the model orders actions 0.1
# apart in F1 right 89-99% of the time, so a few generations may keep the large gains while
# leaving the fine moves, where the model's order is near chance, unexplored. Both bed-aware
# models plan with 3, 6 and 12 CMA-ES generations of 8 beside the paper's 38 (docs/planning.md,
# "How long to search"), on the first 30 of the main row's paired scenes of training and combo:
# - gnn2d_bed, the main row (its 38-generation row on all 50 scenes);
# - gnn2d_combo_bed, the same features on the combo distribution's draws (10 combo shards
#   numbered after its held-out one).
# Run on top of the default configuration:
#   snakemake results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml config/budget.yaml
models:
  gnn2d_combo_bed: {mode: 2d, features: relative, bed: true, shards_of: {combo: 10}}
evaluate:
  methods: [robe, geometric]
  readings: [fscore-warm, fscore-warm-iterations3, fscore-warm-iterations6, fscore-warm-iterations12]
  variant_readings:
    gnn2d_combo_bed: [fscore-warm, fscore-warm-iterations3, fscore-warm-iterations6, fscore-warm-iterations12]
  distributions: [training, combo]
  variants: [gnn2d_bed, gnn2d_combo_bed]
  row_rollouts: {readings: 30, variants: 30}
