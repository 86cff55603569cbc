"""The paper's objective, w recon + beta KL + gamma DeCov (docs/method.md §5), and its four
families: a pair (beta, gamma) that several of them list is one run that belongs to each."""

from collections.abc import Sequence
from dataclasses import dataclass

from .base import Family, Hyper, Objective


@dataclass(frozen=True)
class Decorrelated(Objective):
    """The VAE's KL to the prior weighted by beta, DeCov of the code weighted by gamma."""

    def weights(self, values: Sequence[float]) -> tuple[tuple[str, float], ...]:
        beta, gamma = values
        return (("kl", beta), ("decov", gamma))


VAE = Decorrelated(
    "vae", "VAE", (Hyper("beta", "beta"), Hyper("gamma", "gamma")), reads_decov_on=True
)
PAPER = "Valdenegro-Toro, Harnack, Wöhrle 2021"
FAMILIES = tuple(
    Family(name, VAE, paper=True, reference=reference)
    for name, reference in (
        ("VAE", "Kingma, Welling 2014"),
        ("beta-VAE", "Higgins et al. 2017"),
        ("Decorr VAE", f"{PAPER}, with the DeCov of Cogswell et al. 2016"),
        ("beta-Decorr VAE", PAPER),
    )
)
