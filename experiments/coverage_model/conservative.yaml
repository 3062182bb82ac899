# Conservative training of the coverage head (after Conservative Objective Models): the
# protocol's head (cov_mix's data: four training and four combo shards the trunk never saw)
# with a penalty on its expected F1 of the candidates it would pick on each settled scene
# (4 per target around the geometric rule's action, the planner's first step) against its
# expected F1 of the scene's own pulls, at three weights. No planning: each head's
# metrics.json (its pull order and regret on the trunk's test split and combo, and how much
# higher it rates its picks than the data, fit.pick_gap) chooses the weight that the
# protocol (conservative_protocol.yaml) confirms. On top of the default configuration and
# heads.yaml:
#   snakemake results/models/cov_cons01/metrics.json results/models/cov_cons05/metrics.json \
#     results/models/cov_cons2/metrics.json \
#     --cores 2 --configfile config/config.yaml experiments/coverage_model/heads.yaml \
#     experiments/coverage_model/conservative.yaml
# Findings: experiments/coverage_model/README.md.
models:
  cov_cons01: {coverage_of: gnn2d_bed_shipped, coverage_shards: {training: 4, combo: 4}, conservative: 0.1}
  cov_cons05: {coverage_of: gnn2d_bed_shipped, coverage_shards: {training: 4, combo: 4}, conservative: 0.5}
  cov_cons2: {coverage_of: gnn2d_bed_shipped, coverage_shards: {training: 4, combo: 4}, conservative: 2.0}
