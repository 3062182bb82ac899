# config/bed.yaml's winner on combo, confirmed, and two checks beside it (docs/model.md,
# "Seeing the bed"). Run on top of the default configuration and config/bed.yaml:
#   snakemake results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml config/bed.yaml config/bed_confirm.yaml
# - gnn2d_combo_bed (bed-aware, trained on combo draws) is the main row here: planned with on
#   50 paired scenes of every distribution against geometric;
# - gnn2d_combo_bed_s1 is the same recipe with another training seed: is the gain the
#   recipe's or one training's?
# - gnn2d_mix_bed is bed-aware on half training draws (5 fresh training shards, numbered
#   after the default's) and half combo draws (combo shards 1-5): the same 500-sample budget,
#   one model for both distributions?
# The two checks plan on the first 30 scenes of training and combo, as config/bed.yaml's.
models:
  gnn2d_combo_bed_s1: {mode: 2d, features: relative, bed: true, shards_of: {combo: 10}, seed: 1}
  gnn2d_mix_bed: {mode: 2d, features: relative, bed: true, shards_of: {training: 5, combo: 5}}
evaluate:
  main_variant: gnn2d_combo_bed
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_s1, gnn2d_mix_bed]
  distributions: [training, body, pose, blanket, combo]
  rollouts_per_shard: {training: 50, body: 50, pose: 50, blanket: 50, combo: 50}
