# One definition of every output path and of each job's own parameters.
from pathlib import Path

from armvae.dataset import FILES as DATASET_FILES

RESULTS = config["results"]
NOTEBOOKS = os.path.join(workflow.basedir, "notebooks")
FIGURE_FORMATS = ("png", "pdf")


wildcard_constraints:
    variant="|".join(config["variants"]),


def dataset_dir(variant):
    return f"{RESULTS}/data/{variant}"


def dataset_files(variant):
    """The dataset's files by name (train, test, train_factors, test_factors, meta)."""
    return {Path(f).stem: f"{dataset_dir(variant)}/{f}" for f in DATASET_FILES}


def dataset_params(variant):
    """What determines a dataset's bytes: changing any of it regenerates that dataset only."""
    d = config["dataset"]
    return {
        "variant": variant,
        "n_trajectories": d["n_trajectories"],
        "train_fraction": d["train_fraction"],
        "timesteps": d["timesteps"],
        "link_lengths": list(d["link_lengths"]),
        "seed": d["seed"],
    }


def figure_stem(name):
    return f"{RESULTS}/figures/{name}"


def dataset_outputs():
    return expand(
        [f"{dataset_dir('{variant}')}/meta.json", f"{RESULTS}/notebooks/dataset_{{variant}}.ipynb"],
        variant=config["variants"],
    )


# --- training runs: the grid expanded once (armvae.study), keyed by (variant, model, seed) ---
from armvae.study import expand_runs

RUNS = {run.key: run for run in expand_runs(config)}


wildcard_constraints:
    model=r"ae|vae_beta[^/_]+_gamma[^/_]+",
    seed=r"\d+",


def run_dir(variant, model, seed):
    return f"{RESULTS}/runs/{variant}/{model}/seed{seed}"


def grid_run(wildcards):
    key = (wildcards.variant, wildcards.model, int(wildcards.seed))
    if key not in RUNS:
        raise ValueError(
            f"{run_dir(*key)} is not a run of config {config['name']!r}: add its beta/gamma to "
            f"a family under 'families' (or its seed to training.seeds) in the config"
        )
    return RUNS[key]


def run_params(wildcards):
    """One run's own parameters: what it trains with, and nothing else (so that a change to
    another run, or to a later stage, re-trains nothing)."""
    run = grid_run(wildcards)
    t = config["training"]
    return {
        "variant": run.variant,
        "model": run.model,
        "beta": run.beta,
        "gamma": run.gamma,
        "seed": run.seed,
        "epochs": t["epochs"],
        "batch_size": t["batch_size"],
        "learning_rate": t["learning_rate"],
        "hidden": list(config["model"]["hidden"]),
        "latent_dim": config["model"]["latent_dim"],
    }


def evaluation_params(wildcards):
    """What a run's metrics depend on besides its model: its families and the metric settings."""
    return {"families": list(grid_run(wildcards).families), "settings": dict(config["evaluation"])}


def metrics_files():
    return [f"{run_dir(*key)}/metrics.json" for key in RUNS]


METRICS_TABLE = f"{RESULTS}/metrics.csv"
