# What the model learns from: training data with the blanket's placement, the body and the
# pose varied (the combo distribution's draws), against the paper's protocol of training on
# the training distribution only (docs/model.md, "Varied training data"). Run on top of the
# default configuration:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml config/varied_data.yaml
# gnn2d_combo has the default gnn2d's settings and sample budget (500 samples, 10 shards of
# combo numbered after its held-out shard, so none of its scenes is held out or evaluated).
# The ranking measurement orders both models' actions on 20 scenes each of training and
# combo; the paired evaluation plans with gnn2d_combo on the first 30 evaluation scenes of
# each (against geometric and gnn2d on the same scenes). combo is then no longer an unseen
# shift for gnn2d_combo: its row says so.
models:
  gnn2d_combo: {mode: 2d, features: relative, shards_of: {combo: 10}}
evaluate:
  variants: [gnn2d, gnn2d_combo]
  row_rollouts: {variants: 30}
ranking:
  variants: [gnn2d, gnn2d_combo]
