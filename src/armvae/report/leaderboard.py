"""The sweep sorted by any metric: ``python -m armvae leaderboard results/metrics.csv --by mig``.

Every final model of ``metrics.csv`` (the runs' and the reference encoders'), best first: the
lowest first for errors and divergences, the highest for every score.
"""

from pathlib import Path

import pandas as pd

from ..evaluate.metrics_table import CONFIGURATION, IDENTITY
from ..files import nearest_existing
from .table1 import TABLE_METRICS

# metrics where lower is better (the rest are scores): reconstruction and kinematic errors,
# the KL terms, the codes' correlation with each other (any per-channel variant alike)
LOWER_IS_BETTER = ("recon_mae", "kl_latent", "kl_aggregate", "decorrelation", "kinematic_error")
SHOWN = ("variant", "model", "seed", "setting", *TABLE_METRICS, "active_units")
# What a metrics table has besides its metrics: who each row is, and whether it is ranked
NEEDED = (*CONFIGURATION, "seed", "setting", "status", "final")
EXPECTED = "expected a study's metrics.csv, e.g. results/metrics.csv"


def lower_is_better(metric: str) -> bool:
    return metric.startswith(LOWER_IS_BETTER)


def read_table(path: Path | str) -> pd.DataFrame:
    """A study's metrics.csv; a folder, a file of another kind or one that is missing is refused
    naming it and what is expected."""
    path = Path(path)
    if path.is_dir():
        inside = path / "metrics.csv"
        raise ValueError(
            f"{path} is a folder: {EXPECTED if not inside.is_file() else f'expected {inside}'}"
        )
    try:
        table = pd.read_csv(path)
    except FileNotFoundError:
        raise FileNotFoundError(
            f"{path} does not exist (nearest folder that does: {nearest_existing(path)}); "
            "run the study first: `snakemake --cores 2`"
        ) from None
    except (OSError, ValueError) as err:  # unreadable, empty, not CSV, not text (a model.pt)
        raise ValueError(
            f"{path} cannot be read as a metrics table ({type(err).__name__}): {EXPECTED}"
        ) from None
    missing = [c for c in NEEDED if c not in table.columns]
    if missing:
        raise ValueError(
            f"{path} is not a metrics table (its header lacks {', '.join(missing)}): {EXPECTED}"
        )
    return table


def leaderboard(
    table: pd.DataFrame, by: str, variant: str | None = None, top: int | None = None
) -> pd.DataFrame:
    """The completed final models of ``table`` (metrics.csv), best by ``by`` first; models
    without a value of it (the AE's latent KL) last."""
    metrics = [c for c in table.columns if c not in IDENTITY]
    if by not in metrics:
        raise ValueError(f"no metric {by!r} in the table: expected one of {', '.join(metrics)}")
    rows = table[table["final"].astype(bool) & (table["status"] == "completed")]
    if variant is not None:
        if variant not in set(rows["variant"]):
            raise ValueError(
                f"no variant {variant!r}: the table has {sorted(set(rows['variant']))}"
            )
        rows = rows[rows["variant"] == variant]
    rows = rows.sort_values(by, ascending=lower_is_better(by), na_position="last", kind="stable")
    columns = [c for c in SHOWN if c in rows.columns and c != by]
    return rows[[*columns[:4], by, *columns[4:]]].head(top).reset_index(drop=True)
