# A workstation: `snakemake --profile profiles/default` (the machine, not the science).
cores: all                 # every core; each shard/evaluation job takes one
printshellcmds: true
rerun-incomplete: true     # a job killed mid-way is rerun, never taken as complete
keep-going: false          # stop at the first failure: a broken step is fixed, not skipped
latency-wait: 5
# Code changes are followed by each rule's own code-hash parameter (robe/workflow/codehash.py),
# so Snakemake's built-in code trigger, which also fires when the checkout moves to another
# folder, is left out: a moved or re-cloned checkout does not recollect its data.
rerun-triggers: [params, input, mtime, software-env]
# One GPU: let at most one training job hold it at a time (remove on a CPU-only machine to
# train several variants in parallel on the CPUs).
# resources: ["gpu=1"]
