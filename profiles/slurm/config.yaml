# A Slurm cluster:
#   snakemake --profile profiles/slurm --workflow-profile none --configfile config/paper.yaml
# `--workflow-profile none`: without it Snakemake also loads profiles/default (it sits where
# a workflow profile is looked for), whose keys win over these: latency-wait 5, not 60, and
# `cores: all`, which caps every rule's threads at the login node's cores.
# Needs snakemake-executor-plugin-slurm (in environment.txt). Run it from a login node with
# a shared filesystem; the tracking store should be an MLflow server there (docs/scale.md).
# A local one-node cluster to try it on, and the test that does: docs/cluster.md.
#
# Give the account and partition here or on the command line, never in the rules:
#   --default-resources slurm_account=my-account slurm_partition=cpu
# A command-line option replaces the profile's whole key (here: all of default-resources),
# which loses nothing, since every submitted rule has its own runtime and mem_mb below.
executor: slurm
jobs: 200                  # jobs queued at once
latency-wait: 60           # shared filesystems lag: wait for outputs to appear
rerun-incomplete: true
retries: 1                 # one resubmission, e.g. after a pre-empted node
default-resources:
  # slurm_account: "my-account"        # set yours here or with --default-resources
  # slurm_partition: "cpu"             # likewise; never in the rules
  runtime: 60              # minutes; for a rule not listed below
  mem_mb: 4000
# One entry per rule that is submitted (mlflow_setup is a localrule: it runs where
# Snakemake runs). runtime in minutes at paper scale (config/paper.yaml); the rules without
# a measured cost (demo_rollout, combine_ensemble, combine_pair, tables, examples, learning_curves,
# ablation, ranking_*, merge_coverage, protocol, calibrate) have generous estimates.
set-resources:
  demo_rollout:
    runtime: 30            # one simulated pick-and-place and its picture
    mem_mb: 2000
  collect_shard:
    runtime: 120           # 50 samples x ~5-7 s, with margin
    mem_mb: 2000
  collect_near:
    runtime: 120           # as collect_shard (measured: 200 s for 50 samples here)
    mem_mb: 2000
  merge_data:
    runtime: 60
    mem_mb: 16000          # 10,000 samples x 2 clouds in memory at paper scale
  collect_round:
    runtime: 120           # 10 scenes x (plan + 4 pick-and-places), with margin
    mem_mb: 4000
  merge_round:
    runtime: 60
    mem_mb: 16000          # every random shard and the rounds so far
  train_model:
    # The rule declares gpu=1, which the plugin turns into `--gpus=1`; name a GPU model with
    # gpu_model: "a100" (gives --gpus=a100:1). The plugin refuses --gres and --gpus in
    # slurm_extra: it sets them itself.
    runtime: 1440          # 250 epochs x 10,000 graphs on one GPU
    mem_mb: 32000
  combine_ensemble:
    runtime: 60            # loads the members, scores the held-out sets
    mem_mb: 8000
  combine_pair:
    runtime: 10            # loads two model files, writes one and logs it
    mem_mb: 4000
  import_model:
    runtime: 10            # copies a model file in and logs it
    mem_mb: 2000
  merge_coverage:
    runtime: 60            # as merge_data, on a coverage head's own shards
    mem_mb: 16000
  train_coverage:
    runtime: 120           # the trunk's predictions once, then the head (measured: 40-80 s
    mem_mb: 16000          # on one core for 400 samples here)
  ppo_first_rollout:
    runtime: 240           # one PPO rollout (n_steps x n_envs pick-and-places, ~3.5 s each)
    mem_mb: 8000
  train_ppo_sim:
    runtime: 2880          # simulator-bound: docs/baselines.md has the core-hours per policy
    mem_mb: 8000
  train_ppo_model:
    runtime: 2880          # the same script as train_ppo_sim, on the learned model
    mem_mb: 8000
  settle_scenes:
    runtime: 30            # 10 scenes x ~5 s settle each, with margin
    mem_mb: 2000
  evaluate:
    runtime: 240
    mem_mb: 4000
  tables:
    runtime: 60            # bootstrap intervals over every record
    mem_mb: 4000
  protocol:
    runtime: 30            # a few bootstrap intervals per recipe
    mem_mb: 4000
  calibrate:
    runtime: 10            # a median and a quantile of the records
    mem_mb: 2000
  readings:
    runtime: 30            # the readings table: a few bootstrap intervals
    mem_mb: 4000
  examples:
    runtime: 60            # re-simulates a few rollouts per method
    mem_mb: 4000
  learning_curves:
    runtime: 30
    mem_mb: 2000
  ablation:
    runtime: 60
    mem_mb: 8000
  ranking_scenes:
    runtime: 30            # 20 scenes x ~3 s settle each, with margin
    mem_mb: 2000
  ranking_fixed:
    runtime: 120           # 20 scenes x 11 pick-and-places x ~5 s, with margin
    mem_mb: 2000
  ranking_variant:
    runtime: 60            # 20 scenes x (a plan + 3 pick-and-places)
    mem_mb: 4000
  ranking_table:
    runtime: 10
    mem_mb: 2000
set-threads:
  train_model: 8           # data loading and CPU-side work next to the GPU
