"""The metrics table's one schema: a row per scored model (results/metrics.json, and its scalars
as results/metrics.csv), that is per run its final model (``final``) and the snapshots it kept
(earlier ``epoch``s), and per reference encoder one. Evaluation writes the rows, ``aggregate``
gathers them, and the tables and figures read them through these names.
"""

from collections.abc import Iterable
from pathlib import Path

import pandas as pd

from ..families import HYPER_NAMES
from ..files import read_json

# Who a row is: the run, the families it belongs to, the sensitivity setting it was trained or
# scored in (armvae.study.Setting), how its training ended, and which of its weights were scored
# (the final model, or the snapshot of an earlier epoch)
IDENTITY = (
    "config",
    "variant",
    "model",
    "families",
    "beta",
    "gamma",
    "seed",
    "setting",
    "status",
    "epochs_completed",
    "diverged_epoch",
    "epoch",
    "final",
)
# The hyper-parameters of the field's families beside the paper's beta and gamma: columns only of
# a table that has a run of such a family, after the identity
FIELD_HYPER = tuple(h for h in HYPER_NAMES if h not in IDENTITY)
# A configuration: the rows that differ only in their seed, summarised together
CONFIGURATION = ("variant", "model", "families", "beta", "gamma")
# Metrics with one value per factor or latent: in metrics.json, not in the CSV
PER_LATENT = (
    "corr_matrix",
    "probe_corr_factors",
    "probe_corr_trees_factors",
    "traversal_scores",
    "active_latents",
)
FAMILY_SEPARATOR = ";"  # a run's families in one cell: "VAE;beta-VAE;Decorr VAE"
# The reference encoders' rows (armvae.evaluate.references): their family, each one's name, label
REFERENCE_FAMILY = "references"
REFERENCES = {
    "pca": "PCA",
    "pca_joints": "PCA, joint angles",
    "ica": "FastICA",
    "ica_joints": "FastICA, joint angles",
    "random": "random codes",
}


def aggregate(paths: Iterable[Path | str]) -> list[dict]:
    """The rows of every metrics.json in one list, in the order of ``paths`` (torch-free, so
    that the job that gathers them starts in a second)."""
    return [row for path in paths for row in read_json(path)]


def encode_families(families: Iterable[str]) -> str:
    return FAMILY_SEPARATOR.join(families)


def decode_families(cell: str) -> list[str]:
    return cell.split(FAMILY_SEPARATOR)


def runs_frame(rows: list[dict]) -> pd.DataFrame:
    """Every run's metrics as one frame: the identity columns first (families encoded), the
    field's hyper-parameters where it has such runs, then every metric in the order the rows
    name them."""
    frame = pd.DataFrame(rows)
    frame["families"] = frame["families"].map(encode_families)
    head = [*IDENTITY, *(c for c in FIELD_HYPER if c in frame.columns)]
    return frame[[*head, *(c for c in frame.columns if c not in head)]]


def scalars(frame: pd.DataFrame) -> pd.DataFrame:
    """The frame without its per-latent metrics."""
    return frame.drop(columns=[c for c in PER_LATENT if c in frame.columns])


def scalar_table(rows: list[dict]) -> pd.DataFrame:
    """Every row's identity and scalar metrics (metrics.csv)."""
    return scalars(runs_frame(rows))


def metric_columns(frame: pd.DataFrame) -> list[str]:
    """The scalar metrics of a frame, in its column order."""
    other = {*IDENTITY, *FIELD_HYPER, *PER_LATENT}
    return [c for c in frame.columns if c not in other]


def load_runs(path: Path | str) -> pd.DataFrame:
    """The final model of every run, and every reference encoder, with all their metrics
    (``results/metrics.json``) as one frame: what Table 1 and the figures read."""
    return runs_frame([row for row in read_json(path) if row["final"]])


def load_curves(path: Path | str) -> pd.DataFrame:
    """Every row of ``results/metrics.json`` or of a run's own metrics.json, the snapshots of
    earlier epochs included: the metrics along training."""
    return runs_frame(read_json(path))


def final_row(path: Path | str) -> dict:
    """The final model's row of one run's metrics.json."""
    (row,) = [row for row in read_json(path) if row["final"]]
    return row
