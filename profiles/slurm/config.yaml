# A Slurm cluster: `snakemake --profile profiles/slurm --configfile config/paper.yaml`.
# Needs snakemake-executor-plugin-slurm (in environment.txt). Run it from a login node with
# a shared filesystem; the tracking store should be an MLflow server there (see README).
executor: slurm
jobs: 200                  # jobs queued at once
latency-wait: 60           # shared filesystems lag: wait for outputs to appear
rerun-incomplete: true
retries: 1                 # one resubmission, e.g. after a pre-empted node
default-resources:
  # slurm_account: "my-account"        # set yours here or with --default-resources
  # slurm_partition: "cpu"             # likewise; never in the rules
  runtime: 60              # minutes
  mem_mb: 4000
set-resources:
  collect_shard:
    runtime: 120           # 50 samples x ~5-7 s, with margin
    mem_mb: 2000
  merge_data:
    runtime: 60
    mem_mb: 16000          # 10,000 samples x 2 clouds in memory at paper scale
  train_model:
    runtime: 1440          # 250 epochs x 10,000 graphs on one GPU
    mem_mb: 32000
    slurm_extra: "'--gres=gpu:1'"   # the rule declares gpu=1
  train_ppo:
    runtime: 2880          # simulator-bound: see README for core-hours per policy
    mem_mb: 8000
  evaluate:
    runtime: 240
    mem_mb: 4000
set-threads:
  train_model: 8           # data loading and CPU-side work next to the GPU
