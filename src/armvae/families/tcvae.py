"""beta-TCVAE (Chen, Li, Grosse, Duvenaud 2018): the KL to the prior with its total correlation
weighted beta times, which penalises latents that are dependent in the aggregate posterior.

The KL splits into index-code mutual information, total correlation (TC) and dimension-wise KL;
as in disentanglement_lib, the loss is the analytic KL plus (beta - 1) TC, the TC estimated on
each batch by minibatch-weighted sampling: log q(z_i) by the mean over the batch of q(z_i | x_j).
Chen et al.'s estimator subtracts a further log N (N the dataset size) from each log density,
which moves the estimate by (D - 1) log N and no gradient; without it the estimate is consistent
where the batch is the whole data, near 0 for independent codes.
"""

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from .base import Code, Family, Hyper, Objective

if TYPE_CHECKING:
    from torch import Tensor

LOG_2PI = math.log(2 * math.pi)


def gaussian_log_density(z: "Tensor", mu: "Tensor", logvar: "Tensor") -> "Tensor":
    """log N(z; mu, exp(logvar)) elementwise (broadcasting)."""
    return -0.5 * (LOG_2PI + logvar + (z - mu).square() * (-logvar).exp())


def total_correlation(z: "Tensor", mu: "Tensor", logvar: "Tensor") -> "Tensor":
    """The minibatch-weighted estimate of KL(q(z) || prod_d q(z_d)) over a batch of samples
    ``z`` of the posteriors N(mu, exp(logvar)), each (M, D)."""
    # log q(z_i,d | x_j) at [i, j, d]
    log_q = gaussian_log_density(z.unsqueeze(1), mu.unsqueeze(0), logvar.unsqueeze(0))
    log_m = math.log(len(z))
    log_qz = log_q.sum(dim=2).logsumexp(dim=1) - log_m
    log_qz_marginals = (log_q.logsumexp(dim=1) - log_m).sum(dim=1)
    return (log_qz - log_qz_marginals).mean()


@dataclass(frozen=True)
class TotalCorrelation(Objective):
    """KL + (beta - 1) TC: beta 1 is the VAE."""

    def weights(self, values: Sequence[float]) -> tuple[tuple[str, float], ...]:
        (beta,) = values
        return (("kl", 1.0), ("tc", beta - 1.0))

    def penalties(self, code: Code) -> dict[str, "Tensor"]:
        assert code.logvar is not None, "beta-TCVAE is variational"
        return {"tc": total_correlation(code.z, code.mu, code.logvar)}


TCVAE = TotalCorrelation(
    "tcvae", "beta-TCVAE", (Hyper("beta", "beta"),), extra_terms=("tc",), estimated_per_batch=True
)
FAMILIES = (Family("beta-TCVAE", TCVAE, paper=False, reference="Chen et al. 2018"),)
