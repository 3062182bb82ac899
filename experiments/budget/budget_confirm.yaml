# budget.yaml's shorter searches of the main row (6 and 12 generations) on all 50 of its
# paired scenes of training and combo. On top of the default configuration:
#   snakemake results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml experiments/budget/budget_confirm.yaml
# Findings: experiments/budget/README.md.
evaluate:
  main_variant: gnn2d_bed  # the main row these figures were measured against
  methods: [robe, geometric]
  readings: [fscore-warm, fscore-warm-iterations6, fscore-warm-iterations12]
  distributions: [training, combo]
  variants: [gnn2d_bed]
  row_rollouts: {readings: null}
