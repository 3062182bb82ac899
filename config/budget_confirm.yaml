# config/budget.yaml's shorter searches of the main row, on all 50 of its paired scenes of
# training and combo, the size a main planner is decided at (docs/planning.md, "How long to
# search"). Run on top of the default configuration:
#   snakemake results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml config/budget_confirm.yaml
evaluate:
  methods: [robe, geometric]
  readings: [fscore-warm, fscore-warm-iterations6, fscore-warm-iterations12]
  distributions: [training, combo]
  variants: [gnn2d_bed]
  row_rollouts: {readings: null}
