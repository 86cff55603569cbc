"""Every scalar metric of a scored model, once (docs/method.md §6): its name (the metrics table's
column), its label in tables and on figure axes (with its unit), which end is better, the function
that computes it (by name), and the paper's Table 1 column where it has one. The tables, the
figures, the leaderboard, the claims, ``python -m armvae status`` and the docs' list of metrics
read these entries.
"""

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Metric:
    name: str  # the metrics table's column
    label: str  # a table's column header
    axis: str  # a figure's axis label, with its unit
    higher_is_better: bool
    compute: str  # the function that computes it, in armvae.evaluate: "metrics.mig"
    paper: str | None = None  # the paper's Table 1 column it is compared with

    def function(self) -> Callable[..., Any]:
        """``compute`` itself, imported only when asked for (scoring needs torch, which the
        figures and tables that read this catalogue never load)."""
        module, name = self.compute.rsplit(".", 1)
        return getattr(importlib.import_module(f"armvae.evaluate.{module}"), name)


METRICS = (
    Metric(
        "recon_mae",
        "Recon. MAE (normalised)",
        "recon. MAE (normalised)",
        higher_is_better=False,
        compute="scoring.reconstruction_errors",
        paper="recon_mae",
    ),
    Metric(
        "kl_latent",
        "Latent KL (nats)",
        "latent KL (nats)",
        higher_is_better=False,
        compute="scoring.divergences",
        paper="kl_latent",
    ),
    Metric(
        "kl_aggregate",
        "Aggregate KL (nats)",
        "aggregate KL (nats)",
        higher_is_better=False,
        compute="metrics.kl_aggregate",
    ),
    Metric(
        "decorrelation",
        "Decorrelation (DeCov)",
        "decorrelation (DeCov of the codes)",
        higher_is_better=False,
        compute="scoring.divergences",
    ),
    Metric(
        "mean_corr",
        "Mean corr. (matched)",
        "mean corr. (|r|)",
        higher_is_better=True,
        compute="metrics.mean_corr",
        paper="mean_corr",
    ),
    Metric(
        "mean_corr_active",
        "Mean corr. (active)",
        "mean corr., active (|r|)",
        higher_is_better=True,
        compute="metrics.mean_corr_active",
    ),
    Metric(
        "active_units",
        "Active units",
        "active units",
        higher_is_better=True,
        compute="metrics.active_latents",
    ),
    Metric(
        "mean_corr_max",
        "Mean corr. (best per factor)",
        "mean corr., best (|r|)",
        higher_is_better=True,
        compute="metrics.mean_corr_max",
    ),
    Metric(
        "probe_corr",
        "Mean corr. (probe)",
        "mean corr., probe (|r|)",
        higher_is_better=True,
        compute="metrics.probe_corr",
        paper="mean_corr",
    ),
    Metric(
        "probe_corr_trees",
        "Mean corr. (tree probe)",
        "mean corr., tree probe (|r|)",
        higher_is_better=True,
        compute="metrics.tree_probe",
    ),
    Metric(
        "mig",
        "MIG",
        "MIG (of the factor's entropy)",
        higher_is_better=True,
        compute="metrics.mig",
    ),
    Metric(
        "sap",
        "SAP",
        "SAP (gap of r²)",
        higher_is_better=True,
        compute="metrics.sap",
    ),
    Metric(
        "dci_disentanglement",
        "DCI disent.",
        "DCI disentanglement",
        higher_is_better=True,
        compute="metrics.dci_scores",
    ),
    Metric(
        "dci_completeness",
        "DCI complete.",
        "DCI completeness",
        higher_is_better=True,
        compute="metrics.dci_scores",
    ),
    Metric(
        "dci_informativeness",
        "DCI inform.",
        "DCI informativeness (R²)",
        higher_is_better=True,
        compute="metrics.dci_scores",
    ),
    Metric(
        "kinematic_error_recon",
        "Kinematic error, recon. (m)",
        "kinematic error, recon. (m)",
        higher_is_better=False,
        compute="metrics.kinematic_error",
    ),
    Metric(
        "kinematic_error_prior",
        "Kinematic error, prior (m)",
        "kinematic error, prior (m)",
        higher_is_better=False,
        compute="metrics.kinematic_error",
    ),
)
BY_NAME = {m.name: m for m in METRICS}


def metric(name: str) -> Metric:
    """The entry of a column: its own, or that of the metric it is a part of (``recon_mae_x``,
    one channel's reconstruction error, is ``recon_mae``'s)."""
    if name in BY_NAME:
        return BY_NAME[name]
    parents = [m for m in METRICS if name.startswith(m.name + "_")]
    if not parents:
        raise KeyError(f"{name!r} is not a metric of the catalogue: one of {list(BY_NAME)}")
    return max(parents, key=lambda m: len(m.name))


LABELS = {m.name: m.label for m in METRICS}  # every table's header of each metric
AXIS_LABELS = {m.name: m.axis for m in METRICS}  # every figure's axis of each metric
