"""Evaluate one trained run, or any Coder, on its variant's test split (docs/method.md §6).

Scoring is three steps: ``inputs_of`` reads what the dataset gives (the normalised test split, the
subsamples, the prior's draws), once for all the epochs of a run; ``codes_of`` asks the coder for
everything the metrics read of those (the codes, the reconstructions, the decodings of the prior's
draws and of traversals); the metrics are then pure functions of the arrays (``metrics_of``). Each
random number is drawn in one fixed order. The latent code of a trajectory is the encoder's mean
``mu`` and reconstructions decode ``mu``, unless ``evaluation.code`` or
``evaluation.reconstruct_from`` asks for a posterior sample ``z``. Metrics whose cost grows faster
than linearly (MIG, DCI) use seeded subsamples whose sizes are in the config (``evaluation``).
"""

import math
import sys
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np
import torch

from ..data.dataset import Dataset, Normalisation, flat_normalised, spatial_channels
from ..families.base import decov, kl_standard_normal
from ..model.checkpoint import load_trained
from ..study import BASELINE
from . import metrics


class Coder(Protocol):
    """What evaluation scores: an encoder to ``latent_dim`` codes and a decoder back to the whole
    trajectory, both on flattened (n, T*D) arrays normalised the coder's own way. A trained run
    is one (armvae.model.checkpoint.Trained), and so is each reference encoder
    (armvae.evaluate.references)."""

    @property
    def latent_dim(self) -> int: ...

    @property
    def normalisation(self) -> Normalisation:
        """From metres and radians to what the coder reads."""
        ...

    def encode_flat(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        """Float64 codes ``mu`` (n, latent_dim) and, for a VAE, the log-variances, else None."""
        ...

    def decode_flat(self, z: np.ndarray) -> np.ndarray:
        """Normalised flattened trajectories (n, T*D) of the codes ``z``."""
        ...


def physical(coder: Coder, flat: np.ndarray, data: Dataset) -> np.ndarray:
    """The coder's flattened trajectories -> (n, T, D) in metres and radians."""
    return coder.normalisation.invert(flat.reshape(len(flat), data.meta["timesteps"], -1))


def traversal_trajectories(
    coder: Coder, data: Dataset, latent: int, values: np.ndarray
) -> np.ndarray:
    """Whole trajectories (V, T, D) decoded with every latent 0 except ``latent`` = each value:
    the joint angles too, which pose the arm of the animated traversal."""
    z = np.zeros((len(values), coder.latent_dim))
    z[:, latent] = values
    return physical(coder, coder.decode_flat(z), data)


def traversal_paths(coder: Coder, data: Dataset, latent: int, values: np.ndarray) -> np.ndarray:
    """End-effector paths (V, T, C) decoded with every latent 0 except ``latent`` = each value."""
    trajectories = traversal_trajectories(coder, data, latent, values)
    return trajectories[..., spatial_channels(data.meta["channels"])]


def traversal_values(count: int, limit: float) -> np.ndarray:
    """The latent values of a traversal: ``count`` equally spaced in [-limit, limit]."""
    return np.linspace(-limit, limit, count)


def subsample(n: int, size: int, rng: np.random.Generator) -> np.ndarray:
    return np.sort(rng.choice(n, size=min(n, size), replace=False))


def say_if_capped(size: int, splits: dict[str, int]) -> None:
    """A subsample of ``evaluation.metric_samples`` is capped at its split's size (``subsample``):
    said once a job (scoring reads its inputs once), in its log, so that a small study's MIG and
    DCI are not taken for those of the size the config asks for."""
    caps = [f"{n} {name} trajectories" for name, n in splits.items() if n < size]
    if caps:
        print(
            f"warning: evaluation.metric_samples {size} is more than the split holds: capped at "
            + " and ".join(caps),
            file=sys.stderr,
        )


def finite_or_none(value: float) -> float | None:
    """JSON-safe scalar: a Python float, or None where it is not finite."""
    value = float(value)
    return value if math.isfinite(value) else None


def evaluate(
    model_path: Path | str,
    data: Dataset,
    settings: dict,
    families: Iterable[str],
    setting: str = BASELINE,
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
        **run.hyper_columns(),
        "seed": run.seed,
        "families": list(families),
        "setting": setting,
        "status": trained.status,
        "epochs_completed": trained.epochs_completed,
        "diverged_epoch": trained.diverged_epoch,
    }

    inputs = None if trained.model is None else inputs_of(trained, data, settings)

    def row(epoch: int, final: bool) -> dict:
        head = identity | {"epoch": epoch, "final": final}
        if inputs is None or (final and trained.status != "completed"):
            return head
        return head | score(trained.at(epoch), data, settings, inputs)

    return [row(e, False) for e in sorted(trained.snapshots)] + [
        row(trained.epochs_completed, True)
    ]


def read_code(
    mu: np.ndarray, logvar: np.ndarray | None, which: str, rng: np.random.Generator
) -> np.ndarray:
    """The code a metric reads (``evaluation.code``) or the MAE decodes
    (``evaluation.reconstruct_from``): the mean ``mu``, or a sample z ~ N(mu, sigma^2); the AE and
    the reference encoders have no sigma, so their z is mu."""
    if which == "mu" or logvar is None:
        return mu
    return mu + np.exp(0.5 * logvar) * rng.standard_normal(mu.shape)


@dataclass(frozen=True)
class Inputs:
    """What scoring reads of the dataset, in one coder's normalisation: the same for every epoch
    of a run, so made once per run (``inputs_of``)."""

    x: np.ndarray  # the test split as the coder reads it (n, T*D)
    truth: np.ndarray  # the test trajectories in metres and radians (n, T, D)
    factors: np.ndarray  # the test split's factors (n, K), float64
    pick: np.ndarray  # the test rows that MIG and DCI read
    train_x: np.ndarray  # a subsample of the training split as the coder reads it
    train_factors: np.ndarray  # and its factors
    prior_z: np.ndarray  # draws z ~ N(0, I), whose decodings are the prior's trajectories
    traversal_values: np.ndarray  # the values each latent takes in its traversal


def inputs_of(coder: Coder, data: Dataset, settings: dict) -> Inputs:
    """The dataset's side of scoring: the subsamples and the prior's draws come from one
    generator seeded with ``evaluation.seed``, consumed in this order."""
    rng = np.random.default_rng(settings["seed"])
    x = flat_normalised(data, "test", coder.normalisation)
    say_if_capped(settings["metric_samples"], {"test": len(x), "training": len(data.train)})
    pick = subsample(len(x), settings["metric_samples"], rng)
    train_pick = subsample(len(data.train), settings["metric_samples"], rng)
    return Inputs(
        x=x,
        truth=np.asarray(data.test),
        factors=np.asarray(data.test_factors, dtype=np.float64),
        pick=pick,
        train_x=flat_normalised(data, "train", coder.normalisation, train_pick),
        train_factors=np.asarray(data.train_factors, dtype=np.float64)[train_pick],
        prior_z=rng.standard_normal((settings["prior_samples"], coder.latent_dim)),
        traversal_values=traversal_values(
            settings["traversal_values"], settings["traversal_range"]
        ),
    )


@dataclass(frozen=True)
class Codes:
    """What a coder makes of the inputs: every array the metrics read."""

    inputs: Inputs
    mu: np.ndarray  # the test split's codes' means
    logvar: np.ndarray | None  # and log-variances (a VAE's)
    codes: np.ndarray  # the codes the metrics read (evaluation.code)
    decoded: np.ndarray  # x decoded from evaluation.reconstruct_from, flattened
    reconstruction: np.ndarray  # the same in metres and radians (n, T, D)
    train_codes: np.ndarray  # the codes of the training subsample
    prior: np.ndarray  # decodings of the prior's draws in metres and radians
    traversals: list[np.ndarray]  # per latent, the end-effector paths of its traversal


def codes_of(coder: Coder, inputs: Inputs, data: Dataset, settings: dict) -> Codes:
    """Everything the metrics read of ``coder``: the posterior samples (``evaluation.code`` or
    ``reconstruct_from`` z) come from a generator of their own, consumed in this order."""
    mu, logvar = coder.encode_flat(inputs.x)
    draws = np.random.default_rng([settings["seed"], 1])  # the z samples, apart from the subsamples
    codes = read_code(mu, logvar, settings["code"], draws)
    decoded = coder.decode_flat(read_code(mu, logvar, settings["reconstruct_from"], draws))
    values = inputs.traversal_values
    return Codes(
        inputs=inputs,
        mu=mu,
        logvar=logvar,
        codes=codes,
        decoded=decoded,
        reconstruction=physical(coder, decoded, data),
        train_codes=read_code(*coder.encode_flat(inputs.train_x), settings["code"], draws),
        prior=physical(coder, coder.decode_flat(inputs.prior_z), data),
        traversals=[traversal_paths(coder, data, i, values) for i in range(mu.shape[1])],
    )


@dataclass(frozen=True)
class Readings:
    """What several metrics read of the codes: their |r| with the factors, which latents are
    active, and the factors' linear and trees' probes."""

    corr: np.ndarray  # factors x latents
    active: np.ndarray  # a bool per latent
    probes: np.ndarray  # per factor, |r| with its linear prediction from every latent
    active_probes: np.ndarray  # the same from the active latents alone
    trees: metrics.TreeProbe  # fitted on the training codes, predicting the picked test rows
    tree_probes: np.ndarray  # per factor, |r| with the trees' prediction


def readings(c: Codes, settings: dict) -> Readings:
    i = c.inputs
    active = metrics.active_latents(c.mu, settings["active_threshold"])  # Var(mu), by definition
    trees = metrics.tree_probe(
        i.train_factors, c.train_codes, c.codes[i.pick], settings["dci_trees"], settings["seed"]
    )
    return Readings(
        corr=metrics.abs_correlation(i.factors, c.codes, settings["correlation"]),
        active=active,
        probes=metrics.probe_corr(c.train_codes, i.train_factors, c.codes, i.factors),
        active_probes=metrics.probe_corr(
            c.train_codes[:, active], i.train_factors, c.codes[:, active], i.factors
        ),
        trees=trees,
        tree_probes=metrics.prediction_corr(trees.predictions, i.factors[i.pick]),
    )


def matched_corrs(r: Readings, matching: str) -> dict:
    """``mean_corr`` and ``mean_corr_active`` in the configured reading (``evaluation.matching``):
    from the |r| matrix (assignment, best), or from the linear probe's per-factor |r| of all codes
    and of the active latents alone (probe)."""
    if matching == "probe":
        return {
            "mean_corr": float(r.probes.mean()),
            "mean_corr_active": float(r.active_probes.mean()),
        }
    return {
        "mean_corr": metrics.mean_corr(r.corr, matching),
        "mean_corr_active": metrics.mean_corr_active(r.corr, r.active, matching),
    }


def reconstruction_errors(c: Codes, channels: list[str]) -> dict:
    """The MAE of the normalised values, and per channel in its unit."""
    per_channel = metrics.channel_mae(c.reconstruction, c.inputs.truth)
    return {
        "recon_mae": float(np.abs(c.decoded - c.inputs.x).mean(dtype=np.float64)),
        **{f"recon_mae_{ch}": float(e) for ch, e in zip(channels, per_channel, strict=True)},
    }


def divergences(mu: np.ndarray, logvar: np.ndarray | None, codes: np.ndarray) -> dict:
    """The posterior's KL to the prior (the loss's own term; a VAE's only), the KL of the codes'
    aggregate, and the codes' DeCov (the loss's own function)."""
    kl = None
    if logvar is not None:
        kl = float(kl_standard_normal(torch.from_numpy(mu), torch.from_numpy(logvar)).mean())
    return {
        "kl_latent": kl,
        "kl_aggregate": finite_or_none(metrics.kl_aggregate(codes)),
        "decorrelation": float(decov(torch.from_numpy(codes))),
    }


def disentanglement(c: Codes, r: Readings, settings: dict) -> dict:
    """The mean correlation in every reading, the active units, MIG, SAP and DCI."""
    picked = c.inputs.factors[c.inputs.pick]  # the test rows that MIG and DCI read
    return {
        **matched_corrs(r, settings["matching"]),
        "active_units": int(r.active.sum()),
        "mean_corr_max": metrics.mean_corr_max(r.corr),
        "probe_corr": float(r.probes.mean()),
        "probe_corr_trees": float(r.tree_probes.mean()),
        "mig": metrics.mig(picked, c.codes[c.inputs.pick], settings["mig_bins"]),
        "sap": metrics.sap(r.corr),
        **metrics.dci_scores(r.trees, picked),
    }


def kinematic_errors(c: Codes, channels: list[str], link_lengths: list[float]) -> dict:
    return {
        "kinematic_error_recon": metrics.kinematic_error(c.reconstruction, channels, link_lengths),
        "kinematic_error_prior": metrics.kinematic_error(c.prior, channels, link_lengths),
    }


def per_latent(c: Codes, r: Readings) -> dict:
    """The metrics with a value per factor or latent (metrics.json's, not metrics.csv's)."""
    return {
        "corr_matrix": r.corr.tolist(),
        "probe_corr_factors": r.probes.tolist(),
        "probe_corr_trees_factors": r.tree_probes.tolist(),
        "active_latents": [int(i) for i in np.flatnonzero(r.active)],
        "traversal_scores": [metrics.traversal_score(paths) for paths in c.traversals],
    }


def metrics_of(c: Codes, settings: dict, channels: list[str], link_lengths: list[float]) -> dict:
    """Every metric of the codes (docs/method.md §6), in metrics.json's order."""
    r = readings(c, settings)
    return {
        **reconstruction_errors(c, channels),
        **divergences(c.mu, c.logvar, c.codes),
        **disentanglement(c, r, settings),
        **kinematic_errors(c, channels, link_lengths),
        **per_latent(c, r),
    }


def score(coder: Coder, data: Dataset, settings: dict, inputs: Inputs | None = None) -> dict:
    """Every metric of a coder on the dataset's test split (docs/method.md §6); ``inputs`` where
    coders of one normalisation and latent size share them (the epochs of a run)."""
    meta = data.meta
    codes = codes_of(coder, inputs or inputs_of(coder, data, settings), data, settings)
    return metrics_of(codes, settings, meta["channels"], meta["link_lengths"])
