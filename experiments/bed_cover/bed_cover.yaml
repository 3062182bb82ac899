# The bed-aware combo model trained for what is scored: its recipe with the coverage loss at
# two weights and the pair loss at two weights, on the same 500 samples. gnn2d_combo_bed is
# the main row on 50 paired scenes of training and combo; the four new models are ranked on
# 20 scenes and planned with on the first 30 of both. On top of the default configuration
# and bed.yaml:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml experiments/bed/bed.yaml experiments/bed_cover/bed_cover.yaml
# Findings: experiments/bed_cover/README.md.
models:
  gnn2d_combo_bed_cover: {recipe: gnn2d_combo_bed, coverage_weight: 0.2}
  gnn2d_combo_bed_cover1: {recipe: gnn2d_combo_bed, coverage_weight: 1.0}
  gnn2d_combo_bed_pair: {recipe: gnn2d_combo_bed, pair_weight: 1.0}
  gnn2d_combo_bed_pair3: {recipe: gnn2d_combo_bed, pair_weight: 3.0}
evaluate:
  main_variant: gnn2d_combo_bed
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_cover, gnn2d_combo_bed_cover1, gnn2d_combo_bed_pair,
    gnn2d_combo_bed_pair3]
ranking:
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_cover, gnn2d_combo_bed_cover1, gnn2d_combo_bed_pair,
    gnn2d_combo_bed_pair3]
