# Tiny override for CI: changes only sizes (sample counts, epochs, rollouts) of the default
# configuration, so the whole workflow runs end to end in a few minutes.
data:
  shards: {training: 2, body: 1, pose: 1, blanket: 1, combo: 1}
  samples_per_shard: 3
train:
  epochs: 2
  batch_size: 4
  threads: 1
