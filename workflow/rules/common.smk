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
