# Tables I and II, paired differences and figures, flagged for `snakemake --report`.


rule tables:
    input:
        grid.method_outputs(config),
    output:
        table1=report("results/tables/table1.md", caption="../report/table1.rst", category="Tables"),
        table2=report("results/tables/table2.md", caption="../report/table2.rst", category="Tables"),
        differences=report("results/tables/differences.md", caption="../report/differences.rst", category="Tables"),
        paper_f1=report("results/tables/table1_paper_f1.md", caption="../report/table1_paper_f1.rst", category="Tables"),
        diagnostics=report("results/tables/diagnostics.md", caption="../report/diagnostics.rst", category="Tables"),
        shift=report("results/tables/shift.md", caption="../report/shift.rst", category="Tables"),
        csv_shift="results/tables/shift.csv",
        csv1="results/tables/table1.csv",
        csv2="results/tables/table2.csv",
        csv_diff="results/tables/differences.csv",
        tex1="results/tables/table1.tex",
        tex2="results/tables/table2.tex",
        tex_diff="results/tables/differences.tex",
        figure=report("results/figures/f1_by_method.png", caption="../report/f1_by_method.rst", category="Figures"),
        steps=report("results/figures/f1_by_steps.png", caption="../report/f1_by_steps.rst", category="Figures"),
    log:
        "logs/tables/tables.log",
    params:
        main_variant=config["evaluate"]["main_variant"],
        main_planner=main_planner(config),
        seed=config["seed"],
        code=script_hash("tables"),
    threads: 1
    script:
        "scripts/tables.py"


rule examples:
    input:
        records=grid.example_inputs(config),
        scenes=grid.scene_files(config, grid.example_distribution(config)),
    output:
        report("results/figures/examples.png", caption="../report/examples.rst", category="Figures"),
    log:
        "logs/tables/examples.log",
    params:
        main_variant=config["evaluate"]["main_variant"],
        main_planner=main_planner(config),
        distribution=grid.example_distribution(config),
        sim=config["sim"],
        code=script_hash("examples"),
    threads: 1
    script:
        "scripts/examples.py"


rule learning_curves:
    input:
        grid.ppo_outputs(config),
    output:
        report("results/figures/ppo_learning_curves.png", caption="../report/learning_curves.rst", category="Figures"),
    log:
        "logs/tables/learning_curves.log",
    params:
        code=script_hash("learning_curves"),
    threads: 1
    script:
        "scripts/learning_curves.py"


rule readings:
    input:
        grid.readings_inputs(config),
    output:
        table=report("results/tables/readings.md", caption="../report/readings.rst", category="Tables"),
        csv="results/tables/readings.csv",
    log:
        "logs/tables/readings.log",
    params:
        main_variant=config["evaluate"]["main_variant"],
        main_planner=main_planner(config),
        seed=config["seed"],
        code=script_hash("readings"),
    threads: 1
    script:
        "scripts/readings.py"


# The comparison protocol (evaluate.protocol): recipes by their seeds' mean, paired by scene.
rule protocol:
    input:
        grid.method_outputs(config),
    output:
        table=report("results/tables/protocol.md", caption="../report/protocol.rst", category="Tables"),
        csv="results/tables/protocol.csv",
    log:
        "logs/tables/protocol.log",
    params:
        protocol=config["evaluate"]["protocol"],
        main_variant=config["evaluate"]["main_variant"],
        main_planner=main_planner(config),
        seed=config["seed"],
        code=script_hash("protocol"),
    threads: 1
    script:
        "scripts/protocol.py"


# A variant's predicted-F1 calibration (robe.planning.calibration) on the grid's plans, for
# robe plan (docs/ship_model.py ships the main variant's beside the model as
# <stem>.calibration.json).
rule calibrate:
    input:
        lambda wc: grid.variant_outputs(config, wc.variant),
    output:
        "results/models/{variant}/calibration.json",
    log:
        "logs/calibrate/{variant}.log",
    params:
        planner=main_planner(config),
        code=script_hash("calibrate"),
    threads: 1
    script:
        "scripts/calibrate.py"
