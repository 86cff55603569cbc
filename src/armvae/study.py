"""The study as data: the grid of study.md §2 expanded once into unique training runs.

A run is one (variant, model, seed). The AE is always a run; every (beta, gamma) of every family
is a VAE run, and a pair that several families share is one run that belongs to all of them.
"""

from dataclasses import dataclass


def model_name(beta: float | None, gamma: float | None) -> str:
    """Folder name of a model: ``ae``, or ``vae_beta5_gamma0.1`` (numbers as Python's ``g``)."""
    return "ae" if beta is None else f"vae_beta{beta:g}_gamma{gamma:g}"


@dataclass(frozen=True)
class Run:
    variant: str
    beta: float | None  # None for the AE
    gamma: float | None
    seed: int
    families: tuple[str, ...]

    @property
    def model(self) -> str:
        return model_name(self.beta, self.gamma)

    @property
    def key(self) -> tuple[str, str, int]:
        return self.variant, self.model, self.seed


def model_families(families: dict) -> dict[tuple, tuple[str, ...]]:
    """(beta, gamma) -> the families it belongs to, the AE first as (None, None) -> ("AE",)."""
    members = {(None, None): ["AE"]}
    for family, grid in families.items():
        for beta in grid["beta"]:
            for gamma in grid["gamma"]:
                members.setdefault((float(beta), float(gamma)), []).append(family)
    return {pair: tuple(names) for pair, names in members.items()}


def expand_runs(config: dict) -> list[Run]:
    """Every unique run of the config, in a stable order (variant, model, seed)."""
    models = model_families(config["families"])
    return [
        Run(variant, beta, gamma, seed, families)
        for variant in config["variants"]
        for (beta, gamma), families in models.items()
        for seed in config["training"]["seeds"]
    ]
