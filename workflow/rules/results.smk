# Stage 4 (docs/method.md §7): Table 1, figures 3 to 5 and the training curves, by papermill notebooks.


rule results_table:
    """Table 1 of one variant (CSV, Markdown, LaTeX), and its rows with the field's standard
    scores: a job of its own, so that a figure that fails cannot take the table with it."""
    input:
        runs=METRICS_JSON,
    output:
        table=table1("{variant}", "csv"),
        table_md=table1("{variant}", "md"),
        table_tex=table1("{variant}", "tex"),
        table_html=report(
            table1("{variant}", "html"),
            caption="../report/table1.rst",
            category=TABLES_CATEGORY,
            labels={"variant": "{variant}", "table": "Table 1"},
        ),
        standard=paper_table("standard", "{variant}", "csv"),
        standard_md=paper_table("standard", "{variant}", "md"),
        standard_html=report(
            paper_table("standard", "{variant}", "html"),
            caption="../report/standard.rst",
            category=TABLES_CATEGORY,
            labels={"variant": "{variant}", "table": "standard scores"},
        ),
    log:
        f"{RESULTS}/logs/tables/table1_{{variant}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/tables/table1_{{variant}}.tsv"
    conda:
        ENVIRONMENT
    params:
        variant="{variant}",
    script:
        "../scripts/table1.py"


rule families_table:
    """The paper's families beside the field's (armvae.report.families), one variant."""
    input:
        runs=METRICS_JSON,
    output:
        table=paper_table("families", "{variant}", "csv"),
        table_md=paper_table("families", "{variant}", "md"),
        table_html=report(
            paper_table("families", "{variant}", "html"),
            caption="../report/families.rst",
            category=TABLES_CATEGORY,
            labels={"variant": "{variant}", "table": "families"},
        ),
    log:
        f"{RESULTS}/logs/tables/families_{{variant}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/tables/families_{{variant}}.tsv"
    conda:
        ENVIRONMENT
    params:
        variant="{variant}",
    script:
        "../scripts/families_table.py"


rule all_runs_table:
    """Every run of the study with every metric, sortable and filterable (armvae.report.all_runs):
    a page of its own and a CSV."""
    input:
        runs=METRICS_JSON,
    output:
        table=f"{ALL_RUNS}.csv",
        table_html=report(
            f"{ALL_RUNS}.html",
            caption="../report/all_runs.rst",
            category=TABLES_CATEGORY,
            labels={"variant": ", ".join(config["variants"]), "table": "all runs"},
        ),
    log:
        f"{RESULTS}/logs/tables/all_runs.log",
    benchmark:
        f"{RESULTS}/benchmarks/tables/all_runs.tsv"
    conda:
        ENVIRONMENT
    params:
        config_name=config["name"],
    script:
        "../scripts/all_runs.py"


rule paper_tables:
    """The paper's Table 1 beside this run, the paper's findings judged on it, and its beta-VAE
    points at matched latent KL, one variant."""
    input:
        runs=METRICS_JSON,
    output:
        comparison=paper_table("paper", "{variant}", "csv"),
        comparison_md=paper_table("paper", "{variant}", "md"),
        comparison_tex=paper_table("paper", "{variant}", "tex"),
        comparison_html=report(
            paper_table("paper", "{variant}", "html"),
            caption="../report/paper.rst",
            category=TABLES_CATEGORY,
            labels={"variant": "{variant}", "table": "paper side by side"},
        ),
        claims=paper_table("claims", "{variant}", "csv"),
        claims_md=paper_table("claims", "{variant}", "md"),
        claims_tex=paper_table("claims", "{variant}", "tex"),
        claims_html=report(
            paper_table("claims", "{variant}", "html"),
            caption="../report/claims.rst",
            category=TABLES_CATEGORY,
            labels={"variant": "{variant}", "table": "claims"},
        ),
        kl_matched=paper_table("kl_matched", "{variant}", "csv"),
        kl_matched_md=paper_table("kl_matched", "{variant}", "md"),
        kl_matched_html=report(
            paper_table("kl_matched", "{variant}", "html"),
            caption="../report/kl_matched.rst",
            category=TABLES_CATEGORY,
            labels={"variant": "{variant}", "table": "at matched KL"},
        ),
    log:
        f"{RESULTS}/logs/tables/paper_{{variant}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/tables/paper_{{variant}}.tsv"
    conda:
        ENVIRONMENT
    params:
        variant="{variant}",
    script:
        "../scripts/paper_tables.py"


rule report_landing:
    """The report's landing page: the description with one paragraph of findings, the claims'
    verdicts per variant, and the config, commit and date."""
    input:
        description=DESCRIPTION,
        claims=[paper_table("claims", v, "csv") for v in config["variants"]],
    output:
        page=LANDING,
    log:
        f"{RESULTS}/logs/tables/report_landing.log",
    benchmark:
        f"{RESULTS}/benchmarks/tables/report_landing.tsv"
    conda:
        ENVIRONMENT
    params:
        variants=config["variants"],
        config_name=config["name"],
        category=TABLES_CATEGORY,
    script:
        "../scripts/landing.py"


rule results_notebook:
    """Figure 3 and figure 4 (a figure per swept family) of one variant (and Table 1, shown)."""
    input:
        runs=METRICS_JSON,
        notebook=f"{NOTEBOOKS}/results.ipynb",
    output:
        **sweep_figures(),
        notebook=executed_notebook("results_{variant}"),
        fig3=report(
            figure("correlations"),
            caption="../report/fig3.rst",
            category="Figure 3",
            labels={"variant": "{variant}"},
        ),
        fig3_pdf=figure("correlations", "pdf"),
        families=report(
            figure("families"),
            caption="../report/families_figure.rst",
            category="Families",
            labels={"variant": "{variant}"},
        ),
        families_pdf=figure("families", "pdf"),
    log:
        f"{RESULTS}/logs/notebooks/results_{{variant}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/notebooks/results_{{variant}}.tsv"
    conda:
        ENVIRONMENT
    params:
        metrics_json=lambda wildcards, input: from_notebook(input.runs),
        variant="{variant}",
        figures_dir=from_notebook(FIGURES_DIR),
        correlation=config["evaluation"]["correlation"],
        active_threshold=config["evaluation"]["active_threshold"],
        sweeps=SWEPT,
        width=config["figures"]["width"],
    script:
        NOTEBOOK_SCRIPT


rule trajectories_notebook:
    """Figure 5 for one selected model: traversals of its three highest-scoring latents, per
    variant; and the highest-scoring one's animated, the arm following its decoded paths."""
    input:
        models=lambda wildcards: selected_files(wildcards.model, "model"),
        metrics=lambda wildcards: selected_files(wildcards.model, "metrics"),
        datasets=[dataset_files(v)["meta"] for v in config["variants"]],
        notebook=f"{NOTEBOOKS}/trajectories.ipynb",
    output:
        notebook=executed_notebook("trajectories_{model}"),
        fig5=report(
            figure("traversals"),
            caption="../report/fig5.rst",
            category="Figure 5",
            labels=lambda wildcards: {
                "model": selected_label(wildcards.model),
                "figure": "traversals",
            },
        ),
        fig5_pdf=figure("traversals", "pdf"),
        reconstructions=report(
            figure("reconstructions"),
            caption="../report/reconstructions.rst",
            category="Reconstructions",
            labels=lambda wildcards: {"model": selected_label(wildcards.model)},
        ),
        reconstructions_pdf=figure("reconstructions", "pdf"),
        animation=report(
            animation("traversal_animation"),
            caption="../report/traversal_animation.rst",
            category="Figure 5",
            labels=lambda wildcards: {
                "model": selected_label(wildcards.model),
                "figure": "animated",
            },
        ),
    log:
        f"{RESULTS}/logs/notebooks/trajectories_{{model}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/notebooks/trajectories_{{model}}.tsv"
    conda:
        ENVIRONMENT
    params:
        runs=lambda wildcards, input: {
            v: {
                "model": from_notebook(m),
                "metrics": from_notebook(j),
                "dataset": from_notebook(dataset_dir(v)),
            }
            for v, m, j in zip(config["variants"], input.models, input.metrics)
        },
        figures_dir=from_notebook(FIGURES_DIR),
        top_latents=3,
        traversal_values=config["evaluation"]["traversal_values"],
        traversal_range=config["evaluation"]["traversal_range"],
        width=config["figures"]["width"],
        seed=config["figures"]["seed"],
    script:
        NOTEBOOK_SCRIPT


rule training_curves_notebook:
    """The loss terms and the metrics per epoch of the selected models of one variant."""
    input:
        histories=lambda wildcards: [
            run_file("history", wildcards.variant, m, FIRST_SEED) for m in SELECTED
        ],
        metrics=lambda wildcards: [
            run_file("metrics", wildcards.variant, m, FIRST_SEED) for m in SELECTED
        ],
        notebook=f"{NOTEBOOKS}/training_curves.ipynb",
    output:
        notebook=executed_notebook("training_curves_{variant}"),
        curves=report(
            figure("training_curves"),
            caption="../report/curves.rst",
            category="Training curves",
            labels={"variant": "{variant}", "figure": "loss terms"},
        ),
        curves_pdf=figure("training_curves", "pdf"),
        metric_curves=report(
            figure("metric_curves"),
            caption="../report/metric_curves.rst",
            category="Training curves",
            labels={"variant": "{variant}", "figure": "metrics"},
        ),
        metric_curves_pdf=figure("metric_curves", "pdf"),
    log:
        f"{RESULTS}/logs/notebooks/training_curves_{{variant}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/notebooks/training_curves_{{variant}}.tsv"
    conda:
        ENVIRONMENT
    params:
        histories=lambda wildcards, input: {
            selected_label(m): from_notebook(h) for m, h in zip(SELECTED, input.histories)
        },
        metrics=lambda wildcards, input: {
            selected_label(m): from_notebook(j) for m, j in zip(SELECTED, input.metrics)
        },
        variant="{variant}",
        figures_dir=from_notebook(FIGURES_DIR),
        title=f"{{variant}}, config {config['name']}, seed {FIRST_SEED}",
    script:
        NOTEBOOK_SCRIPT


rule sensitivity_notebook:
    """The sensitivity study of one variant: each setting's Table 1 metrics against the paper's."""
    input:
        runs=SENSITIVITY_JSON,
        notebook=f"{NOTEBOOKS}/sensitivity.ipynb",
    output:
        notebook=executed_notebook("sensitivity_{variant}"),
        figure=report(
            figure("sensitivity"),
            caption="../report/sensitivity.rst",
            category="Sensitivity",
            labels={"variant": "{variant}", "figure": "run / paper"},
        ),
        figure_pdf=figure("sensitivity", "pdf"),
        table=report(
            notebook_table("sensitivity", "html"),
            caption="../report/sensitivity.rst",
            category="Sensitivity",
            labels={"variant": "{variant}", "figure": "table"},
        ),
        table_md=notebook_table("sensitivity", "md"),
        table_csv=notebook_table("sensitivity", "csv"),
    log:
        f"{RESULTS}/logs/notebooks/sensitivity_{{variant}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/notebooks/sensitivity_{{variant}}.tsv"
    conda:
        ENVIRONMENT
    params:
        metrics_json=lambda wildcards, input: from_notebook(input.runs),
        variant="{variant}",
        tables_dir=from_notebook(TABLES_DIR),
        figures_dir=from_notebook(FIGURES_DIR),
        title=f"{{variant}}, config {config['name']}",
    script:
        NOTEBOOK_SCRIPT


rule budget_notebook:
    """The budget curves of one variant: this study's points and every archived study's, each
    paper configuration's metrics against the trajectories seen, extrapolated to the paper's."""
    input:
        metrics=METRICS_TABLE,
        archives=[f"{a}/{f}" for a in archived_studies() for f in (STUDY_FILE, ARCHIVED_METRICS)],
        spread=spread_metrics(),
        notebook=f"{NOTEBOOKS}/budget.ipynb",
    output:
        notebook=executed_notebook("budget_{variant}"),
        figure=report(
            figure("budget"),
            caption="../report/budget.rst",
            category="Training budget",
            labels={"variant": "{variant}", "figure": "curves"},
        ),
        figure_pdf=figure("budget", "pdf"),
        table=report(
            notebook_table("budget", "html"),
            caption="../report/budget.rst",
            category="Training budget",
            labels={"variant": "{variant}", "figure": "table"},
        ),
        table_md=notebook_table("budget", "md"),
        table_csv=notebook_table("budget", "csv"),
    log:
        f"{RESULTS}/logs/notebooks/budget_{{variant}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/notebooks/budget_{{variant}}.tsv"
    conda:
        ENVIRONMENT
    params:
        archives=[from_notebook(a) for a in archived_studies()],
        study_metrics=lambda wildcards, input: from_notebook(input.metrics),
        spread_metrics=lambda wildcards, input: (
            from_notebook(input.spread[0]) if input.spread else None
        ),
        study_name=config["name"],
        training=training_choices(config),
        n_train=split_sizes(
            config["dataset"]["n_trajectories"], config["dataset"]["train_fraction"]
        )[0],
        variant="{variant}",
        tables_dir=from_notebook(TABLES_DIR),
        figures_dir=from_notebook(FIGURES_DIR),
        title=f"{{variant}}, config {config['name']}",
    script:
        NOTEBOOK_SCRIPT
