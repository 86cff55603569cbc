"""The AE baseline: the deterministic autoencoder, trained on its reconstruction alone."""

from collections.abc import Sequence
from dataclasses import dataclass

from .base import Family, Objective


@dataclass(frozen=True)
class Reconstruction(Objective):
    """No term beside the reconstruction error, which therefore needs no weight."""

    def weights(self, values: Sequence[float]) -> tuple[tuple[str, float], ...]:
        return ()


AE = Reconstruction("ae", "AE", (), variational=False)
FAMILIES = (Family("AE", AE, paper=True, reference="the paper's baseline"),)
