"""Reference encoders (docs/method.md §6): what a linear method, or no information at all, scores on
the same metrics as the VAEs, so that Table 1 has a yardstick.

Each is fitted on (a seeded subsample of) the training split's normalised trajectories, reading
either every channel or the joint angles alone, and encodes to as many codes as the VAEs have
latents. Its decoder is the least-squares linear map from its codes back to the whole trajectory,
fitted on the same rows: for PCA and FastICA on every channel that is their own reconstruction;
for the joint-angle encoders it predicts the end-effector channels too; for random codes, which are
noise independent of the data, it can only learn the mean trajectory.
"""

from dataclasses import dataclass

import numpy as np
from sklearn.decomposition import PCA, FastICA
from sklearn.linear_model import LinearRegression

from ..data.dataset import Dataset, Normalisation, flat_normalised
from ..study import BASELINE
from .metrics_table import REFERENCE_FAMILY
from .scoring import score, subsample

JOINTS = ("q1", "q2", "q3")
# how each of armvae.evaluate.metrics_table.REFERENCES is built: (method, channels read)
METHODS = {
    "pca": ("pca", "all"),
    "pca_joints": ("pca", "joints"),
    "ica": ("ica", "all"),
    "ica_joints": ("ica", "joints"),
    "random": ("random", "all"),
}


@dataclass
class LinearCoder:
    """A fitted reference encoder and its linear decoder (an armvae.evaluate.scoring.Coder)."""

    latent_dim: int
    normalisation: Normalisation  # what it reads, as the runs of its config read it
    columns: np.ndarray  # the flattened input columns the encoder reads
    encoder: PCA | FastICA | None  # None: random codes
    decoder: LinearRegression
    rng: np.random.Generator  # the random codes' draws

    def encode_flat(self, x: np.ndarray) -> tuple[np.ndarray, None]:
        if self.encoder is None:
            return self.rng.standard_normal((len(x), self.latent_dim)), None
        return self.encoder.transform(x[:, self.columns]).astype(np.float64), None

    def decode_flat(self, z: np.ndarray) -> np.ndarray:
        return self.decoder.predict(z).astype(np.float32)


def read_columns(channels: list[str], timesteps: int, read: str) -> np.ndarray:
    """The columns of a flattened (T*D) trajectory that hold the channels ``read`` names."""
    picked = [i for i, c in enumerate(channels) if read == "all" or c in JOINTS]
    return np.array([t * len(channels) + i for t in range(timesteps) for i in picked])


def fit(
    name: str, data: Dataset, latent_dim: int, fit_samples: int, seed: int, normalisation: str
) -> LinearCoder:
    """Fit reference ``name`` on at most ``fit_samples`` training trajectories (seeded), read
    as ``normalisation`` (``training.normalisation``) makes them."""
    if name not in METHODS:
        raise ValueError(f"unknown reference encoder {name!r}: expected one of {list(METHODS)}")
    method, read = METHODS[name]
    rng = np.random.default_rng(seed)
    rows = subsample(len(data.train), fit_samples, rng)
    normalised = data.normalisation(normalisation)
    x = flat_normalised(data, "train", normalised, rows)
    columns = read_columns(data.meta["channels"], data.meta["timesteps"], read)
    encoder = {
        "pca": lambda: PCA(latent_dim, whiten=True, random_state=seed),
        "ica": lambda: FastICA(
            latent_dim, whiten="unit-variance", random_state=seed, max_iter=1000
        ),
        "random": lambda: None,
    }[method]()
    coder = LinearCoder(latent_dim, normalised, columns, encoder, LinearRegression(), rng)
    if encoder is not None:
        encoder.fit(x[:, columns])
    codes, _ = coder.encode_flat(x)
    coder.decoder.fit(codes, x)
    return coder


def evaluate_reference(
    name: str,
    data: Dataset,
    settings: dict,
    *,
    latent_dim: int,
    fit_samples: int,
    normalisation: str,
    config_name: str,
) -> list[dict]:
    """The metrics of reference ``name`` on the dataset, as a run's metrics.json holds them (one
    row, final, of no epoch): fitted with the evaluation seed, then scored exactly as a trained
    run is (armvae.evaluate.scoring.score)."""
    coder = fit(name, data, latent_dim, fit_samples, settings["seed"], normalisation)
    identity = {
        "config": config_name,
        "variant": data.meta["variant"],
        "model": name,
        "beta": None,
        "gamma": None,
        "seed": settings["seed"],
        "families": [REFERENCE_FAMILY],
        "setting": BASELINE,
        "status": "completed",
        "epochs_completed": None,
        "diverged_epoch": None,
        "epoch": None,
        "final": True,
    }
    return [identity | score(coder, data, settings)]
