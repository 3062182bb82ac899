# The bed-aware model on 1,000 samples: training and combo draws in one model
# (gnn2d_mix_bed_1k), and combo shards 1-20 (gnn2d_combo_bed_1k); ranked on bed.yaml's 20
# scenes of training and combo and planned with on the first 30 of both. On top of the
# default configuration and bed.yaml:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml experiments/bed/bed.yaml experiments/bed_more/bed_more.yaml
# Findings: experiments/bed_more/README.md.
models:
  gnn2d_mix_bed_1k: {recipe: gnn2d_bed, shards_of: {training: 10, combo: 10}}
  gnn2d_combo_bed_1k: {recipe: gnn2d_bed, shards_of: {combo: 20}}
evaluate:
  main_variant: gnn2d_bed  # the main row these figures were measured against
  variants: [gnn2d, gnn2d_bed, gnn2d_combo_bed, gnn2d_mix_bed_1k, gnn2d_combo_bed_1k]
ranking:
  variants: [gnn2d, gnn2d_bed, gnn2d_combo_bed, gnn2d_mix_bed_1k, gnn2d_combo_bed_1k]
