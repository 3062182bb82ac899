# Would more data pay for the adopted recipe? The coverage head's data-size curve: the
# short-search protocol's recipe (the head on the shipped trunk, planned with 6 CMA-ES
# generations) learning from 2 random training and 2 combo shards of its own (about 200
# samples) and from 8 and 8 (about 800), two seeds each, beside the adopted 4 and 4 (about
# 400, three seeds: coverage_short). The larger sets hold the smaller ones' shards (the
# head's shards are numbered from the same start). Same 50 training and 100 combo scenes of
# scene stream 2, judged by the same rule against the main row's three seeds. On top of the
# protocol, the mixture and the short search:
#   snakemake results/tables/protocol.md --cores 2 --configfile config/config.yaml \
#     experiments/coverage_model/protocol.yaml experiments/mixture/mixture.yaml \
#     experiments/coverage_model/short_search.yaml experiments/coverage_model/head_datasize.yaml
# Findings: experiments/coverage_model/README.md.
models:
  cov6_d2_s0: {coverage_of: gnn2d_bed_shipped, coverage_shards: {training: 2, combo: 2}, seed: 0}
  cov6_d2_s1: {coverage_of: gnn2d_bed_shipped, coverage_shards: {training: 2, combo: 2}, seed: 1}
  cov6_d8_s0: {coverage_of: gnn2d_bed_shipped, coverage_shards: {training: 8, combo: 8}, seed: 0}
  cov6_d8_s1: {coverage_of: gnn2d_bed_shipped, coverage_shards: {training: 8, combo: 8}, seed: 1}
evaluate:
  variants: [gnn2d_bed_shipped, main_s1, main_s2, cov_s0, cov_s1, cov_s2, mix_s0, mix_s1, mix_s2, cov6_s0, cov6_s1, cov6_s2, cov6_d2_s0, cov6_d2_s1, cov6_d8_s0, cov6_d8_s1]
  variant_readings:
    cov6_d2_s0: [fscore-warm-iterations6]
    cov6_d2_s1: [fscore-warm-iterations6]
    cov6_d8_s0: [fscore-warm-iterations6]
    cov6_d8_s1: [fscore-warm-iterations6]
  protocol:
    recipes:
      coverage_short_200: [cov6_d2_s0, cov6_d2_s1]
      coverage_short_800: [cov6_d8_s0, cov6_d8_s1]
    planners:
      coverage_short_200: fscore-warm-iterations6
      coverage_short_800: fscore-warm-iterations6
