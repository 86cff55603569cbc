"""What every model family is made of: a loss objective with named hyper-parameters, and the
name a run of one of its configurations is kept under.

Standard library only: the Snakefile expands the study from these in whatever environment runs
Snakemake. The penalties are written with tensor methods alone, so that torch is imported by the
training that calls them, never by this module.
"""

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, NamedTuple

if TYPE_CHECKING:  # only for annotations: see the module docstring
    from torch import Tensor


def number_name(x: float) -> str:
    """A hyper-parameter in a folder name: short (``5``, ``0.1``, ``1e-05``), and exact where the
    short form would round (``0.10000001``), so that distinct values never share a folder."""
    short = f"{x:g}"
    return short if float(short) == x else repr(float(x))


class Hyper(NamedTuple):
    """A hyper-parameter: its name (config key, metrics column, prose) and its tag in run names."""

    name: str
    tag: str


class Code(NamedTuple):
    """What an encoder gives a penalty: the means, log-variances (None for the AE) and samples."""

    mu: "Tensor"
    logvar: "Tensor | None"
    z: "Tensor"


def kl_standard_normal(mu: "Tensor", logvar: "Tensor") -> "Tensor":
    """KL(N(mu, sigma^2) || N(0, I)) per sample, summed over latent dimensions."""
    return 0.5 * (mu.square() + logvar.exp() - 1.0 - logvar).sum(dim=-1)


def covariance(codes: "Tensor") -> "Tensor":
    """The (1/N) covariance of a batch of codes (N, d)."""
    centred = codes - codes.mean(dim=0)
    return centred.T @ centred / len(codes)


def off_diagonal_square(matrix: "Tensor") -> "Tensor":
    """The sum of squares of a square matrix's off-diagonal entries."""
    return matrix.square().sum() - matrix.diagonal().square().sum()


def decov(z: "Tensor") -> "Tensor":
    """DeCov: half the squared off-diagonal Frobenius norm of the (1/N) covariance of z."""
    return 0.5 * off_diagonal_square(covariance(z))


# The training choices (docs/method.md §9) whose value is the method's own where an objective does
# not read them: what such a run trains by whatever the config says
NEUTRAL = {"decov_on": "z", "reconstruction_weight": 1.0}


@dataclass(frozen=True)
class Objective:
    """A loss beside the weighted reconstruction error: its hyper-parameters, the terms it adds
    to ``layout.TERMS`` and the weight of each term in the loss. Runs of one objective at one
    point of its hyper-parameters are one run, whichever families list that point."""

    prefix: str  # the run names: "vae" -> vae_beta5_gamma0.1
    label: str  # in titles: "VAE" -> "VAE beta 5, gamma 0.1"
    hyper: tuple[Hyper, ...]
    variational: bool = True
    extra_terms: tuple[str, ...] = field(default=())  # its own terms, after layout.TERMS
    reads_decov_on: bool = False  # whether DeCov enters its loss (with a nonzero weight)
    # whether its own terms are estimates over the batch at hand, whose value depends on the
    # batch's size (the TC's minibatch-weighted sampling): its test terms are read on batches of
    # the training's size, not on EVAL_BATCH's (M^2 x D densities at M = 4096)
    estimated_per_batch: bool = False

    def values(self, point: Mapping[str, float]) -> tuple[float, ...]:
        """A point's values in ``hyper`` order, checking that it names each exactly."""
        if set(point) != {h.name for h in self.hyper}:
            expected = [h.name for h in self.hyper]
            raise ValueError(f"{self.prefix}: expected hyper-parameters {expected}, got {point}")
        return tuple(float(point[h.name]) for h in self.hyper)

    def run_name(self, values: Sequence[float]) -> str:
        """The folder name of one configuration: ``ae``, ``vae_beta5_gamma0.1``."""
        return self.prefix + "".join(
            f"_{h.tag}{number_name(v)}" for h, v in zip(self.hyper, values, strict=True)
        )

    @property
    def pattern(self) -> str:
        """A regular expression of its run names (the workflow's wildcard constraint)."""
        return self.prefix + "".join(f"_{h.tag}[^/_]+" for h in self.hyper)

    def named(self, values: Sequence[float]) -> str:
        """The hyper-parameters in words: ``beta 5, gamma 0.1`` (empty for the AE)."""
        return ", ".join(f"{h.name} {v:g}" for h, v in zip(self.hyper, values, strict=True))

    def describe(self, values: Sequence[float]) -> str:
        """The configuration in words: ``AE``, ``VAE beta 5, gamma 0.1``."""
        named = self.named(values)
        return f"{self.label} {named}" if named else self.label

    def trains_by(self, choice: str, values: Sequence[float]) -> bool:
        """Whether a training choice of docs/method.md §9 changes this configuration's weights:
        one in ``NEUTRAL`` only where the objective reads it."""
        if choice == "decov_on":
            return self.reads_decov_on and self.decov_weight(values) != 0
        if choice == "reconstruction_weight":
            return bool(self.weights(values))
        return True

    def decov_weight(self, values: Sequence[float]) -> float:
        return dict(self.weights(values)).get("decov", 0.0)

    def weights(self, values: Sequence[float]) -> tuple[tuple[str, float], ...]:
        """(term, weight) of each term the loss adds to the weighted reconstruction, in the
        order they are summed; none for the AE."""
        raise NotImplementedError

    def penalties(self, code: Code) -> dict[str, "Tensor"]:
        """Its ``extra_terms`` of one batch's code (KL and DeCov are every objective's)."""
        return {}


@dataclass(frozen=True)
class Family:
    """A family of models as the tables name it: a named grid over one objective's
    hyper-parameters (the config's ``families``)."""

    name: str  # as the config, tables and figures name it
    objective: Objective
    paper: bool  # one of the paper's five, in Table 1 and its claims
    reference: str  # where it comes from: docs/method.md §5 (report.families.catalogue_table)


def grid_points(objective: Objective, grid: Mapping[str, Sequence[Any]]) -> list[tuple[float, ...]]:
    """Every configuration of a grid, the product of its lists in ``hyper`` order."""
    points: list[tuple[float, ...]] = [()]
    for h in objective.hyper:
        points = [(*p, float(v)) for p in points for v in grid[h.name]]
    return points
