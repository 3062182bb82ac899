# The shipped model's calibration on all five distributions: protocol.yaml's scenes (scene
# stream 2) with body, pose and blanket added for the main row and geometric (50 scenes
# each, in two shards), so that rule calibrate fits one pooled calibration on the shipped
# model's plans of every distribution and reports, per distribution, how it does on the
# shards it was not fitted on (held_out: bias and the share of simulated F1 inside the
# interval). On top of the default configuration and protocol.yaml:
#   snakemake results/models/gnn2d_bed_shipped/calibration.json --cores 2 \
#     --configfile config/config.yaml experiments/coverage_model/protocol.yaml \
#     experiments/coverage_model/calibration.yaml
# Findings: experiments/coverage_model/README.md.
evaluate:
  distributions: [training, body, pose, blanket, combo]
  rollouts_per_shard: {training: 25, body: 25, pose: 25, blanket: 25, combo: 50}
