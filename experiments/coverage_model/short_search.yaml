# Does a shorter search lose anything with the coverage heads? The protocol's three heads
# (read from their files, so that their rows are new ones) planned with 6 CMA-ES
# generations of 8, about a sixth of the planning time, beside the paper's 38, on the same
# scenes, judged by the same rule against the main row's three seeds: the shorter search
# becomes the default only if its recipe is adopted too. On top of the protocol and the
# mixture overlay (which trains the main row's other two seeds):
#   snakemake results/tables/protocol.md --cores 2 --configfile config/config.yaml \
#     experiments/coverage_model/protocol.yaml experiments/mixture/mixture.yaml \
#     experiments/coverage_model/short_search.yaml
# Findings: experiments/coverage_model/README.md.
models:
  cov6_s0: {file: results/models/cov_s0/model.pt}
  cov6_s1: {file: results/models/cov_s1/model.pt}
  cov6_s2: {file: results/models/cov_s2/model.pt}
evaluate:
  variants: [gnn2d_bed_shipped, main_s1, main_s2, cov_s0, cov_s1, cov_s2, mix_s0, mix_s1, mix_s2, cov6_s0, cov6_s1, cov6_s2]
  variant_readings:
    cov6_s0: [fscore-warm-iterations6]
    cov6_s1: [fscore-warm-iterations6]
    cov6_s2: [fscore-warm-iterations6]
  protocol:
    recipes:
      coverage_short: [cov6_s0, cov6_s1, cov6_s2]
    planners: {coverage_short: fscore-warm-iterations6}
