# Default configuration: the whole paper's evaluation, sized to finish in one sitting on a
# 2-core machine without a GPU (each part sized by what it must decide; docs/scale.md).
# Every key is documented in config/schema.yaml; config/full.yaml holds the larger grid this
# default was cut from, config/paper.yaml paper scale.
# The planner, PPO and training settings default to the code's (robe.planning.settings,
# robe.baselines.ppo.config, robe.model.settings); `robe config` prints every value in effect.

# What a run costs: the `cost` entry, from the default run's `time make run` and benchmark
# files (experiments/default_run/README.md has the stage table and the machine).
cost: "115.7 min wall for `make run` from a fresh clone on 2 cores (AMD EPYC, venv included); 3.68 core-hours of jobs; about 0.54 h on 16 cores (bench/workflow.py)"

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
# samples. Training uses the "training" distribution: 500 samples, 400 of them in the training
# split, where the measured data-size curve stops rising (experiments/datasize). The small
# held-out sets of the others measure how the model generalises. Four pulls per settled scene
# (each on a fork of it) pay a quarter of the settles; measured against one pull at the same
# size and training, the model agrees and plans the same (experiments/datasize).
data:
  shards:
    training: 10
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
# threads = CPU threads of a training job (and its Snakemake threads). One thread: on two
# cores a two-thread training waits for both to be free while one-core jobs keep coming,
# and one thread per job keeps both cores busy (experiments/run_cost).
train:
  threads: 1

# Model variants trained side by side (results/models/{variant}/). Keys per variant:
# mode (2d/3d), observation (surface/vertices), features (absolute/relative), train_samples
# (null = all), hidden, steps (message passing), and any key of `train` to override it.
# A variant may also take a named recipe of config/recipes.yaml (recipe: gnn2d_bed) and
# override its keys; the ones below are written out so that the default reads on its own.
# The 2D models see nodes from the grasp (features: relative): in the model ablation
# (experiments/ablation) that planned best off the training distribution.
# The dynamics model, gnn2d_bed, also gives every node its signed distance to the mattress's
# edges (bed: true), trained on the same training data as the paper; gnn2d is the cloth-only
# model the paper describes, a labelled row (experiments/bed_main). Every variant listed
# here is trained. The 3D model and the 100-sample row are config/full.yaml's, left out to
# keep the default within one sitting on two cores (docs/scale.md).
# The main variant, coverage, plans on what is scored: a head on gnn2d_bed's predicted nodes
# (frozen) that gives each body point its probability of being covered, learnt from four
# random training and four combo shards of its own that the trunk never saw. Judged by three
# trainings of each against gnn2d_bed's three on 100 combo and 50 training scenes of a scene
# stream no choice used, it planned better on combo (experiments/coverage_model).
models:
  coverage: {coverage_of: gnn2d_bed, coverage_shards: {training: 4, combo: 4}}
  gnn2d_bed: {mode: 2d, features: relative, bed: true}
  gnn2d: {mode: 2d, features: relative}

# PPO baseline: one policy per target (paper Sec. IV-B: 1,000,000 timesteps, [100, 100]).
# One timestep is one simulated pick-and-place, so the default budget (100 timesteps: one
# PPO update) is sized to finish on a laptop, not to converge. Sized with
# bench/ppo_budget.py (experiments/ppo_budget): a second update does not change the score,
# so it is not paid for; a smaller update scores less, so the update keeps 100.
ppo: {}

# PPO on the learned dynamics model (an extra row): one model prediction per timestep, so
# the policies can train to a plateau; the pool is settled training scenes from the data.
# Sized with bench/ppo_budget.py --env model (experiments/ppo_budget): the snapshots score
# what the longest training does well before 30,000 timesteps, and the actions settle there.
ppo_model:
  model: gnn2d_bed
  timesteps: 30000
  n_steps: 1000
  batch_size: 100
  pool_size: 256

# CMA-ES planner (paper Sec. III-D): 38 iterations x population 8, stop at O >= 95.
plan: {}

# The evaluation grid (paper Sec. IV): methods x distributions on scenes and targets shared
# by every method; targets cycle through the ten. One job per group and distribution
# (shards x rollouts_per_shard rollouts), so each pays its process start once. RoBE's main
# row against geometric needs the most paired scenes: 50 on training and combo, 30
# elsewhere. The rows whose gaps are wide decide on the first scenes of the same shards
# (row_rollouts): the reference objective and the other model variants on 20, the PPO rows
# (far below the others) on 10; the other variants on training and combo only.
evaluate:
  methods: [robe, geometric, ppo_sim, ppo_model]
  variants: [coverage, gnn2d_bed, gnn2d]
  main_variant: coverage
  # The main planner plans on the predicted F-score from the geometric action (the reading
  # whose upper bound and model-planned F1 measured best, experiments/objective), with 6
  # CMA-ES generations of 8, which plan the coverage model as well as the paper's 38 in a
  # sixth of the time (experiments/coverage_model); the reference code's objective, with the
  # paper's 38 generations, stays as a labelled row.
  readings: [fscore-warm-iterations6, reference-iterations38]
  distributions: [training, body, pose, blanket, combo]
  shards: 1
  variant_shards: 1
  variant_distributions: [training, combo]
  rollouts_per_shard: {training: 50, body: 30, pose: 30, blanket: 30, combo: 50}
  row_rollouts: {readings: 20, variants: 20, ppo_sim: 10, ppo_model: 10}
  action_space: sim
