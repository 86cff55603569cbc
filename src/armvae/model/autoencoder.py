"""The MLP autoencoders of docs/method.md §4 and their loss.

One class covers the family: ``variational=False`` is the AE (one deterministic latent head, no
sampling, no KL); ``variational=True`` is the VAE whose loss weights beta and gamma make it a
VAE, beta-VAE, Decorr VAE or beta-Decorr VAE.
"""

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import torch
from torch import nn
from torch.nn import functional as F

ENCODER_HIDDEN = (512, 256, 128, 128)


def mlp(sizes: Sequence[int]) -> nn.Sequential:
    """Hidden layers Linear -> BatchNorm1d -> ReLU between consecutive ``sizes``.

    The Linear has no bias: BatchNorm subtracts the batch mean, so a bias there would get zero
    gradient and change nothing; BatchNorm's own shift plays its role.
    """
    layers = []
    for fan_in, fan_out in itertools.pairwise(sizes):
        layers += [
            nn.Linear(fan_in, fan_out, bias=False),
            nn.BatchNorm1d(fan_out),
            nn.ReLU(inplace=True),
        ]
    return nn.Sequential(*layers)


class Output(NamedTuple):
    reconstruction: torch.Tensor
    mu: torch.Tensor
    logvar: torch.Tensor | None  # None for the AE
    z: torch.Tensor  # sampled latent (the VAE), or mu (the AE)


class TrajectoryAutoencoder(nn.Module):
    """Encoder FC(512)-FC(256)-FC(128)-FC(128) -> latent; decoder the mirror -> FC(T*D)."""

    def __init__(
        self,
        input_dim: int,
        latent_dim: int = 15,
        hidden: Sequence[int] = ENCODER_HIDDEN,
        variational: bool = True,
    ) -> None:
        super().__init__()
        hidden = tuple(hidden)
        self.variational = variational
        self.latent_dim = latent_dim
        self.encoder = mlp((input_dim, *hidden))
        # the latent layer: a mean head, and for the VAE a log-variance head, as one Linear
        self.latent = nn.Linear(hidden[-1], latent_dim * (2 if variational else 1))
        self.decoder = nn.Sequential(
            mlp((latent_dim, *hidden[::-1])), nn.Linear(hidden[0], input_dim)
        )

    def encode(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor | None]:
        h = self.latent(self.encoder(x))
        return h.chunk(2, dim=-1) if self.variational else (h, None)

    def decode(self, z: torch.Tensor) -> torch.Tensor:
        return self.decoder(z)

    def forward(self, x: torch.Tensor) -> Output:
        mu, logvar = self.encode(x)
        z = mu
        if logvar is not None:
            # the noise is drawn in fp32 whatever the compute precision, so that bf16 and fp32
            # runs of one seed draw the same numbers
            z = mu + torch.randn_like(mu, dtype=torch.float32) * torch.exp(0.5 * logvar)
        return Output(self.decode(z), mu, logvar, z)


def kl_standard_normal(mu: torch.Tensor, logvar: torch.Tensor) -> torch.Tensor:
    """KL(N(mu, sigma^2) || N(0, I)) per sample, summed over latent dimensions."""
    return 0.5 * (mu.square() + logvar.exp() - 1.0 - logvar).sum(dim=-1)


def decov(z: torch.Tensor) -> torch.Tensor:
    """DeCov: half the squared off-diagonal Frobenius norm of the (1/N) covariance of z."""
    centred = z - z.mean(dim=0)
    cov = centred.T @ centred / len(z)
    return 0.5 * (cov.square().sum() - cov.diagonal().square().sum())


RECONSTRUCTIONS = ("sum", "mean")  # the squared error over a trajectory's T*D values
DECOV_CODES = ("z", "mu")  # the code that DeCov decorrelates


@dataclass(frozen=True)
class Objective:
    """The loss w recon + beta KL + gamma DeCov, with the choices the paper leaves open
    (docs/method.md §9): the reconstruction error summed over a trajectory's T*D values or their
    mean (which weighs the KL T*D times more), its weight ``w`` against the other terms, and DeCov
    on the sample ``z`` or on ``mu``."""

    beta: float = 0.0
    gamma: float = 0.0
    reconstruction: str = "sum"
    decov_on: str = "z"
    reconstruction_weight: float = 1.0

    def __post_init__(self) -> None:
        if self.reconstruction not in RECONSTRUCTIONS:
            raise ValueError(f"reconstruction {self.reconstruction!r}: expected {RECONSTRUCTIONS}")
        if self.decov_on not in DECOV_CODES:
            raise ValueError(f"decov_on {self.decov_on!r}: expected {DECOV_CODES}")
        if not self.reconstruction_weight > 0:
            raise ValueError(f"reconstruction_weight {self.reconstruction_weight!r}: expected > 0")


def loss_terms(x: torch.Tensor, out: Output, objective: Objective) -> dict[str, torch.Tensor]:
    """w recon (squared error summed or averaged over T*D, mean over the batch) + beta KL + gamma
    DeCov, keyed by ``layout.TERMS``; ``recon`` itself is reported without its weight."""
    reduction = objective.reconstruction
    recon = F.mse_loss(out.reconstruction, x, reduction=reduction)
    if reduction == "sum":
        recon = recon / len(x)
    kl = (
        kl_standard_normal(out.mu, out.logvar).mean()
        if out.logvar is not None
        else recon.new_zeros(())
    )
    dc = decov(out.z if objective.decov_on == "z" else out.mu)
    total = objective.reconstruction_weight * recon + objective.beta * kl + objective.gamma * dc
    return {"total": total, "recon": recon, "kl": kl, "decov": dc}
