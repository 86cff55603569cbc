"""One trained run from its folder alone, in metres and radians: for notebooks and by hand.

    import armvae
    from armvae.data import dataset
    run = armvae.load_run("results/runs/2d/vae_beta1_gamma0/seed0")
    trajectories = dataset.load("results/data/2d").test[:100]  # (n, T, D) metres and radians
    z = run.encode(trajectories)  # (n, T, D) -> (n, latent_dim) codes mu
    paths = run.decode(z)  # (n, latent_dim) -> (n, T, D) metres and radians
    run.metrics, run.history  # every scored epoch's metrics; the loss terms per epoch

The model's checkpoint holds the normalisation it was trained with and the trajectory shape, so
neither the dataset nor the config is needed.
"""

import dataclasses
import os
from pathlib import Path

import pandas as pd

from .evaluate.metrics_table import load_curves
from .layout import DATASET_META, RunFiles
from .model.checkpoint import Trained, load_trained

LISTED = 20  # the entries an error names, of a folder that holds more


def listing(names: list[str]) -> str:
    """Names for an error message: the first LISTED, and how many more."""
    more = f" and {len(names) - LISTED} more" if len(names) > LISTED else ""
    return ", ".join(names[:LISTED]) + more if names else "nothing"


def is_run(folder: Path | str) -> bool:
    """Whether ``folder`` holds a run, trained (model.pt) or training (history.csv)."""
    files = RunFiles.in_folder(folder)
    return files.model.is_file() or files.history.is_file()


def runs_below(folder: Path) -> list[str]:
    """The run folders below ``folder`` (a study's results/runs or a level of it), relative to
    it; linked folders are followed (a results folder on another disk)."""
    return sorted(
        os.path.relpath(below, folder)
        for below, _, _ in os.walk(folder, followlinks=True)
        if is_run(below)
    )


def no_run(files: RunFiles) -> str:
    """Why there is no model to open in the folder of ``files``, and what is there instead: the
    entries of the nearest folder that exists, or the runs below a folder above them."""
    folder = files.model.parent
    if not folder.exists():
        nearest = next(p for p in folder.parents if p.is_dir())  # "." or "/" at worst
        entries = sorted(entry.name for entry in nearest.iterdir())
        return (
            f"{folder} does not exist; the nearest folder that does, {os.path.abspath(nearest)}, "
            f"holds {listing(entries)}"
        )
    if files.history.is_file():
        return f"{files.model} does not exist: the run is still training"
    if (folder / DATASET_META).is_file():
        return (
            f"{folder} holds a dataset, not a run: open a run's folder, "
            "results/runs/<variant>/<model>/seed<seed>"
        )
    runs = runs_below(folder)
    if runs:
        return f"{folder} is not a run folder: open one of the runs below it, {listing(runs)}"
    return f"{files.model} does not exist: the run has not been trained"


def load_run(folder: Path | str, epoch: int | None = None) -> Trained:
    """The run in ``folder`` (``results/runs/<variant>/<model>/seed<seed>``), its weights of
    ``epoch`` if given (a snapshot it kept, ``training.snapshots``), else its final ones, with
    its history and metrics."""
    files = RunFiles.in_folder(folder)
    if not files.model.is_file():
        raise FileNotFoundError(no_run(files))
    trained = load_trained(files.model)
    if trained.model is None:
        raise ValueError(f"{folder} diverged before its first epoch: it has no model to explore")
    return dataclasses.replace(
        trained.at(trained.epochs_completed if epoch is None else epoch),
        history=pd.read_csv(files.history),
        metrics=load_curves(files.metrics) if files.metrics.is_file() else None,
    )
