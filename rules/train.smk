# Dynamics models: one tracking store, then one training job per configured variant; an
# ensemble variant combines its members (ordinary variants, one job each); a
# search-and-choose variant joins two trained ones; a variant with a `file` is read from it
# instead of trained; a coverage variant trains a head on its trunk's predictions.


rule mlflow_setup:
    output:
        "results/mlflow/experiment.json",
    log:
        "logs/mlflow_setup/setup.log",
    params:
        tracking=config["mlflow"],
    localrule: True
    script:
        "scripts/mlflow_setup.py"


rule train_model:
    wildcard_constraints:
        variant=constraint(TRAINED),
    input:
        manifest=training_manifest,
        heldout=grid.heldout_manifests(config),
        store="results/mlflow/experiment.json",
    output:
        model="results/models/{variant}/model.pt",
        run="results/models/{variant}/run.json",
        metrics="results/models/{variant}/metrics.json",
    log:
        "logs/train_model/{variant}.log",
    benchmark:
        "benchmarks/train_model/{variant}.tsv"
    params:
        variant=variant_config,
        train=config["train"],
        graph=config["graph"],
        tracking=config["mlflow"],
        code=script_hash("train_model"),
    threads: config["train"]["threads"]
    resources:
        gpu=1,
    # The models gate every RoBE and PPO (model) job: start them (and their data, which
    # carries the same priority) before the independent one-core jobs (PPO in the
    # simulator, geometric).
    priority: 10
    script:
        "scripts/train_model.py"


rule combine_ensemble:
    wildcard_constraints:
        variant=constraint(ENSEMBLES),
    input:
        members=ensemble_members,
        manifest="results/data/training/manifest.json",
        heldout=grid.heldout_manifests(config),
        store="results/mlflow/experiment.json",
    output:
        model="results/models/{variant}/model.pt",
        run="results/models/{variant}/run.json",
        metrics="results/models/{variant}/metrics.json",
    log:
        "logs/combine_ensemble/{variant}.log",
    benchmark:
        "benchmarks/combine_ensemble/{variant}.tsv"
    params:
        tracking=config["mlflow"],
        code=script_hash("combine_ensemble"),
    threads: 1
    script:
        "scripts/combine_ensemble.py"


rule combine_pair:
    wildcard_constraints:
        variant=constraint(PAIRS),
    input:
        searcher=pair_model("search_with"),
        chooser=pair_model("choose_with"),
        store="results/mlflow/experiment.json",
    output:
        model="results/models/{variant}/model.pt",
        run="results/models/{variant}/run.json",
        metrics="results/models/{variant}/metrics.json",
    log:
        "logs/combine_pair/{variant}.log",
    benchmark:
        "benchmarks/combine_pair/{variant}.tsv"
    params:
        spec=lambda wildcards: config["models"][wildcards.variant],
        tracking=config["mlflow"],
        code=script_hash("combine_pair"),
    threads: 1
    script:
        "scripts/combine_pair.py"


rule import_model:
    wildcard_constraints:
        variant=constraint(IMPORTED),
    input:
        model=model_file,
        heldout=imported_heldout,
        store="results/mlflow/experiment.json",
    output:
        model="results/models/{variant}/model.pt",
        run="results/models/{variant}/run.json",
        metrics="results/models/{variant}/metrics.json",
    log:
        "logs/import_model/{variant}.log",
    params:
        tracking=config["mlflow"],
        code=script_hash("import_model"),
    threads: 1
    script:
        "scripts/import_model.py"


rule merge_coverage:
    wildcard_constraints:
        variant=constraint(COVERAGE),
    input:
        npz=coverage_shards("npz"),
        meta=coverage_shards("json"),
    output:
        manifest="results/data/coverage/{variant}/manifest.json",
    log:
        "logs/merge_coverage/{variant}.log",
    params:
        split=config["data"]["split"],
        code=script_hash("merge_data"),
    threads: 1
    priority: 10
    script:
        "scripts/merge_data.py"


rule train_coverage:
    wildcard_constraints:
        variant=constraint(COVERAGE),
    input:
        trunk=coverage_trunk,
        manifest=coverage_manifest,
        heldout=grid.heldout_manifests(config),
        store="results/mlflow/experiment.json",
    output:
        model="results/models/{variant}/model.pt",
        run="results/models/{variant}/run.json",
        metrics="results/models/{variant}/metrics.json",
    log:
        "logs/train_coverage/{variant}.log",
    benchmark:
        "benchmarks/train_coverage/{variant}.tsv"
    params:
        spec=variant_config,
        tracking=config["mlflow"],
        code=script_hash("train_coverage"),
    threads: 1
    priority: 10
    script:
        "scripts/train_coverage.py"
