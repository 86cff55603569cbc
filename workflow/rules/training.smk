# Stage 2 (docs/method.md §4-5): one training job per (variant, model, seed) of the grid.


rule train:
    """Train one run; a killed job resumes from resume.pt (kept outside the declared outputs)."""
    input:
        **dataset_files("{variant}"),
    output:
        model=run_file("model"),
        history=run_file("history"),
        summary=run_file("summary"),
    log:
        f"{RESULTS}/logs/train/{RUN_FOLDER}.log",
    benchmark:
        f"{RESULTS}/benchmarks/train/{RUN_FOLDER}.tsv"
    conda:
        ENVIRONMENT
    threads: config["training"]["threads"]
    params:
        run=run_params,
        config_name=config["name"],
    script:
        "../scripts/train.py"
