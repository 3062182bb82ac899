# The larger grid the default was cut from: 100 paired scenes per main cell (10 shards x 10),
# 50 for the other model variants, 1,200 training samples, the 3D model and the 100-sample
# row beside the default's two, and the PPO budgets measured flat before the default was
# sized to one sitting. Only what differs from config/config.yaml is listed. On a workstation or a cluster:
#
#   snakemake --cores 16 --configfile config/full.yaml
#
# Its `cost` is projected from the default run's jobs (bench/workflow.py --project
# config/full.yaml), without the two models the default does not train (gnn3d,
# gnn2d_bed_n100: no job of its run to scale them from).
cost: "projected 7.4 core-hours without gnn3d and gnn2d_bed_n100: about 3.7 h on 2 cores, 0.85 h on 16 (bench/workflow.py --project, from the default run's jobs)"
data:
  shards: {training: 24}
train:
  threads: 2
# Trained beside the default's gnn2d_bed and gnn2d (dicts merge with the default's).
models:
  gnn3d: {mode: 3d}
  gnn2d_bed_n100: {recipe: gnn2d_bed, train_samples: 100}
ppo:
  timesteps: 100
  n_steps: 100
ppo_model:
  timesteps: 100000
evaluate:
  variants: [coverage, gnn2d_bed, gnn2d, gnn3d, gnn2d_bed_n100]
  shards: 10
  variant_shards: 5
  rollouts_per_shard: 10
  row_rollouts: {readings: null, variants: null, ppo_sim: null, ppo_model: null}
