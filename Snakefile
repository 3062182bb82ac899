# RoBE workflow: wiring only. Stage logic lives in robe/, rules in rules/*.smk.
#
# Path conventions (all under the working directory; outputs are functions of wildcards):
#   results/demo/rollout.npz, results/demo/rollout.png    one simulated rollout
#   results/data/{distribution}/shard-{shard}.npz|.json   collected samples + sidecar
#   results/data/{distribution}/manifest.json             merged dataset: shards, split, mesh
#   results/data/rounds/{variant}/shard-{shard}.npz|.json  an aggregation round's samples
#   results/data/rounds/{variant}/manifest.json           random data + the rounds so far
#   results/scenes/{distribution}/shard-{shard}.npz|.json the evaluation's settled scenes
#   results/mlflow/mlflow.db, results/mlflow/experiment.json  the tracking store
#   results/models/{variant}/model.pt|run.json|metrics.json   trained dynamics models
#   results/models/{variant}/calibration.json                 its plans' predicted-F1 calibration
#   results/ppo/{env}/{target}/policy.pt|run.json             PPO policies (env: sim, model)
#   results/ppo/sim/first_rollout.npz                         the rollout every policy shares
#   results/eval/{group}/{distribution}/shard-{shard}.parquet per-rollout records
#   results/tables/table1|table2|differences.{csv,md,tex}     the paper's tables, ours beside
#   results/tables/readings.{csv,md}                          objective readings vs their ceiling
#   results/ranking/scenes|fixed|models/...                 the ranking measurement
#   results/tables/ranking.{csv,md}                           its table, one row per model
#   results/tables/protocol.{csv,md}                          recipes by their seeds' mean
#   results/data/coverage/{variant}/manifest.json         a coverage head's own shards
#   results/figures/*.png                                     figures for the report
#   logs/{rule}/{wildcards}.log                           every rule's log
#   benchmarks/{rule}/{wildcards}.tsv                     heavy rules' benchmarks
from snakemake.utils import min_version

min_version("9.0")


configfile: os.path.join(workflow.basedir, "config", "config.yaml")


report: "report/workflow.rst"


include: "rules/common.smk"
include: "rules/demo.smk"
include: "rules/collect.smk"
include: "rules/train.smk"
include: "rules/aggregate.smk"
include: "rules/ppo.smk"
include: "rules/evaluate.smk"
include: "rules/tables.smk"
include: "rules/ablation.smk"
include: "rules/ranking.smk"


rule all:
    input:
        "results/demo/rollout.npz",
        "results/demo/rollout.png",
        expand("results/data/{distribution}/manifest.json", distribution=grid.collected_distributions(config)),
        expand("results/models/{variant}/model.pt", variant=VARIANTS),
        "results/tables/table1.md",
        "results/tables/table2.md",
        grid.readings_outputs(config),
        "results/figures/examples.png",
        "results/figures/ppo_learning_curves.png",
        ["results/tables/ranking.md"] if config["ranking"]["variants"] else [],
        ["results/tables/protocol.md"] if config["evaluate"]["protocol"].get("recipes") else [],
        # the main variant's calibration, which docs/ship_model.py ships beside it
        (
            [f"results/models/{config['evaluate']['main_variant']}/calibration.json"]
            if "robe" in config["evaluate"]["methods"]
            else []
        ),
