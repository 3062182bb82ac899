# The decisive size for the two variants of config/ranking.yaml closest to beating geometric
# on combo (+0.045 and +0.044 at 30 pairs, intervals across 0): all 50 of the main rows'
# combo scenes, paired with geometric and gnn2d (docs/model.md, "Ranking the variants"):
#   snakemake results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml config/ranking.yaml config/ranking_confirm.yaml
evaluate:
  variants: [gnn2d, gnn2d_combo, gnn2d_body]
  variant_distributions: [combo]
  row_rollouts: {variants: 50}
