# Stage 5: the finished study kept as data in the repository (armvae.records.archive), on request only:
#   snakemake --cores 2 archive --configfile configs/budget.yaml


rule archive:
    """Archive the study: its metrics tables, its tables as Markdown, its figures as PNG and
    study.json (config, commit, date, machine) in <archives>/<name>/, replaced whole."""
    input:
        **archived_outputs(),
        metrics=METRICS_TABLE,
        sensitivity=[SENSITIVITY_TABLE] if len(SETTINGS) > 1 else [],
        folder=archive_into,
    output:
        directory(f"{ARCHIVES}/{config['name']}"),
    log:
        f"{RESULTS}/logs/archive.log",
    conda:
        ENVIRONMENT
    params:
        config=config,
        # a function: where the archives are the checkout's (armvae.config.archives_folder), the
        # checkout is their path's prefix, which Snakemake's linter would call hardcoded
        checkout=lambda wildcards: workflow.basedir,
    script:
        "../scripts/archive.py"
