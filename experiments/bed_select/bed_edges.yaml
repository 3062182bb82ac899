# What the graph holds: gnn2d_combo_bed's training (its data, settings and seed) with 7.5 cm
# edges instead of 6 cm (models.<v>.radius); ranked on bed.yaml's 20 scenes and planned with
# on the first 30 of training and combo. On top of the default configuration and bed.yaml:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml experiments/bed/bed.yaml experiments/bed_select/bed_edges.yaml
# Findings: experiments/bed_select/README.md.
models:
  gnn2d_combo_bed_edge75: {recipe: gnn2d_bed, data_of: gnn2d_combo_bed, radius: 0.075}
evaluate:
  main_variant: gnn2d_combo_bed
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_edge75]
ranking:
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_edge75]
