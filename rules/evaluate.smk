# The evaluation grid: every group of methods x distribution, sharded, on paired seeds.


rule evaluate:
    input:
        unpack(evaluation_inputs),
        store="results/mlflow/experiment.json",
    output:
        "results/eval/{group}/{distribution}/shard-{shard}.parquet",
    log:
        "logs/evaluate/{group}-{distribution}-{shard}.log",
    benchmark:
        "benchmarks/evaluate/{group}-{distribution}-{shard}.tsv"
    params:
        methods=group_methods,
        rollouts=config["evaluate"]["rollouts_per_shard"],
        seed=config["seed"],
        action_space=config["evaluate"]["action_space"],
        plan=config["plan"],
        multistep=config["multistep"],
        diagnostics=grid.diagnostics(config),
        sim=config["sim"],
        tracking=config["mlflow"],
        code=script_hash("evaluate"),
    threads: 1
    script:
        "scripts/evaluate.py"
