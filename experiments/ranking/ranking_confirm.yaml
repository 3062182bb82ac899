# ranking.yaml's two variants closest to geometric on combo, planned with on all 50 of the
# main rows' combo scenes, paired with geometric and gnn2d. On top of the default
# configuration and ranking.yaml:
#   snakemake results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml experiments/ranking/ranking.yaml experiments/ranking/ranking_confirm.yaml
# Findings: experiments/ranking/README.md.
evaluate:
  variants: [gnn2d, gnn2d_combo, gnn2d_body]
  variant_distributions: [combo]
  row_rollouts: {variants: 50}
