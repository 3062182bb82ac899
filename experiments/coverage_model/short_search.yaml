# Does a shorter search lose anything with the coverage heads? The protocol's three heads
# planned with 6 CMA-ES generations of 8 (about a sixth of the planning time) beside the
# paper's 38, on the same scenes, judged by the same rule against the main row's three
# seeds: the shorter search becomes the default only if its recipe is adopted too. On top
# of the protocol and the mixture overlay (which trains the main row's other two seeds):
#   snakemake results/tables/protocol.md --cores 2 --configfile config/config.yaml \
#     experiments/coverage_model/protocol.yaml experiments/mixture/mixture.yaml \
#     experiments/coverage_model/short_search.yaml
# Findings: experiments/coverage_model/README.md.
evaluate:
  variant_readings:
    cov_s0: [fscore-warm, fscore-warm-iterations6]
    cov_s1: [fscore-warm, fscore-warm-iterations6]
    cov_s2: [fscore-warm, fscore-warm-iterations6]
  protocol:
    recipes:
      coverage_short: [cov_s0, cov_s1, cov_s2]
    planners: {coverage_short: fscore-warm-iterations6}
