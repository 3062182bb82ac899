# Is the model's reach the limit? With 4 message-passing steps on 5 cm voxels a node sees
# the cloth within about 20 cm, while where a pull folds the blanket, and where its edges
# and the bed's edges lie, are up to a metre away. gnn2d_deep is the default gnn2d with 10
# steps (about 50 cm), on the same 500 training samples (docs/model.md, "More message
# passing"). Run on top of the default configuration (nothing beyond the data, the two models
# and the rows it needs):
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml config/depth.yaml
# The ranking orders each model's actions on 20 scenes each of training and combo; the paired
# evaluation plans with each on the first 30 evaluation scenes of both (against geometric and
# gnn2d on the same scenes).
models:
  gnn2d_deep: {mode: 2d, features: relative, steps: 10}
evaluate:
  methods: [robe, geometric]
  main_variant: gnn2d  # the cloth-only model these were measured beside
  readings: [fscore-warm]
  distributions: [training, combo]
  variants: [gnn2d, gnn2d_deep]
  row_rollouts: {variants: 30}
ranking:
  variants: [gnn2d, gnn2d_deep]
