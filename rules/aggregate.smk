# On-policy data aggregation (config key `aggregation`): round r plans with the round r-1
# model on fresh scenes of aggregation.distribution, then <base>_r<r> trains on the base's
# data and every round so far (train_model, with the round's manifest); a variant with
# extra_shards or shards_of (such as <base>_random, the rounds' equal-budget control) on a
# random dataset of its own.


rule collect_round:
    wildcard_constraints:
        variant=constraint(ROUNDS),
    input:
        model=previous_round("model.pt"),
        run=previous_round("run.json"),
        store="results/mlflow/experiment.json",
    output:
        npz="results/data/rounds/{variant}/shard-{shard}.npz",
        meta="results/data/rounds/{variant}/shard-{shard}.json",
    log:
        "logs/collect_round/{variant}-{shard}.log",
    benchmark:
        "benchmarks/collect_round/{variant}-{shard}.tsv"
    params:
        round=round_number,
        distribution=config["aggregation"]["distribution"],
        scenes=config["aggregation"]["scenes_per_shard"],
        actions_per_scene=config["aggregation"]["actions_per_scene"],
        planner=round_planner(config),
        action_space=config["evaluate"]["action_space"],
        plan=config["plan"],
        sim=config["sim"],
        seed=config["seed"],
        tracking=config["mlflow"],
        code=script_hash("collect_round"),
    threads: 1
    script:
        "scripts/collect_round.py"


rule merge_round:
    wildcard_constraints:
        variant=constraint(ROUNDS + EXTRA),
    input:
        npz=round_shards("npz"),
        meta=round_shards("json"),
    output:
        manifest="results/data/rounds/{variant}/manifest.json",
    log:
        "logs/merge_round/{variant}.log",
    params:
        split=config["data"]["split"],
        code=script_hash("merge_data"),
    threads: 1
    script:
        "scripts/merge_data.py"
