# RoBE workflow: wiring only. Stage logic lives in robe/, rules in rules/*.smk.
#
# Path conventions (all under the working directory; outputs are functions of wildcards):
#   results/demo/rollout.npz, results/demo/rollout.png    one simulated rollout
#   logs/{rule}/{wildcards}.log                           every rule's log
#   benchmarks/{rule}/{wildcards}.tsv                     heavy rules' benchmarks
from snakemake.utils import min_version

min_version("9.0")


configfile: os.path.join(workflow.basedir, "config", "config.yaml")


include: "rules/common.smk"
include: "rules/demo.smk"


rule all:
    input:
        "results/demo/rollout.npz",
        "results/demo/rollout.png",
