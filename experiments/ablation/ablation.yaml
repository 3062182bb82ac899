# The model ablation: which observation and node features hold up off the training
# distribution. Three variants trained on the same data and planned with on the same 50 scenes
# per distribution (the first 5 evaluation shards); gnn2d_vertices, the reference's observation
# (mesh vertices) with the paper's features, is the baseline row; gnn2d_relative has the default
# gnn2d's settings. On top of the default configuration at config/full.yaml's sizes:
#   snakemake results/ablation/ablation.md --cores 2 --configfile config/full.yaml experiments/ablation/ablation.yaml
# Findings: experiments/ablation/README.md.
models:
  gnn2d_vertices: {mode: 2d, observation: vertices}
  gnn2d_surface: {mode: 2d, observation: surface}
  gnn2d_relative: {recipe: gnn2d}
evaluate:
  methods: [robe]
  variants: [gnn2d_vertices, gnn2d_surface, gnn2d_relative]
  main_variant: gnn2d_vertices
  readings: [reference]
  distributions: [blanket, combo]
  variant_distributions: [blanket, combo]
  shards: 5
  variant_shards: 5
