# Stage 1 (study.md §1): the trajectory datasets and the dataset notebook (figures 1 and 2).


rule dataset:
    """Generate one variant's train/test trajectories, factors, normalisation and metadata."""
    output:
        **dataset_files("{variant}"),
    params:
        spec=lambda wildcards: dataset_params(wildcards.variant),
        config_name=config["name"],
    log:
        f"{RESULTS}/logs/dataset/{{variant}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/dataset/{{variant}}.tsv"
    threads: 1
    script:
        "../scripts/generate_dataset.py"


rule dataset_notebook:
    """Execute the dataset notebook for one variant: figure 1 (examples) and figure 2 (the arm)."""
    input:
        **dataset_files("{variant}"),
        notebook=f"{NOTEBOOKS}/dataset.ipynb",
    output:
        notebook=f"{RESULTS}/notebooks/dataset_{{variant}}.ipynb",
        fig1=report(
            figure_stem("fig1_trajectories_{variant}") + ".png",
            caption="../report/fig1.rst",
            category="Dataset",
            labels={"figure": "1", "variant": "{variant}"},
        ),
        fig1_pdf=figure_stem("fig1_trajectories_{variant}") + ".pdf",
        fig2=report(
            figure_stem("fig2_arm_{variant}") + ".png",
            caption="../report/fig2.rst",
            category="Dataset",
            labels={"figure": "2", "variant": "{variant}"},
        ),
        fig2_pdf=figure_stem("fig2_arm_{variant}") + ".pdf",
    params:
        dataset_dir=lambda wildcards: dataset_dir(wildcards.variant),
        fig1=figure_stem("fig1_trajectories_{variant}"),
        fig2=figure_stem("fig2_arm_{variant}"),
        seed=config["figures"]["seed"],
        examples=config["figures"]["examples"],
    log:
        f"{RESULTS}/logs/notebooks/dataset_{{variant}}.log",
    shell:
        "papermill {input.notebook} {output.notebook} -k python3 --no-progress-bar"
        " -p dataset_dir {params.dataset_dir:q} -p trajectories_figure {params.fig1:q}"
        " -p arm_figure {params.fig2:q} -p seed {params.seed} -p examples {params.examples}"
        " > {log} 2>&1"
