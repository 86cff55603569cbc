"""One trained run from its folder alone, in metres and radians: for notebooks and by hand.

    import armvae
    run = armvae.load_run("results/runs/2d/vae_beta5_gamma5/seed0")
    z = run.encode(trajectories)  # (n, T, D) metres and radians -> (n, latent_dim) codes mu
    paths = run.decode(z)  # (n, latent_dim) -> (n, T, D) metres and radians
    run.metrics, run.history  # every scored epoch's metrics; the loss terms per epoch

The model's checkpoint holds the normalisation it was trained with and the trajectory shape, so
neither the dataset nor the config is needed.
"""

import dataclasses
from pathlib import Path

import pandas as pd

from .evaluate.metrics_table import load_curves
from .layout import RunFiles
from .model.checkpoint import Trained, load_trained


def load_run(folder: Path | str, epoch: int | None = None) -> Trained:
    """The run in ``folder`` (``results/runs/<variant>/<model>/seed<seed>``), its weights of
    ``epoch`` if given (a snapshot it kept, ``training.snapshots``), else its final ones, with
    its history and metrics."""
    files = RunFiles.in_folder(folder)
    if not files.model.is_file():
        state = "is still training" if files.history.is_file() else "has not been trained"
        raise FileNotFoundError(f"{files.model} does not exist: the run {state}")
    trained = load_trained(files.model)
    if trained.model is None:
        raise ValueError(f"{folder} diverged before its first epoch: it has no model to explore")
    return dataclasses.replace(
        trained.at(trained.epochs_completed if epoch is None else epoch),
        history=pd.read_csv(files.history),
        metrics=load_curves(files.metrics) if files.metrics.is_file() else None,
    )
