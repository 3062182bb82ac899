# Default configuration: sized for a workstation without a GPU.
# Every key is documented in config/schema.yaml; config/paper.yaml holds paper scale.
# The planner, PPO and training settings default to the code's (robe.planning.settings,
# robe.baselines.ppo.config, robe.model.settings); `robe config` prints every value in effect.

# Base seed: every random draw of the workflow derives from it.
seed: 0

# Overrides of the simulator's settings (robe.sim.SimSettings); empty = tuned defaults.
sim: {}

# One simulated rollout with a picture, to see the simulator at work.
demo:
  distribution: training
  seed: 0
  action: [0.0, 0.95, 0.0, 0.05]

# Random-interaction data (paper Sec. III-A): per distribution, shards x samples_per_shard
# samples. Training uses the "training" distribution; the small held-out sets of the others
# measure how the model generalises. Four pulls per settled scene (each on a fork of it) pay
# a quarter of the settles; measured against one pull at the same size and training, the
# model agrees and plans the same (docs/data.md).
data:
  shards:
    training: 24
    body: 1
    pose: 1
    blanket: 1
    combo: 1
  samples_per_shard: 50
  actions_per_scene: 4
  max_retries: 200
  split:
    seed: 0
    val_fraction: 0.1
    test_fraction: 0.1

# Point cloud -> graph (paper Sec. III-B): voxel size and edge radius, metres.
graph:
  voxel: 0.05
  radius: 0.06

# Experiment tracking: an explicit store (never MLflow's CWD-dependent default).
mlflow:
  uri: sqlite:///results/mlflow/mlflow.db
  artifact_root: results/mlflow/artifacts
  experiment: robe

# Dynamics-model training, shared by every variant (a variant may override any key);
# threads = CPU threads of a training job (and its Snakemake threads).
train:
  threads: 2

# Model variants trained side by side (results/models/{variant}/). Keys per variant:
# mode (2d/3d), observation (surface/vertices), features (absolute/relative), train_samples
# (null = all), hidden, steps (message passing), and any key of `train` to override it.
# The 2D models see nodes from the grasp (features: relative): in the model ablation
# (config/ablation.yaml, docs/model.md) that planned best off the training distribution.
models:
  gnn2d: {mode: 2d, features: relative}
  gnn3d: {mode: 3d}
  gnn2d_n100: {mode: 2d, features: relative, train_samples: 100}

# PPO baseline: one policy per target (paper Sec. IV-B: 1,000,000 timesteps, [100, 100]).
# One timestep is one simulated pick-and-place, so the default budget (100 timesteps: one
# PPO update) is sized to finish on a laptop, not to converge. Measured with
# bench/ppo_budget.py, a policy scores the same after 100 timesteps as after 200 (F1 within
# 0.001 on 20 paired scenes, two targets), so the second update is not paid for.
ppo: {}

# PPO on the learned dynamics model (an extra row): one model prediction per timestep, so
# the policies can train to a plateau; the pool is settled training scenes from the data.
ppo_model:
  model: gnn2d
  timesteps: 100000
  n_steps: 1000
  batch_size: 100
  pool_size: 256

# CMA-ES planner (paper Sec. III-D): 38 iterations x population 8, stop at O >= 95.
plan: {}

# The evaluation grid (paper Sec. IV): methods x distributions, shards x rollouts_per_shard
# rollouts per cell (100 for the main rows; 50 for the other model variants, on the training
# and combo distributions only) on scenes and targets shared by every method; targets cycle
# through the ten.
evaluate:
  methods: [robe, geometric, ppo_sim, ppo_model]
  variants: [gnn2d, gnn3d, gnn2d_n100]
  main_variant: gnn2d
  # The main planner plans on the predicted F-score from the geometric action (the reading
  # whose upper bound and model-planned F1 measured best, docs/planning.md); the reference
  # code's objective stays as a labelled row.
  readings: [fscore-warm, reference]
  distributions: [training, body, pose, blanket, combo]
  shards: 10
  variant_shards: 5
  variant_distributions: [training, combo]
  rollouts_per_shard: 10
  action_space: sim
