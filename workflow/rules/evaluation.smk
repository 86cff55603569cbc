# Stage 3 (docs/method.md §6): the metrics of every run on its test split, then one table of all runs.


rule evaluate:
    """All metrics of one run; a diverged run gets a file that says so."""
    input:
        **dataset_files("{variant}"),
        model=rules.train.output.model,
    output:
        metrics=run_file("metrics"),
    log:
        f"{RESULTS}/logs/evaluate/{RUN_FOLDER}.log",
    benchmark:
        f"{RESULTS}/benchmarks/evaluate/{RUN_FOLDER}.tsv"
    conda:
        ENVIRONMENT
    threads: 1
    params:
        evaluation=evaluation_params,
    script:
        "../scripts/evaluate.py"


rule reference:
    """Fit one reference encoder on the training split; score it with every metric."""
    input:
        **dataset_files("{variant}"),
    output:
        metrics=reference_file(),
    log:
        f"{RESULTS}/logs/references/{{variant}}/{{reference}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/references/{{variant}}/{{reference}}.tsv"
    conda:
        ENVIRONMENT
    threads: 1
    params:
        reference=reference_params,
        config_name=config["name"],
    script:
        "../scripts/reference.py"


rule aggregate:
    """Gather every run's metrics: all of them as JSON, the scalars as one CSV table (keeping the
    rows of variants this run leaves out, read from their files)."""
    input:
        metrics_files(),
        KEPT_METRICS,
    output:
        table=METRICS_TABLE,
        runs=METRICS_JSON,
    log:
        f"{RESULTS}/logs/aggregate.log",
    benchmark:
        f"{RESULTS}/benchmarks/aggregate.tsv"
    conda:
        ENVIRONMENT
    script:
        "../scripts/aggregate.py"


use rule evaluate as evaluate_setting with:
    output:
        metrics=setting_metrics_file(),
    log:
        f"{RESULTS}/logs/evaluate/{RUN_FOLDER}_{{setting}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/evaluate/{RUN_FOLDER}_{{setting}}.tsv"
    params:
        evaluation=setting_evaluation_params,


use rule aggregate as sensitivity_metrics with:
    input:
        sensitivity_files(),
    output:
        table=SENSITIVITY_TABLE,
        runs=SENSITIVITY_JSON,
    log:
        f"{RESULTS}/logs/sensitivity_metrics.log",
    benchmark:
        f"{RESULTS}/benchmarks/sensitivity_metrics.tsv"
