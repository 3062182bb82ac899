# What the model learns from and what it sees: three variants beside the default gnn2d, each
# with its settings and 500 samples (gnn2d_combo on 10 combo shards, gnn2d_body seeing the
# person, gnn2d_cover with the coverage loss at weight 0.2), ranked on 20 scenes each of
# training and combo and planned with on the first 30 of both. On top of the default
# configuration:
#   snakemake results/tables/ranking.md results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml experiments/ranking/ranking.yaml
# Findings: experiments/ranking/README.md.
models:
  gnn2d_combo: {recipe: gnn2d, shards_of: {combo: 10}}
  gnn2d_body: {recipe: gnn2d, body: true}
  gnn2d_cover: {recipe: gnn2d, coverage_weight: 0.2}
evaluate:
  main_variant: gnn2d  # the cloth-only model these were measured beside
  variants: [gnn2d, gnn2d_combo, gnn2d_body, gnn2d_cover]
  row_rollouts: {variants: 30}
ranking:
  variants: [gnn2d, gnn2d_combo, gnn2d_body, gnn2d_cover]
