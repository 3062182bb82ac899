# The bed-aware model on more data (docs/model.md, "More data, and three trainings at
# once"). Run on top of the default configuration and config/bed.yaml:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml config/bed.yaml config/bed_more.yaml
# config/bed.yaml's two bed-aware winners come from two models: gnn2d_bed (500 training
# samples) on training, gnn2d_combo_bed (500 combo samples) on combo; half of each in one
# 500-sample model wins neither. Here the budget is the point, 1,000 samples each:
# - gnn2d_mix_bed_1k: 10 fresh training shards (numbered after the default's) and combo
#   shards 1-10, so each distribution has as many samples as the model that won it: does one
#   model win both?
# - gnn2d_combo_bed_1k: combo shards 1-20: does the ranking on combo still climb with data?
# Each is ranked on config/bed.yaml's 20 scenes of training and combo and planned with on
# the first 30 evaluation scenes of both, beside the three models it builds on.
models:
  gnn2d_mix_bed_1k: {mode: 2d, features: relative, bed: true, shards_of: {training: 10, combo: 10}}
  gnn2d_combo_bed_1k: {mode: 2d, features: relative, bed: true, shards_of: {combo: 20}}
evaluate:
  variants: [gnn2d, gnn2d_bed, gnn2d_combo_bed, gnn2d_mix_bed_1k, gnn2d_combo_bed_1k]
ranking:
  variants: [gnn2d, gnn2d_bed, gnn2d_combo_bed, gnn2d_mix_bed_1k, gnn2d_combo_bed_1k]
