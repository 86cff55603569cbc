"""Where the study's files are, by name. Standard library only: the Snakefile reads these in
whatever environment runs Snakemake (with `--software-deployment-method conda`, one without numpy).
"""

import re
from pathlib import Path
from typing import NamedTuple

VARIANTS = ("2d", "3d")  # the trajectory variants a config may name (its schema's)
DATASET_ARRAYS = ("train", "test", "train_factors", "test_factors")  # each a .npy file
DATASET_META = "meta.json"  # a dataset's description, beside its arrays
DATASET_FILES = tuple(f"{name}.npy" for name in DATASET_ARRAYS) + (DATASET_META,)
RUN_FOLDER = "{variant}/{model}/seed{seed}"  # a run's folder, below the results' runs/
REFERENCE_METRICS = "{variant}/{reference}/metrics.json"  # below the results' references/
# The tables that gather every run's metrics, in the results folder: the study's (a CSV of the
# scalars, a JSON list of all), and the sensitivity study's
METRICS_TABLE, METRICS_JSON = "metrics.csv", "metrics.json"
SENSITIVITY_TABLE, SENSITIVITY_JSON = "sensitivity_metrics.csv", "sensitivity_metrics.json"
# An archived study (armvae.records.archive): its record, and its metrics table beside it
STUDY_FILE, ARCHIVED_METRICS = "study.json", "metrics.csv"
SPREAD_STUDY = "default"  # the archive whose seeds give the spread where a study has one seed
# The loss terms by name: the keys of model.autoencoder.loss_terms, and history.csv's
# train_<term> and test_<term> columns (here, so that what draws them need not import torch)
TERMS = ("total", "recon", "kl", "decov")


class RunFiles(NamedTuple):
    """A run's files: its three training outputs, its metrics, and the resume checkpoint and the
    training lock (not declared outputs, so that Snakemake leaves them to a restarted job)."""

    model: Path
    history: Path
    summary: Path
    metrics: Path
    resume: Path
    lock: Path  # held by the one process that trains the run

    def setting_metrics(self, setting: str) -> Path:
        """The metrics of the run scored in an evaluation setting of the sensitivity study."""
        return self.metrics.with_name(f"metrics_{setting}.json")

    @classmethod
    def in_folder(cls, folder: Path | str) -> "RunFiles":
        folder = Path(folder)
        names = ("model.pt", "history.csv", "run.json", "metrics.json", "resume.pt", "train.lock")
        return cls(*(folder / name for name in names))


# The tables the notebooks write, by name: each file's name below the results' tables/ folder,
# without its extension (each is written as .csv, .md and .html). The workflow declares these
# outputs and the notebooks write them, both from here; a figure's file name is its module's
# FILE (armvae.report.figures), which both read alike.
TABLES = {"sensitivity": "sensitivity_{variant}", "budget": "budget_{variant}"}


def family_slug(family: str) -> str:
    """A family's name as it stands in a file name: lower case, each run of characters other
    than letters and digits one hyphen ("beta-Decorr VAE" -> "beta-decorr-vae")."""
    return re.sub(r"[^a-z0-9]+", "-", family.lower()).strip("-")


def output_stem(folder: Path | str | None, file: str, **fields: object) -> str | None:
    """Where a notebook writes ``file`` (a file name's pattern: a figure module's FILE, a value
    of TABLES) for ``fields``: in ``folder``, or nowhere (None) where none is given, so that a
    notebook run by hand shows what it draws and never overwrites what the workflow made."""
    if folder is None:
        return None
    return str(Path(folder) / file.format(**fields))


# The file that marks a checkout's root, where the notebooks' default paths start
ROOT_MARK = "Snakefile"


def checkout_root(folder: Path) -> Path | None:
    """The checkout that ``folder`` is in: the nearest of it and its parents with a Snakefile."""
    return next((p for p in (folder, *folder.parents) if (p / ROOT_MARK).is_file()), None)


def project_path(path: Path | str) -> Path:
    """A notebook's input: ``path`` as found from the working folder (where papermill's injected
    paths point) or else from the root of the checkout it is in (a default such as
    ``results/metrics.csv``), so that a notebook runs alike from the root and from notebooks/."""
    path, here = Path(path), Path.cwd()
    if path.exists():
        return path
    root = checkout_root(here)
    if root is not None and (root / path).exists():
        return root / path
    where = f"under {root}" if root else f"in a checkout (no {ROOT_MARK} in {here} or above)"
    raise FileNotFoundError(
        f"{path} is neither in {here} nor {where}: run the study that writes it (`make run` for "
        "the default one), or give its path as the notebook's parameter"
    )
