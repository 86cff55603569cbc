"""Evaluate one trained run, or any Coder, on its variant's test split (docs/method.md §6).

The latent code of a trajectory is the encoder's mean ``mu`` and reconstructions decode ``mu``,
unless ``evaluation.code`` or ``evaluation.reconstruct_from`` asks for a posterior sample ``z``.
Metrics whose cost grows faster than linearly (MIG, DCI) use seeded subsamples whose sizes are
in the config (``evaluation``).
"""

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import torch

from . import metrics
from .dataset import Dataset, Normalisation, spatial_channels
from .models import TrajectoryAutoencoder, decov, kl_standard_normal
from .study import BASELINE
from .training import Trained, chunked, flat_normalised, load_trained


class Coder(Protocol):
    """What evaluation scores: an encoder to ``latent_dim`` codes and a decoder back to the whole
    trajectory, both on flattened (n, T*D) arrays normalised the coder's own way. A trained
    autoencoder is one (``ModelCoder``), and so is each reference encoder (armvae.references)."""

    latent_dim: int
    normalisation: Normalisation  # from metres and radians to what the coder reads

    def encode(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        """Float64 codes ``mu`` (n, latent_dim) and, for a VAE, the log-variances, else None."""
        ...

    def decode(self, z: np.ndarray) -> np.ndarray:
        """Normalised flattened trajectories (n, T*D) of the codes ``z``."""
        ...


@dataclass(frozen=True)
class ModelCoder:
    """A trained autoencoder (in eval mode) as a Coder, in batches of ``EVAL_BATCH`` rows."""

    model: TrajectoryAutoencoder
    normalisation: Normalisation

    @classmethod
    def of(cls, trained: Trained, epoch: int | None = None) -> "ModelCoder":
        """The model of a trained run at ``epoch`` (its last by default), reading trajectories
        normalised as it was trained on them (its checkpoint holds the map)."""
        epoch = trained.epochs_completed if epoch is None else epoch
        return cls(trained.model_at(epoch), trained.normalisation)

    @property
    def latent_dim(self) -> int:
        return self.model.latent_dim

    @torch.no_grad()
    def encode(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        parts = [self.model.encode(torch.as_tensor(batch)) for batch in chunked(x)]
        mu = torch.cat([p[0] for p in parts]).double().numpy()
        logvar = None if parts[0][1] is None else torch.cat([p[1] for p in parts]).double().numpy()
        return mu, logvar

    @torch.no_grad()
    def decode(self, z: np.ndarray) -> np.ndarray:
        batches = (torch.as_tensor(batch, dtype=torch.float32) for batch in chunked(z))
        return torch.cat([self.model.decode(batch) for batch in batches]).numpy()


def physical(coder: Coder, flat: np.ndarray, data: Dataset) -> np.ndarray:
    """The coder's flattened trajectories -> (n, T, D) in metres and radians."""
    return coder.normalisation.invert(flat.reshape(len(flat), data.meta["timesteps"], -1))


def traversal_paths(coder: Coder, data: Dataset, latent: int, values: np.ndarray) -> np.ndarray:
    """End-effector paths (V, T, C) decoded with every latent 0 except ``latent`` = each value."""
    z = np.zeros((len(values), coder.latent_dim))
    z[:, latent] = values
    return physical(coder, coder.decode(z), data)[..., spatial_channels(data.meta["channels"])]


def traversal_values(count: int, limit: float) -> np.ndarray:
    """The latent values of a traversal: ``count`` equally spaced in [-limit, limit]."""
    return np.linspace(-limit, limit, count)


def subsample(n: int, size: int, rng: np.random.Generator) -> np.ndarray:
    return np.sort(rng.choice(n, size=min(n, size), replace=False))


def finite_or_none(value):
    """JSON-safe scalar: a Python float, or None where it is not finite."""
    value = float(value)
    return value if math.isfinite(value) else None


def evaluate(
    model_path, data: Dataset, settings: dict, families, setting: str = BASELINE
) -> list[dict]:
    """Every metric of one run: a row per kept snapshot (``training.snapshots``), in epoch order,
    then the final model's row (``final``, the one Table 1 reads). A run that did not complete
    gets its status and null metrics in its final row. ``setting`` names the sensitivity
    setting the rows belong to (armvae.study.Setting)."""
    trained = load_trained(model_path)
    run = trained.run
    if data.meta["variant"] != run.variant:
        raise ValueError(
            f"{model_path} is a {run.variant} run but {data.directory} holds "
            f"{data.meta['variant']} data"
        )
    identity = {
        "config": trained.config,
        "variant": run.variant,
        "model": run.model,
        "beta": run.beta,
        "gamma": run.gamma,
        "seed": run.seed,
        "families": list(families),
        "setting": setting,
        "status": trained.status,
        "epochs_completed": trained.epochs_completed,
        "diverged_epoch": trained.diverged_epoch,
    }

    def row(epoch: int, final: bool) -> dict:
        head = identity | {"epoch": epoch, "final": final}
        if final and trained.status != "completed":
            return head
        return head | score(ModelCoder.of(trained, epoch), data, settings)

    return [row(e, False) for e in sorted(trained.snapshots)] + [
        row(trained.epochs_completed, True)
    ]


def read_code(mu: np.ndarray, logvar, which: str, rng: np.random.Generator) -> np.ndarray:
    """The code a metric reads (``evaluation.code``) or the MAE decodes
    (``evaluation.reconstruct_from``): the mean ``mu``, or a sample z ~ N(mu, sigma^2); the AE and
    the reference encoders have no sigma, so their z is mu."""
    if which == "mu" or logvar is None:
        return mu
    return mu + np.exp(0.5 * logvar) * rng.standard_normal(mu.shape)


def matched_corrs(
    corr: np.ndarray, probes: np.ndarray, active_probes: np.ndarray, active: np.ndarray, matching
) -> dict:
    """``mean_corr`` and ``mean_corr_active`` in the configured reading (``evaluation.matching``):
    from the |r| matrix (assignment, best), or from the linear probe's per-factor |r| of all codes
    and of the active latents alone (probe)."""
    if matching == "probe":
        return {"mean_corr": float(probes.mean()), "mean_corr_active": float(active_probes.mean())}
    return {
        "mean_corr": metrics.mean_corr(corr, matching),
        "mean_corr_active": metrics.mean_corr_active(corr, active, matching),
    }


def score(coder: Coder, data: Dataset, settings: dict) -> dict:
    """Every metric of a coder on the dataset's test split (docs/method.md §6)."""
    channels, link_lengths = data.meta["channels"], data.meta["link_lengths"]
    cpu = torch.device("cpu")
    x = flat_normalised(data, "test", coder.normalisation, cpu).numpy()
    mu, logvar = coder.encode(x)
    rng = np.random.default_rng(settings["seed"])
    draws = np.random.default_rng([settings["seed"], 1])  # the z samples, apart from the subsamples
    codes = read_code(mu, logvar, settings["code"], draws)
    decoded = coder.decode(read_code(mu, logvar, settings["reconstruct_from"], draws))
    reconstruction = physical(coder, decoded, data)
    corr = metrics.abs_correlation(data.test_factors, codes, settings["correlation"])
    active = metrics.active_latents(mu, settings["active_threshold"])  # Var(mu), by definition

    pick = subsample(len(mu), settings["metric_samples"], rng)
    train_pick = subsample(len(data.train), settings["metric_samples"], rng)
    train_codes = read_code(
        *coder.encode(flat_normalised(data, "train", coder.normalisation, cpu, train_pick).numpy()),
        settings["code"],
        draws,
    )
    factors = np.asarray(data.test_factors, dtype=np.float64)
    train_factors = np.asarray(data.train_factors, dtype=np.float64)[train_pick]
    probes = metrics.probe_corr(train_codes, train_factors, codes, factors)
    active_probes = metrics.probe_corr(
        train_codes[:, active], train_factors, codes[:, active], factors
    )
    trees = metrics.tree_probe(
        train_factors, train_codes, codes[pick], settings["dci_trees"], settings["seed"]
    )
    tree_probes = metrics.prediction_corr(trees.predictions, factors[pick])
    prior = physical(
        coder, coder.decode(rng.standard_normal((settings["prior_samples"], mu.shape[1]))), data
    )
    values = traversal_values(settings["traversal_values"], settings["traversal_range"])
    return {
        "recon_mae": float(np.abs(decoded - x).mean(dtype=np.float64)),
        **{
            f"recon_mae_{c}": float(e)
            for c, e in zip(
                channels, metrics.channel_mae(reconstruction, np.asarray(data.test)), strict=True
            )
        },
        "kl_latent": None
        if logvar is None
        else float(kl_standard_normal(torch.from_numpy(mu), torch.from_numpy(logvar)).mean()),
        "kl_aggregate": finite_or_none(metrics.kl_aggregate(codes)),
        "decorrelation": float(decov(torch.from_numpy(codes))),
        **matched_corrs(corr, probes, active_probes, active, settings["matching"]),
        "active_units": int(active.sum()),
        "mean_corr_max": metrics.mean_corr_max(corr),
        "probe_corr": float(probes.mean()),
        "probe_corr_trees": float(tree_probes.mean()),
        "mig": metrics.mig(factors[pick], codes[pick], settings["mig_bins"]),
        "sap": metrics.sap(corr),
        **metrics.dci_scores(trees, factors[pick]),
        "kinematic_error_recon": metrics.kinematic_error(reconstruction, channels, link_lengths),
        "kinematic_error_prior": metrics.kinematic_error(prior, channels, link_lengths),
        "corr_matrix": corr.tolist(),
        "probe_corr_factors": probes.tolist(),
        "probe_corr_trees_factors": tree_probes.tolist(),
        "active_latents": [int(i) for i in np.flatnonzero(active)],
        "traversal_scores": [
            metrics.traversal_score(traversal_paths(coder, data, i, values))
            for i in range(mu.shape[1])
        ],
    }
