"""The study as data: the grid of families (docs/method.md §5) expanded once into training runs.

A ``Run`` is one (variant, model, seed) with every value its weights depend on. The AE is always
a run; every point of every family's grid is a run of that family's objective, and a point that
several families share is one run that belongs to all of them (family membership decides what a
run is compared with, not what it trains, so it is not part of the run).
"""

import dataclasses
from dataclasses import asdict, dataclass
from typing import Any, NamedTuple

from .families import AE, FAMILIES, VAE, family, grid_points, objective
from .families.base import NEUTRAL, Objective, number_name
from .layout import RUN_FOLDER

# The training choices the paper leaves open (docs/method.md §9): part of every run (the other
# choices, under `evaluation`, only of its metrics)
TRAINING_CHOICES = ("normalisation", "reconstruction", "decov_on", "reconstruction_weight")
BASELINE = "baseline"  # the setting of the config's own choices

# The model folder names that ``Run.model`` writes: the workflow's wildcard constraint
MODEL_PATTERN = (
    rf"(?:{'|'.join(dict.fromkeys(f.objective.pattern for f in FAMILIES))})"
    rf"(?:_(?:{'|'.join(TRAINING_CHOICES)})-[a-z0-9.+-]+)?"
)


class Point(NamedTuple):
    """One configuration: an objective (by its prefix) at values of its hyper-parameters."""

    objective: str
    values: tuple[float, ...] = ()

    @property
    def name(self) -> str:
        return objective(self.objective).run_name(self.values)


AE_POINT = Point(AE.prefix)


def paper_point(beta: float | None, gamma: float | None) -> Point:
    """The AE (``None, None``) or the paper's VAE objective at (beta, gamma)."""
    if beta is None:
        return AE_POINT
    assert gamma is not None, "a VAE has a gamma"
    return Point(VAE.prefix, (float(beta), float(gamma)))


def model_name(beta: float | None, gamma: float | None) -> str:
    """Folder name of one of the paper's models: ``ae``, or ``vae_beta5_gamma0.1``."""
    return paper_point(beta, gamma).name


@dataclass(frozen=True)
class Run:
    """One training run: everything its weights depend on, and nothing else, so that changing
    another run or a later stage re-trains nothing."""

    variant: str
    objective: str  # its family's objective, by prefix (armvae.families)
    hyper: tuple[float, ...]  # the values of the objective's hyper-parameters, in its order
    seed: int
    epochs: int
    batch_size: int
    learning_rate: float
    hidden: tuple[int, ...]  # encoder hidden sizes; the decoder mirrors them
    latent_dim: int
    compile: bool
    precision: str  # "auto", "bf16" or "fp32" (armvae.train.precision.resolve_precision)
    normalisation: str  # what the model reads (armvae.data.dataset.NORMALISATIONS)
    reconstruction: str  # the reconstruction term over T*D values: "sum" or "mean"
    decov_on: str  # the code DeCov decorrelates: "z" or "mu"
    reconstruction_weight: float  # the reconstruction term's weight against the other terms
    snapshots: tuple[int, ...]  # epochs before the last whose weights are kept (to be scored)
    setting: str = BASELINE  # the sensitivity study's training setting it belongs to (Setting)

    @property
    def model(self) -> str:
        """The model's folder name: its configuration, and a sensitivity setting's name unless it
        is the baseline (``vae_beta5_gamma0_normalisation-minmax``)."""
        name = self.point.name
        return name if self.setting == BASELINE else f"{name}_{self.setting}"

    @property
    def point(self) -> Point:
        return Point(self.objective, self.hyper)

    @property
    def loss(self) -> Objective:
        return objective(self.objective)

    def hyper_columns(self) -> dict[str, float | None]:
        """Its hyper-parameters by name, the paper's beta and gamma always (None where the
        objective has none): the identity columns of its metrics rows."""
        named = {h.name: v for h, v in zip(self.loss.hyper, self.hyper, strict=True)}
        return {"beta": None, "gamma": None} | named

    @property
    def beta(self) -> float | None:
        return self.hyper_columns()["beta"]

    @property
    def gamma(self) -> float | None:
        return self.hyper_columns()["gamma"]

    @property
    def variational(self) -> bool:
        return self.loss.variational

    @property
    def key(self) -> tuple[str, str, int]:
        return self.variant, self.model, self.seed

    @property
    def folder(self) -> str:
        return RUN_FOLDER.format(variant=self.variant, model=self.model, seed=self.seed)

    def params(self) -> dict:
        """The run as the plain mapping that Snakemake stores as the job's ``params`` (and
        compares to decide a re-run) and that ``model.pt`` records; ``from_params`` inverts it."""
        return {
            "model": self.model,
            **asdict(self),
            "hyper": list(self.hyper),
            "hidden": list(self.hidden),
            "snapshots": list(self.snapshots),
        }

    @classmethod
    def from_params(cls, params: dict) -> "Run":
        """The run of a ``params`` mapping, checking that its model name agrees with it."""
        fields = {k: v for k, v in params.items() if k != "model"}
        tuples = {k: tuple(fields[k]) for k in ("hyper", "hidden", "snapshots")}
        run = cls(**{**fields, **tuples})
        if params.get("model", run.model) != run.model:
            raise ValueError(f"params name model {params['model']!r} but describe {run.model!r}")
        return run


def model_families(families: dict) -> dict[Point, tuple[str, ...]]:
    """Each configuration -> the families it belongs to, the AE first (as the family "AE")."""
    members: dict[Point, list[str]] = {AE_POINT: ["AE"]}
    for name, grid in families.items():
        loss = family(name).objective
        for values in grid_points(loss, grid):
            members.setdefault(Point(loss.prefix, values), []).append(name)
    return {point: tuple(names) for point, names in members.items()}


def swept_families(families: dict) -> list[str]:
    """The families of more than one configuration: each is drawn in a figure 4 of its own."""
    return [
        name
        for name, grid in families.items()
        if len(grid_points(family(name).objective, grid)) > 1
    ]


def expand_runs(config: dict) -> dict[Run, tuple[str, ...]]:
    """Every unique run of the config -> the families it belongs to, in a stable order
    (variant, model, seed); then, for each training setting of the sensitivity study, the same
    runs trained as it says."""
    training, model = config["training"], config["model"]
    shared: dict[str, Any] = {
        "epochs": training["epochs"],
        "batch_size": training["batch_size"],
        "learning_rate": training["learning_rate"],
        "hidden": tuple(model["hidden"]),
        "latent_dim": model["latent_dim"],
        "compile": training["compile"],
        "precision": training["precision"],
    }
    extra_models = extra_seed_models(training)
    baseline = {
        Run(
            variant,
            point.objective,
            point.values,
            seed,
            **shared,
            **choices_of(training, point),
            snapshots=snapshots_of(point, config),
        ): families
        for variant in config["variants"]
        for point, families in model_families(config["families"]).items()
        for seed in seeds_of(point, training, extra_models)
    }
    return baseline | {
        with_setting(run, s): f
        for s in settings(config)
        for run, f in baseline.items()
        if s.retrains(run)
    }


# The value of a training choice in the config of a study archived before the choice existed:
# what every run trained with until then
PREDATED = {"reconstruction_weight": 1.0}


def training_choices(config: dict) -> dict[str, Any]:
    """A study's own training choices (its baseline setting's), by which its runs of one
    configuration trained like another study's: only such studies share a budget curve. A
    choice that an archived config predates had its ``PREDATED`` value."""
    training = config["training"]
    return {c: training[c] if c in training else PREDATED[c] for c in TRAINING_CHOICES}


def choices_of(training: dict, point: Point) -> dict[str, Any]:
    """The training choices a configuration trains by (``effective_choice``)."""
    return {c: effective_choice(c, training[c], point) for c in TRAINING_CHOICES}


def effective_choice(choice: str, value: Any, point: Point) -> Any:
    """The value of a training choice that a configuration trains by: the config's where its
    objective reads the choice (``Objective.trains_by``), else the method's own (``NEUTRAL``):
    ``decov_on`` where DeCov has no weight (the AE, gamma 0, the field's families; their
    history's DeCov column, only a diagnostic there, is that of z), and the AE's
    ``reconstruction_weight``, its loss being its reconstruction alone. A change of either
    re-trains only the runs it changes."""
    if choice in NEUTRAL and not objective(point.objective).trains_by(choice, point.values):
        return NEUTRAL[choice]
    return float(value) if choice == "reconstruction_weight" else value


@dataclass(frozen=True)
class Setting:
    """One setting of the sensitivity study (``sensitivity``): a choice the paper leaves open at
    one of its alternative values, everything else as the config says; or the baseline."""

    choice: str | None = None
    value: str | float | None = None

    @property
    def name(self) -> str:
        if self.choice is None or self.value is None:
            return BASELINE
        value = self.value if isinstance(self.value, str) else number_name(self.value)
        return f"{self.choice}-{value}"

    @property
    def trains(self) -> bool:
        """Whether it needs runs of its own (a training choice), or re-scores the baseline's."""
        return self.choice in TRAINING_CHOICES

    def retrains(self, run: "Run") -> bool:
        """Whether ``run`` is trained anew in this setting: where its choice changes what the run
        trains by (``effective_choice``: not ``decov_on`` for the AE and gamma 0, whose weights
        it cannot change); such a run is re-scored under the setting's name instead."""
        if self.choice is None or self.value is None or not self.trains:
            return False
        changed = effective_choice(self.choice, self.value, run.point)
        return changed != getattr(run, self.choice)


def settings(config: dict) -> list[Setting]:
    """The baseline, then each alternative of ``sensitivity``, one choice varied at a time."""
    alternatives = config.get("sensitivity") or {}
    return [Setting()] + [Setting(c, v) for c, values in alternatives.items() for v in values]


def with_setting(run: Run, setting: Setting) -> Run:
    """The run trained as ``setting`` says (the run itself where the setting does not change
    its training: the baseline, an evaluation choice, ``Setting.retrains``)."""
    if not setting.retrains(run):
        return run
    assert setting.choice is not None  # a setting that re-trains varies a choice
    value = effective_choice(setting.choice, setting.value, run.point)
    changes: dict[str, Any] = {setting.choice: value, "setting": setting.name}
    return dataclasses.replace(run, **changes)


def snapshots_of(point: Point, config: dict) -> tuple[int, ...]:
    """The epochs whose weights a configuration's runs keep: ``training.snapshots.epochs`` for
    every model, or (``models: selected``) for those of ``figures.selected`` only."""
    snapshots = config["training"]["snapshots"]
    chosen = snapshots["models"] == "all" or point in {
        paper_point(b, g) for b, g in config["figures"]["selected"]
    }
    return tuple(sorted(snapshots["epochs"])) if chosen else ()


def extra_seed_models(training: dict) -> set[Point]:
    """The configurations that ``training.extra_seeds`` names: "ae" or a [beta, gamma] pair."""
    return {
        AE_POINT if m == "ae" else paper_point(m[0], m[1])
        for m in training["extra_seeds"]["models"]
    }


def seeds_of(point: Point, training: dict, extra_models: set[Point]) -> list[int]:
    """The seeds a configuration is trained with: ``training.seeds``, and for the configurations
    that ``training.extra_seeds`` names (``extra_models``: those Table 1 and the claims rest on) its
    seeds too."""
    extra = training["extra_seeds"]["seeds"] if point in extra_models else []
    return list(dict.fromkeys([*training["seeds"], *extra]))
