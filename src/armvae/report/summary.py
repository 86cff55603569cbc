"""Runs summarised over seeds, and the selections that read the summary (docs/method.md §7):
a family's configurations, its best under a criterion, a configuration's first seed.

Each configuration's metrics are its completed runs' mean and standard deviation over seeds;
selections use the mean. Diverged runs never enter a selection.
"""

import pandas as pd

from ..evaluate.catalogue import metric
from ..evaluate.metrics_table import (
    CONFIGURATION,
    FIELD_HYPER,
    REFERENCE_FAMILY,
    decode_families,
    metric_columns,
)
from ..families import family

BASELINES = ("AE", "VAE")  # the families Table 1 and figure 4 show as yardsticks
# The selection criteria: metric -> which end is best (armvae.evaluate.catalogue)
CRITERIA = {
    m: "max" if metric(m).higher_is_better else "min"
    for m in ("mean_corr", "kl_latent", "recon_mae")
}


def completed(table: pd.DataFrame) -> pd.DataFrame:
    return table[table["status"] == "completed"]


def by_configuration(table: pd.DataFrame, keys: tuple[str, ...] = CONFIGURATION) -> pd.DataFrame:
    """Completed runs summarised over seeds: ``<metric>`` (mean), ``<metric>_std``, ``seeds``;
    a row per configuration, or per value of ``keys`` (a configuration in each setting), with
    the field's hyper-parameters where the table has them."""
    runs = completed(table)
    metrics = metric_columns(runs)
    keys = (*keys, *(h for h in FIELD_HYPER if h in runs.columns))
    grouped = runs.groupby(list(keys), dropna=False, sort=False)
    summary = grouped[metrics].mean()
    spread = grouped[metrics].std(ddof=1).add_suffix("_std")
    return pd.concat([summary, spread, grouped.size().rename("seeds")], axis=1).reset_index()


def family_names(table: pd.DataFrame) -> list[str]:
    """Every family of trained models in the table, in order of first appearance (the reference
    encoders' rows are not a family of the study)."""
    names = (f for cell in table["families"] for f in decode_families(cell))
    return [f for f in dict.fromkeys(names) if f != REFERENCE_FAMILY]


def paper_families(table: pd.DataFrame) -> list[str]:
    """The families of the table that are the paper's (armvae.families), without the baselines:
    Table 1's; the field's families are compared with them in the families table."""
    return [f for f in family_names(table) if f not in BASELINES and family(f).paper]


def of_the_paper(summary: pd.DataFrame) -> pd.DataFrame:
    """The configurations of the paper's families, the AE's among them: what its claims are
    judged on (the field's are set beside them in the families table, not in its findings)."""
    ours = summary["families"].map(
        lambda cell: any(f != REFERENCE_FAMILY and family(f).paper for f in decode_families(cell))
    )
    return summary[ours]


def members(summary: pd.DataFrame, family: str) -> pd.DataFrame:
    """The configurations that belong to ``family``."""
    return summary[summary["families"].map(lambda cell: family in decode_families(cell))]


def best(summary: pd.DataFrame, family: str, criterion: str) -> pd.Series | None:
    """The family's best configuration by the criterion's mean, or None if it has none completed."""
    rows = members(summary, family)
    if criterion not in rows.columns:  # no run completed: no metric at all
        return None
    rows = rows.dropna(subset=[criterion])
    if rows.empty:
        return None
    pick = rows[criterion].idxmax() if CRITERIA[criterion] == "max" else rows[criterion].idxmin()
    return rows.loc[pick]


def first_seed(runs: pd.DataFrame, config: pd.Series) -> pd.Series:
    """The final row of a configuration's first completed seed: one model's correlation matrix
    and active latents (figure 3). Seeds are not averaged: latent j of one seed has nothing to do
    with latent j of another."""
    rows = completed(runs)
    rows = rows[(rows["variant"] == config["variant"]) & (rows["model"] == config["model"])]
    return rows.sort_values("seed").iloc[0]
