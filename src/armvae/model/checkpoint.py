"""A run's files of weights, apart from the loop that writes them: ``model.pt``, which a finished
run keeps and every later stage reads (``Trained``, ``load_trained``); ``resume.pt``, which a
running one saves after each epoch to continue after a kill; and the lock that keeps a second
process from training the same run.
"""

import contextlib
import copy
import dataclasses
import fcntl
import numbers
import os
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
import torch

from ..data.dataset import DTYPE, Normalisation, chunked
from ..files import free_space, replacing
from ..study import Run
from .autoencoder import TrajectoryAutoencoder

if TYPE_CHECKING:  # only a run opened from its folder holds frames (armvae.load_run)
    import pandas as pd

Weights = dict[str, torch.Tensor]  # a state_dict


class Optimizer(Protocol):
    """What a resume checkpoint keeps of the optimizer (armvae.train.optim.FusedAdam)."""

    def state_dict(self) -> dict: ...
    def load_state_dict(self, state: dict) -> None: ...


# What model.pt keeps of the dataset's metadata: enough to map decodings back to physical units
DATASET_KEYS = (
    "config",
    "variant",
    "channels",
    "units",
    "timesteps",
    "link_lengths",
    "seed",
    "n_trajectories",
    "mean",
    "std",
)


def cpu_copy(state_dict: Weights) -> Weights:
    """Weights as they are now, on the CPU (a copy that later steps do not change)."""
    return {k: v.detach().to("cpu", copy=True) for k, v in state_dict.items()}


def save_checkpoint(obj: dict, path: Path) -> None:
    """torch.save, whose failure to write (a full disk) is an OSError like any other write's."""
    try:
        torch.save(obj, path)
    except RuntimeError as err:
        raise OSError(f"cannot write {path} ({free_space(path)} free on its disk): {err}") from err


def model_record(
    summary: dict,
    model_kwargs: dict,
    weights: Weights | None,
    snapshots: dict[int, Weights],
    meta: dict,
    normalisation: Normalisation,
) -> dict:
    """What model.pt holds: the run's summary (run.json's), how to build its model, its final
    weights (None where it diverged before an epoch ended) and those it kept, the dataset's
    metadata and the normalisation the model reads."""
    return {
        **summary,
        "model_kwargs": model_kwargs,
        "state_dict": None if weights is None else cpu_copy(weights),
        "snapshots": snapshots,  # epoch -> weights (training.snapshots), epochs reached only
        "dataset": {k: meta[k] for k in DATASET_KEYS},
        # what the model reads and writes: (x - offset) / scale of metres and radians
        "normalisation": {
            "offset": normalisation.offset.tolist(),
            "scale": normalisation.scale.tolist(),
        },
    }


@dataclass(frozen=True)
class Trained:
    """A trained run as its model.pt holds it, with the weights of one epoch: its last, or a
    snapshot's (``at``). It reads trajectories two ways: flattened and normalised as it was
    trained (``encode_flat``, ``decode_flat``: an armvae.evaluate.scoring.Coder), and in metres
    and radians (``encode``, ``decode``: for notebooks and by hand). Opened from its folder
    (``armvae.load_run``) it holds the run's history and metrics too."""

    model: TrajectoryAutoencoder | None  # eval mode, on the CPU; None if it diverged at once
    run: Run
    config: str  # the name of the config that trained it
    status: str  # "completed" or "diverged"
    precision: str  # what the training step computed in: "bf16" or "fp32"
    epochs_completed: int
    diverged_epoch: int | None
    dataset: dict  # the dataset's metadata (DATASET_KEYS)
    normalisation: Normalisation  # the map from metres and radians to what the model reads
    snapshots: dict[int, Weights]  # epoch -> the weights at its end (training.snapshots)
    epoch: int  # the epoch whose weights ``model`` holds
    history: "pd.DataFrame | None" = None  # history.csv: the loss terms per epoch
    metrics: "pd.DataFrame | None" = None  # metrics.json: a row per scored epoch; None if unscored

    def __repr__(self) -> str:
        """One line (the dataclass's own would print every weight): who, and which weights."""
        return (
            f"<Trained {self.run.folder}: {self.run.loss.describe(self.run.hyper)}, "
            f"epoch {self.epoch} of {self.epochs_completed}, {self.status}>"
        )

    @property
    def network(self) -> TrajectoryAutoencoder:
        """The model, which a run that diverged before its first epoch ended does not have."""
        if self.model is None:
            raise ValueError(f"{self.run.folder} diverged before its first epoch: it has no model")
        return self.model

    def at(self, epoch: int) -> "Trained":
        """The run with the weights it had at the end of ``epoch``: these, or a snapshot's."""
        if not isinstance(epoch, numbers.Integral) or isinstance(epoch, bool):
            kept = ", ".join(str(e) for e in self.kept_epochs)
            raise TypeError(f"epoch {epoch!r}: expected an epoch number, one of {kept}")
        if epoch == self.epoch:
            return self
        network = self.network
        if epoch not in self.snapshots:
            kept = ", ".join(str(e) for e in self.kept_epochs)
            raise ValueError(
                f"{self.run.folder} kept no weights of epoch {epoch}, only of epochs {kept}"
            )
        model = copy.deepcopy(network)
        model.load_state_dict(self.snapshots[epoch])
        # the weights held now become a snapshot of the new view, so that it can go back to them
        held: dict[int, Weights] = {**self.snapshots, self.epoch: network.state_dict()}
        return dataclasses.replace(self, model=model.eval(), epoch=epoch, snapshots=held)

    @property
    def kept_epochs(self) -> list[int]:
        """The epochs whose weights ``at`` opens: the snapshots', and those held now."""
        return sorted({*self.snapshots, self.epoch})

    @property
    def latent_dim(self) -> int:
        return self.network.latent_dim

    @torch.no_grad()
    def encode_flat(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        """Float64 codes ``mu`` and, for a VAE, the log-variances of flattened normalised
        trajectories, in batches."""
        parts = [self.network.encode(torch.as_tensor(batch)) for batch in chunked(x)]
        mu = torch.cat([mu for mu, _ in parts]).double().numpy()
        logvars = [logvar for _, logvar in parts if logvar is not None]  # a VAE's, not an AE's
        return mu, torch.cat(logvars).double().numpy() if logvars else None

    @torch.no_grad()
    def decode_flat(self, z: np.ndarray) -> np.ndarray:
        """Flattened normalised trajectories (n, T*D) of codes ``z``, in batches."""
        batches = (torch.as_tensor(batch, dtype=torch.float32) for batch in chunked(z))
        return torch.cat([self.network.decode(batch) for batch in batches]).numpy()

    @property
    def channels(self) -> list[str]:
        """The trajectory's channels: the last axis of what ``encode`` reads, ``decode`` writes."""
        return list(self.dataset["channels"])

    @property
    def units(self) -> list[str]:
        return list(self.dataset["units"])

    @property
    def timesteps(self) -> int:
        return int(self.dataset["timesteps"])

    @property
    def label(self) -> str:
        """Who the run is, for titles: ``2d VAE beta 5, gamma 5, seed 0``."""
        run = self.run
        model = run.loss.describe(run.hyper)
        setting = "" if run.setting == "baseline" else f", {run.setting}"
        return f"{run.variant} {model}, seed {run.seed}{setting}"

    def encode(self, trajectories: Any) -> np.ndarray:
        """Codes ``mu`` (n, latent_dim) of trajectories (n, T, D) in metres and radians."""
        x = np.asarray(trajectories, dtype=DTYPE)
        if x.ndim != 3 or x.shape[1:] != (self.timesteps, len(self.channels)):
            raise ValueError(
                f"expected trajectories of shape (n, {self.timesteps}, {len(self.channels)}) "
                f"(channels {', '.join(self.channels)}), got {x.shape}"
            )
        return self.encode_flat(self.normalisation.apply(x).reshape(len(x), -1))[0]

    def decode(self, z: Any) -> np.ndarray:
        """Trajectories (n, T, D) in metres and radians of codes (n, latent_dim) or one code."""
        z = np.atleast_2d(np.asarray(z, dtype=np.float64))
        if z.shape[1] != self.latent_dim:
            raise ValueError(f"expected codes of {self.latent_dim} latents, got shape {z.shape}")
        flat = self.decode_flat(z)
        return self.normalisation.invert(flat.reshape(len(z), self.timesteps, -1))

    def reconstruct(self, trajectories: Any) -> np.ndarray:
        """The trajectories decoded from their own codes ``mu``."""
        return self.decode(self.encode(trajectories))

    def final_metrics(self) -> "pd.Series":
        """The metrics of the weights held (Table 1's row for the last epoch's)."""
        if self.metrics is None:
            raise FileNotFoundError(f"{self.run.folder} has no metrics.json yet: it is not scored")
        return self.metrics[self.metrics["epoch"] == self.epoch].iloc[0]


def load_trained(path: Path | str) -> Trained:
    """The trained run in ``path`` with its last weights; its model is None if the run diverged
    before its first epoch finished."""
    try:
        checkpoint = torch.load(path, map_location="cpu", weights_only=False)
        model = None
        if checkpoint["state_dict"] is not None:
            model = TrajectoryAutoencoder(**checkpoint["model_kwargs"])
            model.load_state_dict(checkpoint["state_dict"])
            model.eval()
        normalisation = checkpoint["normalisation"]
        trained = Trained(
            model,
            Run.from_params(checkpoint["run"]),
            **{
                k: checkpoint[k]
                for k in ("config", "status", "precision", "epochs_completed", "diverged_epoch")
            },
            dataset=checkpoint["dataset"],
            normalisation=Normalisation(
                *(np.asarray(normalisation[k], dtype=np.float32) for k in ("offset", "scale"))
            ),
            snapshots=checkpoint["snapshots"],
            epoch=checkpoint["epochs_completed"],
        )
    except Exception as err:
        raise ValueError(
            f"{path} is not a readable model checkpoint of this version of armvae "
            f"({type(err).__name__}: {err}); re-train it: `snakemake --cores 2 --forcerun {path}`"
            ", with the --configfile of its scale (configs/<scale>.yaml) unless it is the default"
        ) from err
    return trained


def save_resume(
    path: Path,
    identity: dict,
    epoch: int,
    model: torch.nn.Module,
    optimizer: Optimizer,
    order_rng: torch.Generator,
    history: list[dict],
    seconds: float,
    snapshots: dict[int, Weights],
) -> None:
    """Everything needed to continue after ``epoch`` exactly as if never stopped."""
    cuda = next(model.parameters()).is_cuda
    with replacing(path) as tmp:
        save_checkpoint(
            {
                "identity": identity,
                "epoch": epoch,
                "model": model.state_dict(),
                "optimizer": optimizer.state_dict(),
                "order_rng": order_rng.get_state(),
                "torch_rng": torch.get_rng_state(),
                "cuda_rng": torch.cuda.get_rng_state() if cuda else None,
                "history": history,
                "seconds": seconds,
                "snapshots": snapshots,
            },
            tmp,
        )


def load_resume(path: Path, identity: dict) -> dict | None:
    """The resume checkpoint of this exact run and dataset, or None (missing, unreadable, or
    another run's or dataset's: it only costs the epochs it held)."""
    if not path.is_file():
        return None
    try:
        state = torch.load(path, map_location="cpu", weights_only=False)
    except Exception as err:
        print(f"ignoring unreadable resume checkpoint {path}: {err}")
        return None
    held = state.get("identity") or {}
    for part in identity:
        if held.get(part) != identity[part]:
            print(
                f"ignoring resume checkpoint {path}: it belongs to another {part} "
                f"({held.get(part)}, not {identity[part]})"
            )
            return None
    return state


def restore(
    state: dict, model: torch.nn.Module, optimizer: Optimizer, order_rng: torch.Generator
) -> tuple[list[dict], int, float, dict[int, Weights]]:
    """Load a resume checkpoint into the run; return its history, next epoch, seconds and
    snapshots."""
    model.load_state_dict(state["model"])
    optimizer.load_state_dict(state["optimizer"])
    order_rng.set_state(state["order_rng"])
    torch.set_rng_state(state["torch_rng"])
    if state["cuda_rng"] is not None:
        torch.cuda.set_rng_state(state["cuda_rng"])
    return state["history"], state["epoch"] + 1, state["seconds"], state["snapshots"]


@contextlib.contextmanager
def exclusive(lock: Path, what: str) -> Iterator[None]:
    """Hold ``lock`` (an flock, which ends with its process however it ends) while training
    ``what``; refuse, naming the holder, if another process holds it."""
    lock.parent.mkdir(parents=True, exist_ok=True)
    with open(lock, "a+") as handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            handle.seek(0)
            raise RuntimeError(
                f"{what} is being trained by process {handle.read().strip() or '?'}, which holds "
                f"{lock}: let it finish or stop it, then run again"
            ) from None
        handle.truncate(0)
        handle.write(f"{os.getpid()}\n")
        handle.flush()
        try:
            yield
        finally:
            lock.unlink(missing_ok=True)
