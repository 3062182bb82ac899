# What the graph holds: wider edges (docs/model.md, "The kept checkpoint, and wider
# edges"). Run on top of the default configuration and config/bed.yaml:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml config/bed.yaml config/bed_edges.yaml
# At 5 cm voxels and 6 cm edges a node of a combo scene's graph has 6.8 edges on average
# (its nearest neighbours in the bed plane), so 4 message passing steps reach about 24 cm.
# gnn2d_combo_bed_edge75 trains as gnn2d_combo_bed does (its 500 combo samples, data_of;
# the same settings and seed) with 7.5 cm edges (models.<v>.radius): the diagonals too,
# 11.0 edges per node, 4 steps reaching 30 cm. It is ranked on config/bed.yaml's 20 scenes
# of training and combo and planned with on the first 30 evaluation scenes of both.
models:
  gnn2d_combo_bed_edge75: {mode: 2d, features: relative, bed: true, data_of: gnn2d_combo_bed, radius: 0.075}
evaluate:
  main_variant: gnn2d_combo_bed
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_edge75]
ranking:
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_edge75]
