# Stage 2 (study.md §2): one training job per (variant, model, seed) of the grid.


rule train:
    """Train one run; a killed job resumes from resume.pt (kept outside the declared outputs)."""
    input:
        **dataset_files("{variant}"),
    output:
        model=f"{run_dir('{variant}', '{model}', '{seed}')}/model.pt",
        history=f"{run_dir('{variant}', '{model}', '{seed}')}/history.csv",
        summary=f"{run_dir('{variant}', '{model}', '{seed}')}/run.json",
    log:
        f"{RESULTS}/logs/train/{{variant}}/{{model}}/seed{{seed}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/train/{{variant}}/{{model}}/seed{{seed}}.tsv"
    threads: config["training"]["threads"]
    params:
        run=run_params,
        config_name=config["name"],
        resume=lambda wildcards: f"{run_dir(wildcards.variant, wildcards.model, wildcards.seed)}/resume.pt",
    script:
        "../scripts/train.py"
