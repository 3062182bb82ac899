# PPO baselines: one policy per target, trained in the simulator (the paper's) and on the
# learned dynamics model.


# Every target's policy starts from the same weights on the same pooled scenes, so its
# rollout before the first update is the same simulation for all targets: simulated once
# here, read by each training (robe.baselines.ppo.outcomes). The default budget is that one
# rollout, so the ten trainings simulate nothing of their own.
rule ppo_first_rollout:
    output:
        outcomes="results/ppo/sim/first_rollout.npz",
    log:
        "logs/ppo_first_rollout/sim.log",
    benchmark:
        "benchmarks/ppo_first_rollout/sim.tsv"
    params:
        # the budget decides how many rollouts follow, not what the first one holds
        ppo={k: v for k, v in ppo_settings("ppo").items() if k != "timesteps"},
        sim=config["sim"],
        code=script_hash("ppo_first_rollout"),
    threads: 1
    script:
        "scripts/ppo_first_rollout.py"


rule train_ppo_sim:
    input:
        outcomes="results/ppo/sim/first_rollout.npz",
        store="results/mlflow/experiment.json",
    output:
        policy="results/ppo/sim/{target}/policy.pt",
        run="results/ppo/sim/{target}/run.json",
    log:
        "logs/train_ppo_sim/{target}.log",
    benchmark:
        "benchmarks/train_ppo_sim/{target}.tsv"
    params:
        ppo=ppo_settings("ppo"),
        tracking=config["mlflow"],
        sim=config["sim"],
        code=script_hash("train_ppo"),
    threads: 1
    script:
        "scripts/train_ppo.py"


rule train_ppo_model:
    input:
        model=f"results/models/{config['ppo_model']['model']}/model.pt",
        manifest="results/data/training/manifest.json",
        store="results/mlflow/experiment.json",
    output:
        policy="results/ppo/model/{target}/policy.pt",
        run="results/ppo/model/{target}/run.json",
    log:
        "logs/train_ppo_model/{target}.log",
    benchmark:
        "benchmarks/train_ppo_model/{target}.tsv"
    params:
        ppo=ppo_settings("ppo_model"),
        tracking=config["mlflow"],
        sim=config["sim"],
        code=script_hash("train_ppo"),
    threads: 1
    script:
        "scripts/train_ppo.py"
