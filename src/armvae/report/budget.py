"""The budget curves (docs/method.md §7): the paper's configurations' metrics against the number of
trajectories seen in training, joining every study that trained them, each from its own files, and
each metric's trend extrapolated to the paper's budget.

A point is one scored model: a run's final model or a kept snapshot, at ``epoch x n_train``
trajectories seen. The trend of a metric is fitted to the points of the largest budgets
(``FIT_POINTS``): a power law (a line in log-log) for the MAE and the KL, which fall without a
floor, and a line in log budget for the correlations and the active units, which are bounded.
The interval at the paper's budget is the fit's 95 % prediction interval (Student's t over the
residuals).
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats

from ..evaluate.metrics_table import REFERENCE_FAMILY
from ..records.archive import load_metrics, load_study
from ..study import BASELINE, training_choices
from .paper import COMPARED, paper_configurations, paper_table1
from .render import LABELS, cell, write_table

PAPER_BUDGET = 700_000 * 100  # the paper: 700,000 training trajectories, 100 epochs
CURVE_METRICS = (
    "recon_mae",
    "kl_latent",
    "mean_corr",
    "probe_corr",
    "mean_corr_active",
    "active_units",
)
POWER_LAW = ("recon_mae", "kl_latent")  # fitted in log-log; the others in log budget only
FIT_POINTS = 5  # the trend is fitted to the points of this many largest budgets
REACH = 100  # a trend extrapolates at most this factor beyond its largest budget
LEVEL = 0.95  # of the prediction interval


def points(metrics: pd.DataFrame, study: str, n_train: int) -> pd.DataFrame:
    """A study's scored models at the paper's configurations (baseline setting, completed): one
    row per model and epoch, with the trajectories seen (``epoch x n_train``) and the study's
    name."""
    rows = metrics[(metrics["status"] == "completed") & (metrics["families"] != REFERENCE_FAMILY)]
    if "setting" in rows:
        rows = rows[rows["setting"] == BASELINE]
    rows = rows[rows["model"].isin(set(paper_table1()["run_model"]))]
    out = rows[["variant", "model", "beta", "gamma", "epoch"]].copy()
    out["study"] = study
    out["seen"] = out["epoch"] * n_train
    for metric in CURVE_METRICS:
        out[metric] = rows.get(metric, np.nan)
    # several seeds of one configuration at one budget: their mean
    keys = ["study", "variant", "model", "beta", "gamma", "epoch", "seen"]
    return out.groupby(keys, dropna=False, sort=False)[list(CURVE_METRICS)].mean().reset_index()


@dataclass(frozen=True)
class Trend:
    """A metric's fitted trend and its value at the paper's budget with a prediction interval."""

    slope: float  # per decade of budget, in the fit's units (log metric for a power law)
    at_paper: float
    low: float
    high: float
    points: int


def trend(seen: np.ndarray, values: np.ndarray, power_law: bool) -> Trend | None:
    """The trend of the ``FIT_POINTS`` largest budgets' points, extrapolated to PAPER_BUDGET; None
    with fewer than three finite points (no residual to size an interval), a power law over a
    value that is not positive, or points that stop more than ``REACH`` times below the paper's
    budget (an interval so far out says nothing)."""
    keep = np.isfinite(values) & (values > 0 if power_law else np.isfinite(values))
    seen, values = seen[keep], values[keep]
    if not len(seen) or seen.max() * REACH < PAPER_BUDGET:
        return None
    largest = np.sort(np.unique(seen))[-FIT_POINTS:]
    chosen = np.isin(seen, largest)
    x, y = np.log10(seen[chosen]), values[chosen]
    if len(x) < 3 or np.ptp(x) == 0:
        return None
    y = np.log(y) if power_law else y
    slope, intercept = np.polyfit(x, y, 1)
    residual = y - (intercept + slope * x)
    s = np.sqrt(residual @ residual / (len(x) - 2))
    x0 = np.log10(PAPER_BUDGET)
    spread = s * np.sqrt(1 + 1 / len(x) + (x0 - x.mean()) ** 2 / ((x - x.mean()) ** 2).sum())
    half = stats.t.ppf(0.5 + LEVEL / 2, len(x) - 2) * spread
    centre = intercept + slope * x0
    back = np.exp if power_law else (lambda v: v)
    return Trend(
        float(slope),
        float(back(centre)),
        float(back(centre - half)),
        float(back(centre + half)),
        len(x),
    )


def verdict(paper: float, measured: float, fitted: Trend | None, first: float = np.nan) -> str:
    """Whether the budget closes the gap to the paper: "reached" where the measured values
    already span the paper's (from the smallest budget's ``first`` to the largest's
    ``measured``: a smaller budget than the paper's gets there), "closes" where the paper's value
    lies in the interval at its budget and the largest budget's measured value does not (the
    trend carries it there), "does not close" where the interval excludes the paper's value,
    "not resolved" where the interval holds both (or there is no trend)."""
    if pd.isna(paper):
        return "no paper value"
    if min(first, measured) <= paper <= max(first, measured):
        return "reached"
    if fitted is None:
        return "not resolved"
    inside = fitted.low <= paper <= fitted.high
    if not inside:
        return "does not close"
    return "not resolved" if fitted.low <= measured <= fitted.high else "closes"


def archive_points(folder: Path | str) -> pd.DataFrame:
    """The points of an archived study (docs/results/<study>), from its own files."""
    study = load_study(folder)
    return points(load_metrics(folder), study.name, study.n_train)


def trained_alike(folder: Path | str, training: dict) -> bool:
    """Whether the study archived in ``folder`` trained with the ``training`` choices
    (armvae.study.training_choices): a curve joins only studies that trained alike, or a weight
    of the reconstruction would read as a budget's effect."""
    return training_choices(load_study(folder).config) == training


def training_text(training: dict) -> str:
    """The training choices as a caption says them: ``..., reconstruction_weight 2``."""
    return ", ".join(
        f"{c} {v:g}" if isinstance(v, float | int) else f"{c} {v}" for c, v in training.items()
    )


def paper_values() -> pd.DataFrame:
    """The paper's value of each curve metric per configuration (both mean-correlation readings
    against its one mean correlation), with the configuration's label."""
    paper = paper_configurations()
    table = pd.DataFrame(index=paper.index)
    for metric in CURVE_METRICS:
        table[metric] = paper[COMPARED[metric]] if metric in COMPARED else np.nan
    table["label"] = paper["label"]
    return table


def budget_table(curve: pd.DataFrame, variant: str) -> pd.DataFrame:
    """Per configuration and metric: the value at each budget (a column per budget, the mean over
    studies that trained it at that budget), the trend's value at the paper's budget with its
    interval, the paper's value and the verdict."""
    curve = curve[curve["variant"] == variant]
    paper = paper_values()
    budgets = sorted(curve["seen"].unique())
    rows = []
    for model, group in curve.groupby("model", sort=False):
        group = group.sort_values("seen")
        for metric in CURVE_METRICS:
            if group[metric].isna().all():
                continue
            seen, values = group["seen"].to_numpy(float), group[metric].to_numpy(float)
            fitted = trend(seen, values, metric in POWER_LAW)
            at = group.groupby("seen")[metric].mean().dropna()
            first, measured = at.iloc[0], at.iloc[-1]
            published = paper.loc[model, metric]
            rows.append(
                {
                    "variant": variant,
                    "model": model,
                    "label": paper.loc[model, "label"],
                    "metric": metric,
                    **{f"{b:.3g}": at.get(b, np.nan) for b in budgets},
                    "largest": measured,
                    "fit_points": 0 if fitted is None else fitted.points,
                    "at_paper_budget": np.nan if fitted is None else fitted.at_paper,
                    "low": np.nan if fitted is None else fitted.low,
                    "high": np.nan if fitted is None else fitted.high,
                    "paper": published,
                    "verdict": verdict(published, measured, fitted, first),
                }
            )
    return pd.DataFrame(rows)


def formatted(table: pd.DataFrame) -> pd.DataFrame:
    """The table as strings: three significant digits, "–" where a value is missing."""
    budgets = [c for c in table.columns if c[0].isdigit()]

    def text(value: float) -> str:
        return cell(value, np.nan, False, False, ".3g")

    out = pd.DataFrame(
        {"Configuration": table["label"], "Metric": [LABELS[m] for m in table["metric"]]}
    )
    for budget in budgets:
        out[budget] = [text(v) for v in table[budget]]
    out[f"at {PAPER_BUDGET:.0e} (95 % interval)"] = [
        "–" if pd.isna(v) else f"{v:.3g} [{lo:.3g}, {hi:.3g}]"
        for v, lo, hi in zip(table["at_paper_budget"], table["low"], table["high"], strict=True)
    ]
    out["Paper"] = [text(v) for v in table["paper"]]
    out["Verdict"] = table["verdict"]
    return out


def write_budget_table(table: pd.DataFrame, stem: Path | str, caption: str) -> None:
    """The budget table as ``stem``.csv (every value), .md and .html (shown in the report)."""
    write_table(stem, table, formatted(table), caption)
