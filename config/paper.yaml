# Paper scale (SPEC 4 and 7): 10,000 training samples. Use on a cluster or a big machine:
#   snakemake --configfile config/paper.yaml --profile profiles/slurm
# Only what differs from config/config.yaml is listed.
data:
  # 200 shards x 50 samples = 10,000 training samples; 500 held-out samples per other distribution.
  shards: {training: 200, body: 10, pose: 10, blanket: 10, combo: 10}
  samples_per_shard: 50
