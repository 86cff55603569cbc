"""One trained run from its folder alone, in metres and radians: for notebooks and by hand.

    import armvae
    run = armvae.load_run("results/runs/2d/vae_beta5_gamma5/seed0")
    z = run.encode(trajectories)  # (n, T, D) metres and radians -> (n, latent_dim) codes mu
    paths = run.decode(z)  # (n, latent_dim) -> (n, T, D) metres and radians
    run.metrics, run.history  # every scored epoch's metrics; the loss terms per epoch

The model's checkpoint holds the normalisation it was trained with and the trajectory shape, so
neither the dataset nor the config is needed.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .dataset import DTYPE
from .evaluation import ModelCoder
from .layout import RunFiles
from .results import load_curves
from .study import Run
from .training import Trained, load_trained


@dataclass(frozen=True)
class LoadedRun:
    """A trained run: its model as a map between trajectories and codes, its metrics, history."""

    folder: Path
    trained: Trained
    epoch: int  # the epoch whose weights encode and decode (the last unless a snapshot's)
    coder: ModelCoder
    history: pd.DataFrame  # a row per epoch: the loss terms on train and test (history.csv)
    metrics: pd.DataFrame | None  # a row per scored epoch (metrics.json); None if not scored yet

    @property
    def run(self) -> Run:
        return self.trained.run

    @property
    def channels(self) -> list[str]:
        """The trajectory's channels: the last axis of what ``encode`` reads, ``decode`` writes."""
        return list(self.trained.dataset["channels"])

    @property
    def units(self) -> list[str]:
        return list(self.trained.dataset["units"])

    @property
    def timesteps(self) -> int:
        return self.trained.dataset["timesteps"]

    @property
    def latent_dim(self) -> int:
        return self.coder.latent_dim

    @property
    def label(self) -> str:
        """Who the run is, for titles: ``2d VAE beta 5, gamma 5, seed 0``."""
        run = self.run
        model = "AE" if run.beta is None else f"VAE beta {run.beta:g}, gamma {run.gamma:g}"
        setting = "" if run.setting == "baseline" else f", {run.setting}"
        return f"{run.variant} {model}, seed {run.seed}{setting}"

    def encode(self, trajectories) -> np.ndarray:
        """Codes ``mu`` (n, latent_dim) of trajectories (n, T, D) in metres and radians."""
        x = np.asarray(trajectories, dtype=DTYPE)
        if x.ndim != 3 or x.shape[1:] != (self.timesteps, len(self.channels)):
            raise ValueError(
                f"expected trajectories of shape (n, {self.timesteps}, {len(self.channels)}) "
                f"(channels {', '.join(self.channels)}), got {x.shape}"
            )
        flat = self.coder.normalisation.apply(x).reshape(len(x), -1)
        return self.coder.encode(flat)[0]

    def decode(self, z) -> np.ndarray:
        """Trajectories (n, T, D) in metres and radians of codes (n, latent_dim) or one code."""
        z = np.atleast_2d(np.asarray(z, dtype=np.float64))
        if z.shape[1] != self.latent_dim:
            raise ValueError(f"expected codes of {self.latent_dim} latents, got shape {z.shape}")
        flat = self.coder.decode(z)
        return self.coder.normalisation.invert(flat.reshape(len(z), self.timesteps, -1))

    def reconstruct(self, trajectories) -> np.ndarray:
        """The trajectories decoded from their own codes ``mu``."""
        return self.decode(self.encode(trajectories))

    def final_metrics(self) -> pd.Series:
        """The metrics of the final model (Table 1's row), or of the snapshot loaded."""
        if self.metrics is None:
            raise FileNotFoundError(f"{self.folder} has no metrics.json yet: the run is not scored")
        return self.metrics[self.metrics["epoch"] == self.epoch].iloc[0]


def load_run(folder, epoch: int | None = None) -> LoadedRun:
    """The run in ``folder`` (``results/runs/<variant>/<model>/seed<seed>``), its weights of
    ``epoch`` if given (a snapshot it kept, ``training.snapshots``), else its final ones."""
    files = RunFiles.in_folder(folder)
    if not files.model.is_file():
        state = "is still training" if files.history.is_file() else "has not been trained"
        raise FileNotFoundError(f"{files.model} does not exist: the run {state}")
    trained = load_trained(files.model)
    if trained.model is None:
        raise ValueError(f"{folder} diverged before its first epoch: it has no model to explore")
    epoch = trained.epochs_completed if epoch is None else epoch
    return LoadedRun(
        folder=Path(folder),
        trained=trained,
        epoch=epoch,
        coder=ModelCoder.of(trained, epoch),
        history=pd.read_csv(files.history),
        metrics=load_curves(files.metrics) if files.metrics.is_file() else None,
    )
