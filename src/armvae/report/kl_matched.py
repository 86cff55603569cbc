"""The paper's beta-VAE points compared at matched latent KL instead of at matched beta
(docs/method.md §7).

If two studies weigh the KL term against the reconstruction term differently (a loss convention
the paper does not state), the same beta lands at different KLs, and a comparison at equal beta
compares differently regularised models. Here each of the paper's (beta, KL) points of the
beta-VAE family (gamma 0) is placed on this run's KL-versus-beta curve: the beta at which the
run's KL equals the paper's (linear in log beta between the two neighbouring betas of the grid,
extrapolated from the nearest two where the paper's KL lies outside the run's range), the ratio of
that beta to the paper's, and the run's other metrics at that beta, interpolated the same way.
Only beta is extrapolated, and by at most one segment's width (``REACH``); a metric never is: a
correlation extended past the grid leaves [0, 1].
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .paper import paper_table1
from .render import LABELS, cell, number, stamp_config, write_table
from .summary import by_configuration

REACH = 1.0  # how far beta is extrapolated past the grid's ends, in segments (log beta)
# What is compared at the matched beta: the run's metric and the paper's column it stands beside
MATCHED = {"recon_mae": "recon_mae", "mean_corr": "mean_corr", "probe_corr": "mean_corr"}


@dataclass(frozen=True)
class Position:
    """Where a KL lies on the run's curve: between grid points ``i`` and ``i + 1`` at fraction
    ``t`` of the way in log beta (outside [0, 1] where extrapolated)."""

    i: int
    t: float

    @property
    def extrapolated(self) -> bool:
        return not 0.0 <= self.t <= 1.0

    def of(self, values: np.ndarray) -> float:
        """A quantity of the grid points, interpolated at this position."""
        return float(values[self.i] + self.t * (values[self.i + 1] - values[self.i]))


def beta_curve(runs: pd.DataFrame, variant: str) -> pd.DataFrame:
    """The run's completed VAE configurations at gamma 0 (the beta-VAE family and the VAE),
    summarised over seeds and sorted by beta."""
    summary = by_configuration(runs[runs["variant"] == variant])
    curve = summary[(summary["gamma"] == 0) & summary["beta"].notna() & (summary["beta"] > 0)]
    return curve.dropna(subset=["kl_latent"]).sort_values("beta").reset_index(drop=True)


def position(kl: np.ndarray, target: float) -> Position | None:
    """Where ``target`` lies on the curve ``kl`` (one value per grid point, in beta order): the
    first segment that spans it, else the end segment nearest to it; None without two points."""
    if len(kl) < 2:
        return None
    for i in range(len(kl) - 1):
        low, high = sorted((kl[i], kl[i + 1]))
        if low <= target <= high and kl[i] != kl[i + 1]:
            return Position(i, (target - kl[i]) / (kl[i + 1] - kl[i]))
    # outside the curve's range: KL falls with beta, so a larger KL lies below the lowest beta
    i = 0 if target > kl.max() else len(kl) - 2
    step = kl[i + 1] - kl[i]
    return Position(i, (target - kl[i]) / step) if step else None


def kl_matched(runs: pd.DataFrame, variant: str) -> pd.DataFrame:
    """One row per paper beta-VAE point (gamma 0): the paper's beta and KL, the run's beta at the
    same KL and its ratio to the paper's, and each compared metric there beside the paper's."""
    curve = beta_curve(runs, variant)
    log_beta = np.log(curve["beta"].to_numpy(dtype=float))
    paper = paper_table1()
    points = paper[(paper["gamma"] == 0) & paper["kl_latent"].notna()]
    points = points.drop_duplicates("run_model").sort_values("beta")
    rows = []
    for point in points.itertuples(index=False):
        row = {"beta_paper": point.beta, "kl_latent_paper": point.kl_latent}
        where = position(curve["kl_latent"].to_numpy(dtype=float), point.kl_latent)
        if where is not None and not -REACH <= where.t <= 1 + REACH:
            where = None  # too far beyond the grid to say
        row["beta_run"] = np.nan if where is None else float(np.exp(where.of(log_beta)))
        row["beta_ratio"] = row["beta_run"] / point.beta
        row["extrapolated"] = where is not None and where.extrapolated
        inside = where if where is not None and not where.extrapolated else None
        for metric, column in MATCHED.items():
            values = curve[metric].to_numpy(dtype=float) if metric in curve else None
            row[f"{metric}_run"] = np.nan if inside is None or values is None else inside.of(values)
            row[f"{metric}_paper"] = getattr(point, column)
        rows.append(row)
    return pd.DataFrame(rows)


def formatted(table: pd.DataFrame) -> pd.DataFrame:
    """The table as strings, an extrapolated beta marked with an asterisk."""
    matched = zip(table["beta_run"], table["extrapolated"], strict=True)
    out = pd.DataFrame(
        {
            "beta, paper": [number(b, False) for b in table["beta_paper"]],
            "Latent KL, paper (nats)": [f"{k:.2f}" for k in table["kl_latent_paper"]],
            "beta at the same KL, run": [
                "–" if pd.isna(b) else f"{b:.3g}{'*' if x else ''}" for b, x in matched
            ],
            "beta ratio, run / paper": [
                cell(r, np.nan, False, False, ".3g") for r in table["beta_ratio"]
            ],
        }
    )
    for metric in MATCHED:
        for side in ("paper", "run"):
            out[f"{LABELS[metric]}, {side}"] = [
                cell(v, np.nan, False, False) for v in table[f"{metric}_{side}"]
            ]
    return out


def write_kl_matched(runs: pd.DataFrame, variant: str, stem: Path | str) -> pd.DataFrame:
    """The KL-matched comparison of one variant as ``stem``.csv, .md and .html; returns it."""
    table = kl_matched(runs, variant)
    config_name = stamp_config(table, runs)
    caption = (
        f"The paper's beta-VAE points at matched latent KL ({variant} variant, config "
        f"{config_name}): the beta at which this run's KL equals the paper's (interpolated in log "
        "beta between the grid's betas; * extrapolated by at most one interval beyond them, – "
        "further), its ratio to the paper's beta, and the run's metrics at that beta beside the "
        "paper's (interpolated only)."
    )
    write_table(stem, table, formatted(table), caption)
    return table
