# One definition of every output path and of each job's own parameters.
import json
import shlex
from pathlib import Path

from snakemake.exceptions import WorkflowError

from armvae.dataset import FILES as DATASET_FILES
from armvae.study import expand_runs, model_name

RESULTS = config["results"]
NOTEBOOKS = os.path.join(workflow.basedir, "notebooks")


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


def figure(name, ext="png"):
    return f"{RESULTS}/figures/{name}.{ext}"


def stem(path):
    """A figure's path without its extension: notebooks write every format of it."""
    return str(Path(path).with_suffix(""))


# Every notebook rule runs this; each passes its own parameters (only its own, so that a notebook
# re-runs only when what it draws changes).
PAPERMILL = (
    "papermill {input.notebook} {output.notebook} -k python3 --no-progress-bar"
    " {params.parameters} > {log} 2>&1"
)


def notebook_parameters(**values):
    """Notebook parameters as papermill's -y YAML (JSON is YAML), quoted for the shell."""
    return f"-y {shlex.quote(json.dumps(values))}"


def executed_notebook(name):
    return f"{RESULTS}/notebooks/{name}.ipynb"


# --- training runs: the grid expanded once (armvae.study), keyed by (variant, model, seed) ---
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
        "compile": t["compile"],
        "hidden": list(config["model"]["hidden"]),
        "latent_dim": config["model"]["latent_dim"],
    }


def evaluation_params(wildcards):
    """What a run's metrics depend on besides its model: its families and the metric settings."""
    return {"families": list(grid_run(wildcards).families), "settings": dict(config["evaluation"])}


def metrics_files():
    return [f"{run_dir(*key)}/metrics.json" for key in RUNS]


METRICS_TABLE = f"{RESULTS}/metrics.csv"  # one row per run, scalar metrics
METRICS_JSON = f"{RESULTS}/metrics.json"  # every run's metrics.json in one list


# --- results (study.md §4) ---
FIRST_SEED = config["training"]["seeds"][0]
SELECTED = [model_name(float(b), float(g)) for b, g in config["figures"]["selected"]]
_outside = [m for m in SELECTED if (config["variants"][0], m, FIRST_SEED) not in RUNS]
if _outside:
    raise WorkflowError(
        f"figures.selected names models that are not in the grid: {', '.join(_outside)}; "
        "each [beta, gamma] must belong to a family under 'families'"
    )


def table1(variant, ext):
    return f"{RESULTS}/tables/table1_{variant}.{ext}"


def selected_files(model, name):
    """One file of a selected model's first-seed run, for every variant."""
    return [f"{run_dir(v, model, FIRST_SEED)}/{name}" for v in config["variants"]]


def selected_label(model):
    run = RUNS[(config["variants"][0], model, FIRST_SEED)]
    return model if run.beta is None else f"{'/'.join(run.families)} ({run.beta:g}, {run.gamma:g})"


def final_outputs():
    """Everything the study produces: rule all's input."""
    variants = config["variants"]
    return [
        *[executed_notebook(f"dataset_{v}") for v in variants],
        METRICS_TABLE,
        *[executed_notebook(f"results_{v}") for v in variants],
        *[executed_notebook(f"trajectories_{m}") for m in SELECTED],
        *[executed_notebook(f"training_curves_{v}") for v in variants],
    ]
