# The ranking measurement (robe.evaluation.ranking): whether each model in `ranking.variants`
# orders actions as the simulator does, on settled scenes of their own (never the
# evaluation's). The fixed actions are simulated once per distribution; each model adds its
# plan and runners-up. Run with `snakemake results/tables/ranking.md`, or in `all` when
# ranking.variants is set.


rule ranking_scenes:
    output:
        scenes="results/ranking/scenes/{distribution}.npz",
        sidecar="results/ranking/scenes/{distribution}.json",
    log:
        "logs/ranking_scenes/{distribution}.log",
    benchmark:
        "benchmarks/ranking_scenes/{distribution}.tsv"
    params:
        ranking=ranking_params,
        code=script_hash("ranking_scenes"),
    threads: 1
    script:
        "scripts/ranking_scenes.py"


rule ranking_fixed:
    input:
        scenes="results/ranking/scenes/{distribution}.npz",
    output:
        "results/ranking/fixed/{distribution}.parquet",
    log:
        "logs/ranking_fixed/{distribution}.log",
    benchmark:
        "benchmarks/ranking_fixed/{distribution}.tsv"
    params:
        ranking=ranking_params,
        code=script_hash("ranking_fixed"),
    threads: 1
    script:
        "scripts/ranking_fixed.py"


rule ranking_variant:
    input:
        model="results/models/{variant}/model.pt",
        run="results/models/{variant}/run.json",
        scenes="results/ranking/scenes/{distribution}.npz",
        fixed="results/ranking/fixed/{distribution}.parquet",
        store="results/mlflow/experiment.json",
    output:
        "results/ranking/models/{variant}/{distribution}.parquet",
    log:
        "logs/ranking_variant/{variant}-{distribution}.log",
    benchmark:
        "benchmarks/ranking_variant/{variant}-{distribution}.tsv"
    params:
        ranking=ranking_params,
        seed=config["seed"],
        tracking=config["mlflow"],
        code=script_hash("ranking_variant"),
    threads: 1
    script:
        "scripts/ranking_variant.py"


rule ranking_table:
    input:
        grid.ranking_outputs(config),
    output:
        md=report("results/tables/ranking.md", caption="../report/ranking.rst", category="Tables"),
        csv="results/tables/ranking.csv",
    log:
        "logs/ranking_table/ranking.log",
    params:
        variants=config["ranking"]["variants"],
        seed=config["seed"],
        code=script_hash("ranking_table"),
    threads: 1
    script:
        "scripts/ranking_table.py"
