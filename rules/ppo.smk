# PPO baseline: one policy per target, trained in the simulator.


rule train_ppo:
    input:
        store="results/mlflow/experiment.json",
    output:
        policy="results/ppo/{target}/policy.pt",
        run="results/ppo/{target}/run.json",
    log:
        "logs/train_ppo/{target}.log",
    benchmark:
        "benchmarks/train_ppo/{target}.tsv"
    params:
        ppo=ppo_settings,
        tracking=config["mlflow"],
        sim=config["sim"],
        code=script_hash("train_ppo"),
    threads: 1
    resources:
        gpu=0,
    script:
        "scripts/train_ppo.py"
