"""DIP-VAE (Kumar, Sattigeri, Balakrishnan 2018): the VAE's KL plus a penalty that moves the
covariance of the codes towards the identity, lambda_od on its off-diagonal entries and
lambda_d = lambda_d_factor * lambda_od on its diagonal's distance from 1 (as disentanglement_lib
parametrises it). DIP-VAE-I penalises the covariance of the encoder's means; DIP-VAE-II that of
the sampled codes, the means' covariance plus the mean of the encoder's own (diagonal) one.
"""

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from .base import Code, Family, Hyper, Objective, covariance, off_diagonal_square

if TYPE_CHECKING:
    from torch import Tensor


def dip_penalties(cov: "Tensor") -> dict[str, "Tensor"]:
    """The two unweighted penalties of a covariance matrix: the sum of squares of its
    off-diagonal entries, and of its diagonal's distance from 1."""
    return {"dip_od": off_diagonal_square(cov), "dip_d": (cov.diagonal() - 1.0).square().sum()}


@dataclass(frozen=True)
class DisentangledPrior(Objective):
    """KL + lambda_od dip_od + lambda_d dip_d, of the means' (I) or the codes' (II) covariance."""

    sampled: bool = False  # II: the covariance of z, not of mu

    def weights(self, values: Sequence[float]) -> tuple[tuple[str, float], ...]:
        lambda_od, lambda_d_factor = values
        return (("kl", 1.0), ("dip_od", lambda_od), ("dip_d", lambda_d_factor * lambda_od))

    def penalties(self, code: Code) -> dict[str, "Tensor"]:
        cov = covariance(code.mu)
        if self.sampled:
            assert code.logvar is not None, "DIP-VAE is variational"
            cov = cov + code.logvar.exp().mean(dim=0).diag()
        return dip_penalties(cov)


HYPER = (Hyper("lambda_od", "od"), Hyper("lambda_d_factor", "df"))
TERMS = ("dip_od", "dip_d")
DIP_I = DisentangledPrior("dipvae1", "DIP-VAE-I", HYPER, extra_terms=TERMS)
DIP_II = DisentangledPrior("dipvae2", "DIP-VAE-II", HYPER, extra_terms=TERMS, sampled=True)
FAMILIES = (
    Family("DIP-VAE-I", DIP_I, paper=False, reference="Kumar et al. 2018"),
    Family("DIP-VAE-II", DIP_II, paper=False, reference="Kumar et al. 2018"),
)
