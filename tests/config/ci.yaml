# Tiny override for CI: changes only sizes (sample counts, epochs, planner iterations,
# rollouts) of the default configuration, so the whole workflow runs end to end in minutes.
data:
  shards: {training: 2, body: 1, pose: 1, blanket: 1, combo: 1}
  samples_per_shard: 3
plan:
  iterations: 3
  population: 4
models:
  coverage: {coverage_shards: {training: 1, combo: 1}, epochs: 2}
train:
  epochs: 2
  batch_size: 4
  threads: 1
ppo:
  timesteps: 4
  n_steps: 2
  batch_size: 2
  n_epochs: 1
  pool_size: 1
ppo_model:
  timesteps: 16
  n_steps: 8
  batch_size: 4
  n_epochs: 1
  pool_size: 2
evaluate:
  shards: 1
  variant_shards: 1
  rollouts_per_shard: 1
