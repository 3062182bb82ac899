rule demo_rollout:
    output:
        npz="results/demo/rollout.npz",
        png="results/demo/rollout.png",
    log:
        "logs/demo_rollout/demo.log",
    benchmark:
        "benchmarks/demo_rollout/demo.tsv"
    params:
        distribution=config["demo"]["distribution"],
        seed=config["demo"]["seed"],
        action=config["demo"]["action"],
        sim=config["sim"],
        code=script_hash("demo_rollout"),
    threads: 1
    script:
        "scripts/demo_rollout.py"
