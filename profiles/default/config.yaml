# A workstation: `snakemake --profile profiles/default` (the machine, not the science).
cores: all                 # every core; each shard/evaluation job takes one
printshellcmds: true
rerun-incomplete: true     # a job killed mid-way is rerun, never taken as complete
keep-going: false          # stop at the first failure: a broken step is fixed, not skipped
latency-wait: 5
# One GPU: let at most one training job hold it at a time (remove on a CPU-only machine to
# train several variants in parallel on the CPUs).
# resources: ["gpu=1"]
