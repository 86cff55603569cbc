"""The MLP autoencoders of docs/method.md §4 and their loss.

One class covers every family: ``variational=False`` is the AE (one deterministic latent head, no
sampling, no KL); ``variational=True`` the VAE, whose family's objective (armvae.families) gives
the terms its loss adds to the reconstruction error.
"""

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import torch
from torch import nn
from torch.nn import functional as F

from ..families import AE
from ..families.base import Code, Objective, decov, kl_standard_normal
from ..layout import TERMS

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


RECONSTRUCTIONS = ("sum", "mean")  # the squared error over a trajectory's T*D values
DECOV_CODES = ("z", "mu")  # the code that DeCov decorrelates


@dataclass(frozen=True)
class Loss:
    """A run's loss: w recon plus its objective's weighted terms at the run's hyper-parameters,
    with the choices the paper leaves open (docs/method.md §9): the reconstruction error summed
    over a trajectory's T*D values or their mean (which weighs the other terms T*D times more),
    its weight ``w``, and the code DeCov reads, the sample ``z`` or ``mu``."""

    objective: Objective = AE
    hyper: tuple[float, ...] = ()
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
        names = [h.name for h in self.objective.hyper]
        if len(self.hyper) != len(names):
            raise ValueError(
                f"{self.objective.label}: expected {len(names)} values {names}, got {self.hyper}"
            )

    @property
    def terms(self) -> tuple[str, ...]:
        """The names of ``loss_terms``, in order: ``TERMS``, then the objective's own."""
        return (*TERMS, *self.objective.extra_terms)


def loss_terms(x: torch.Tensor, out: Output, loss: Loss) -> dict[str, torch.Tensor]:
    """Every term of ``loss.terms``: ``total`` is w recon (squared error summed or averaged over
    T*D, mean over the batch) plus each term of the objective times its weight, summed in the
    objective's order; ``recon`` itself is reported without its weight."""
    reduction = loss.reconstruction
    recon = F.mse_loss(out.reconstruction, x, reduction=reduction)
    if reduction == "sum":
        recon = recon / len(x)
    code = Code(out.mu, out.logvar, out.z)
    terms = {
        "recon": recon,
        "kl": (
            kl_standard_normal(out.mu, out.logvar).mean()
            if out.logvar is not None
            else recon.new_zeros(())
        ),
        "decov": decov(out.z if loss.decov_on == "z" else out.mu),
        **loss.objective.penalties(code),
    }
    total = loss.reconstruction_weight * recon
    for term, weight in loss.objective.weights(loss.hyper):
        total = total + weight * terms[term]
    return {"total": total, **terms}
