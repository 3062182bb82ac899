# The evaluation grid: every group of methods x distribution, sharded, on paired seeds. Each
# shard's scenes are settled once (settle_scenes) and restored by every group. The scenes'
# base seed is the workflow's unless evaluate.scene_seed draws a stream of their own.
SCENE_SEED = config["evaluate"].get("scene_seed", config["seed"])


rule settle_scenes:
    output:
        scenes="results/scenes/{distribution}/shard-{shard}.npz",
        sidecar="results/scenes/{distribution}/shard-{shard}.json",
    log:
        "logs/settle_scenes/{distribution}-{shard}.log",
    benchmark:
        "benchmarks/settle_scenes/{distribution}-{shard}.tsv"
    params:
        rollouts=lambda wildcards: grid.shard_rollouts(config, wildcards.distribution),
        seed=SCENE_SEED,
        sim=config["sim"],
        code=script_hash("settle_scenes"),
    threads: 1
    script:
        "scripts/settle_scenes.py"


rule evaluate:
    input:
        unpack(evaluation_inputs),
        scenes="results/scenes/{distribution}/shard-{shard}.npz",
        store="results/mlflow/experiment.json",
    output:
        "results/eval/{group}/{distribution}/shard-{shard}.parquet",
    log:
        "logs/evaluate/{group}-{distribution}-{shard}.log",
    benchmark:
        "benchmarks/evaluate/{group}-{distribution}-{shard}.tsv"
    params:
        methods=group_methods,
        rollouts=lambda wildcards: grid.group_rollouts(config, wildcards.group, wildcards.distribution),
        seed=SCENE_SEED,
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
