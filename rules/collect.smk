# Random-interaction data: one job per shard, then one merge per distribution.


rule collect_shard:
    output:
        npz="results/data/{distribution}/shard-{shard}.npz",
        meta="results/data/{distribution}/shard-{shard}.json",
    log:
        "logs/collect_shard/{distribution}-{shard}.log",
    benchmark:
        "benchmarks/collect_shard/{distribution}-{shard}.tsv"
    params:
        samples=config["data"]["samples_per_shard"],
        actions_per_scene=config["data"]["actions_per_scene"],
        max_retries=config["data"]["max_retries"],
        seed=config["seed"],
        sim=config["sim"],
        code=script_hash("collect_shard"),
    threads: 1
    # The data gates every model, and the models every RoBE and PPO (model) job: a rule's
    # priority is not passed on to the jobs it waits for, so the data carries the trainings'.
    priority: 10
    script:
        "scripts/collect_shard.py"


# A variant's own shards with a share of the pulls near the geometric rule's action
# (models.<v>.near_rule): the same scene-seed stream as the random shards of those numbers.
rule collect_near:
    wildcard_constraints:
        variant=constraint(NEAR),
    output:
        npz="results/data/rounds/{variant}/{distribution}-{shard}.npz",
        meta="results/data/rounds/{variant}/{distribution}-{shard}.json",
    log:
        "logs/collect_near/{variant}-{distribution}-{shard}.log",
    benchmark:
        "benchmarks/collect_near/{variant}-{distribution}-{shard}.tsv"
    params:
        samples=config["data"]["samples_per_shard"],
        actions_per_scene=config["data"]["actions_per_scene"],
        max_retries=config["data"]["max_retries"],
        seed=config["seed"],
        sim=config["sim"],
        near=lambda wildcards: grid.near_settings(config, wildcards.variant),
        code=script_hash("collect_near"),
    threads: 1
    priority: 10
    script:
        "scripts/collect_near.py"


rule merge_data:
    input:
        npz=shard_files("npz"),
        meta=shard_files("json"),
    output:
        manifest="results/data/{distribution}/manifest.json",
    log:
        "logs/merge_data/{distribution}.log",
    params:
        split=config["data"]["split"],
        code=script_hash("merge_data"),
    threads: 1
    priority: 10
    script:
        "scripts/merge_data.py"
