# The bed-aware combo model trained for what is scored (docs/model.md, "Trained for what is
# scored: the coverage and pair losses"). Run on top of the default configuration and
# config/bed.yaml:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml config/bed.yaml config/bed_cover.yaml
# gnn2d_combo_bed (500 combo samples, bed features) is the only model with a combo interval
# above 0; its plans are still over-rated by +0.12 to +0.16 and its fine order on combo is
# 0.61. The coverage loss (train.coverage_weight, robe/model/coverage.py) was measured only
# without the bed features. Here it is added to gnn2d_combo_bed's recipe at two weights,
# with the same 500 samples,
# - gnn2d_combo_bed_cover: 0.2, the two terms about equal (config/ranking.yaml's gnn2d_cover);
# - gnn2d_combo_bed_cover1: 1.0, the coverage term about three times the displacement term;
# and the pair loss (train.pair_weight: the change in that coverage between two pulls of one
# settled scene, batches of whole scenes), which on gnn2d_combo_bed's training graphs is
# 0.19 against a displacement MSE of 0.17 (coverage cross-entropy 0.52):
# - gnn2d_combo_bed_pair: 1.0, the two terms about equal;
# - gnn2d_combo_bed_pair3: 3.0, the pair term about three times the displacement term.
# gnn2d_combo_bed is the main row on 50 paired scenes of training and combo; the four new
# models are ranked on the same 20 scenes and planned with on the first 30 of both.
models:
  gnn2d_combo_bed_cover: {mode: 2d, features: relative, bed: true, shards_of: {combo: 10}, coverage_weight: 0.2}
  gnn2d_combo_bed_cover1: {mode: 2d, features: relative, bed: true, shards_of: {combo: 10}, coverage_weight: 1.0}
  gnn2d_combo_bed_pair: {mode: 2d, features: relative, bed: true, shards_of: {combo: 10}, pair_weight: 1.0}
  gnn2d_combo_bed_pair3: {mode: 2d, features: relative, bed: true, shards_of: {combo: 10}, pair_weight: 3.0}
evaluate:
  main_variant: gnn2d_combo_bed
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_cover, gnn2d_combo_bed_cover1, gnn2d_combo_bed_pair,
    gnn2d_combo_bed_pair3]
ranking:
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_cover, gnn2d_combo_bed_cover1, gnn2d_combo_bed_pair,
    gnn2d_combo_bed_pair3]
