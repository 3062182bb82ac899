# Paper scale (paper Sec. III-B and IV): 10,000 training samples. Use on a cluster or a big machine:
#   snakemake --configfile config/paper.yaml --profile profiles/slurm
# Only what differs from config/config.yaml is listed.
data:
  # 200 shards x 50 samples = 10,000 training samples; 500 held-out samples per other distribution.
  shards: {training: 200, body: 10, pose: 10, blanket: 10, combo: 10}
  samples_per_shard: 50

# The reference's training recipe (paper Sec. III-B): 250 epochs, batch 100, lr 1e-4.
train:
  epochs: 250
  batch_size: 100
  lr: 0.0001

# The variants worth training side by side (2D against 3D, data size), beside the default's.
models:
  gnn3d: {mode: 3d}
  gnn2d_bed_n100: {recipe: gnn2d_bed, train_samples: 100}

# The reference's PPO budget: 1,000,000 one-step episodes per policy (one simulated
# pick-and-place each), SB3's default rollout and minibatch sizes.
ppo:
  timesteps: 1000000
  n_steps: 2048
  batch_size: 64
  pool_size: 64

# 500 rollouts per method x distribution cell: 10 shards x 50 (250 for the other variants),
# every row on every scene.
evaluate:
  variants: [coverage, gnn2d_bed, gnn2d, gnn3d, gnn2d_bed_n100]
  shards: 10
  variant_shards: 5
  row_rollouts: {readings: null, variants: null, ppo_sim: null, ppo_model: null}
  rollouts_per_shard: 50
  variant_distributions: [training, body, pose, blanket, combo]
