# Stage 1 (docs/method.md §3): the trajectory datasets and the dataset notebook (figures 1 and 2).


rule dataset:
    """Generate one variant's train/test trajectories, factors, normalisation and metadata."""
    output:
        **dataset_files("{variant}"),
    log:
        f"{RESULTS}/logs/dataset/{{variant}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/dataset/{{variant}}.tsv"
    conda:
        ENVIRONMENT
    threads: 1
    params:
        spec=lambda wildcards: dataset_params(wildcards.variant),
        config_name=config["name"],
    script:
        "../scripts/generate_dataset.py"


rule dataset_notebook:
    """Execute the dataset notebook for one variant: figure 1 (examples) and figure 2 (the arm)."""
    input:
        **dataset_files("{variant}"),
        notebook=f"{NOTEBOOKS}/dataset.ipynb",
    output:
        notebook=executed_notebook("dataset_{variant}"),
        fig1=report(
            figure("trajectories"),
            caption="../report/fig1.rst",
            category="Figure 1",
            labels={"variant": "{variant}"},
        ),
        fig1_pdf=figure("trajectories", "pdf"),
        fig2=report(
            figure("arm"),
            caption="../report/fig2.rst",
            category="Figure 2",
            labels={"variant": "{variant}"},
        ),
        fig2_pdf=figure("arm", "pdf"),
    log:
        f"{RESULTS}/logs/notebooks/dataset_{{variant}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/notebooks/dataset_{{variant}}.tsv"
    conda:
        ENVIRONMENT
    params:
        dataset_dir=lambda wildcards: from_notebook(dataset_dir(wildcards.variant)),
        figures_dir=from_notebook(FIGURES_DIR),
        seed=config["figures"]["seed"],
        examples=config["figures"]["examples"],
        width=config["figures"]["width"],
    script:
        NOTEBOOK_SCRIPT
