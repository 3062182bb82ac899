# The model ablation (not part of `all`): held-out agreement and planned-rollout F1 of every
# evaluated model variant:
#   snakemake results/ablation/ablation.md --configfile experiments/ablation/ablation.yaml


rule ablation:
    input:
        metrics=expand("results/models/{variant}/metrics.json", variant=config["evaluate"]["variants"]),
        records=grid.robe_outputs(config)
        + [f for f in grid.evaluation_outputs(config) if f.startswith("results/eval/geometric/")],
    output:
        md=report("results/ablation/ablation.md", caption="../report/ablation.rst", category="Ablation"),
        csv="results/ablation/ablation.csv",
    log:
        "logs/ablation/ablation.log",
    params:
        baseline=config["evaluate"]["main_variant"],
        planner=main_planner(config),
        seed=config["seed"],
        code=script_hash("ablation"),
    threads: 1
    script:
        "scripts/ablation.py"
