"""The budget curves (docs/method.md §7): the paper's configurations' metrics against the number of
trajectories seen in training, joining every study that trained them, each from its own files, and
each metric's trend extrapolated to the paper's budget.

A point is one scored model of one seed: a run's final model or a kept snapshot, at
``epoch x n_train`` trajectories seen, labelled with its study. Points of different studies stay
apart (a column and a marker each), even at one budget: one epoch of 700,000 trajectories is not
twenty of 35,000. A study's seeds are one study (armvae.records.archive.join_seeds).

A trend is fitted per seed, on a scale that keeps the metric in its range (``SCALES``): log for the
MAE and the KL (a power law), Fisher z for the correlations (a line there stays inside [-1, 1]);
the active units, a count, get none. It is fitted on two windows, the largest ``FIT_POINTS``
budgets and every budget, and a verdict that differs between them says so. The interval at the
paper's budget adds the spread of the per-seed trends to the fits' prediction intervals; with one
seed it is never narrower than ``RESOLVE`` times the default study's seed spread.
"""

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats

from ..evaluate.metrics_table import REFERENCE_FAMILY
from ..records.archive import join_seeds, load_metrics, load_study
from ..study import BASELINE, training_choices
from .claims import RESOLVE
from .paper import COMPARED, paper_configurations, paper_table1
from .render import LABELS, cell, interval_text, write_table

PAPER_BUDGET = 700_000 * 100  # the paper: 700,000 training trajectories, 100 epochs
CURVE_METRICS = (
    "recon_mae",
    "kl_latent",
    "mean_corr",
    "probe_corr",
    "mean_corr_active",
    "active_units",
)
Scale = tuple[Callable[[np.ndarray], np.ndarray], Callable[[np.ndarray], np.ndarray]]
# The scale each trend is fitted on (there, and back): a metric without one gets no trend
SCALES: dict[str, Scale] = {
    "recon_mae": (np.log, np.exp),
    "kl_latent": (np.log, np.exp),
    "mean_corr": (np.arctanh, np.tanh),
    "probe_corr": (np.arctanh, np.tanh),
    "mean_corr_active": (np.arctanh, np.tanh),
}
FIT_POINTS = 5  # the "largest" window: this many largest budgets
WINDOWS = ("largest", "all")  # the two fit windows every verdict is computed on
WINDOW_TEXT = {"largest": f"{FIT_POINTS} largest budgets", "all": "every budget"}
REACH = 100  # a trend extrapolates at most this factor beyond its largest budget
LEVEL = 0.95  # of the prediction interval
SPREAD_STUDY = "default"  # the archive whose seeds give the spread where a study has one seed


def trained(metrics: pd.DataFrame, final: bool = False) -> pd.DataFrame:
    """A metrics table's completed trained models in the baseline setting (no reference
    encoder), every kept epoch or (``final``) the final models only."""
    rows = metrics[(metrics["status"] == "completed") & (metrics["families"] != REFERENCE_FAMILY)]
    if "setting" in rows:
        rows = rows[rows["setting"] == BASELINE]
    return rows[rows["final"].astype(bool)] if final else rows


def points(metrics: pd.DataFrame, study: str, n_train: int) -> pd.DataFrame:
    """A study's scored models at the paper's configurations (baseline setting, completed): one
    row per model, seed and epoch, with the trajectories seen (``epoch x n_train``) and the
    study's name."""
    rows = trained(metrics)
    rows = rows[rows["model"].isin(set(paper_table1()["run_model"]))]
    out = rows[["variant", "model", "beta", "gamma", "seed", "epoch"]].copy()
    out["study"] = study
    out["seen"] = out["epoch"] * n_train
    for metric in CURVE_METRICS:
        out[metric] = rows.get(metric, np.nan)
    return out.reset_index(drop=True)


def budget_text(value: float) -> str:
    """A budget of trajectories seen as the verdicts and the prose say it: ``7e6``, ``2.1e6``,
    ``1.12e5`` (three significant digits, no padding)."""
    mantissa, exponent = f"{value:.2e}".split("e")
    return f"{mantissa.rstrip('0').rstrip('.')}e{int(exponent)}"


def usable(values: np.ndarray, forward: Callable) -> np.ndarray:
    """Which values a scale can take: positive for the log, inside (-1, 1) for Fisher z."""
    inside = values > 0 if forward is np.log else np.abs(values) < 1
    return np.isfinite(values) & inside


def in_range(values: np.ndarray, metric: str) -> np.ndarray:
    """Which values the metric's fit scale can take."""
    return usable(values, SCALES[metric][0])


def seed_spread(metrics: pd.DataFrame, metric: str, forward: Callable = np.log) -> float:
    """The largest standard deviation over seeds of ``forward(metric)`` among the 2d
    configurations trained with several seeds (final models, baseline setting); NaN if none
    was."""
    rows = trained(metrics, final=True)
    rows = rows[rows["variant"] == "2d"]
    values = rows[metric].to_numpy(float)
    keep = usable(values, forward)
    scaled = pd.Series(forward(values[keep]), index=rows.index[keep])
    by_model = scaled.groupby(rows["model"][keep])
    spreads = by_model.std(ddof=1)[by_model.count() > 1].dropna()
    return float(spreads.max()) if len(spreads) else np.nan


def spreads_of(metrics: pd.DataFrame) -> dict[str, float]:
    """Each trended metric's seed spread on its fit scale."""
    return {m: seed_spread(metrics, m, SCALES[m][0]) for m in SCALES if m in metrics}


@dataclass(frozen=True)
class Fit:
    """One seed's trend on the fit scale: its value at the paper's budget, the half width of its
    prediction interval there, its slope per decade of budget, and its points."""

    centre: float
    half: float
    slope: float
    points: int


def fit(seen: np.ndarray, values: np.ndarray, metric: str, window: str) -> Fit | None:
    """One seed's trend over the ``window``'s points (the ``FIT_POINTS`` largest budgets, or
    every budget), extrapolated to PAPER_BUDGET; None for a metric without a scale, with fewer
    than three points in range (no residual to size an interval), or points that stop more than
    ``REACH`` times below the paper's budget (an interval so far out says nothing)."""
    if metric not in SCALES:
        return None
    keep = in_range(values, metric)
    seen, values = seen[keep], values[keep]
    if not len(seen) or seen.max() * REACH < PAPER_BUDGET:
        return None
    if window == "largest":
        chosen = np.isin(seen, np.sort(np.unique(seen))[-FIT_POINTS:])
        seen, values = seen[chosen], values[chosen]
    x, y = np.log10(seen), SCALES[metric][0](values)
    if len(x) < 3 or np.ptp(x) == 0:
        return None
    slope, intercept = np.polyfit(x, y, 1)
    residual = y - (intercept + slope * x)
    s = np.sqrt(residual @ residual / (len(x) - 2))
    x0 = np.log10(PAPER_BUDGET)
    spread = s * np.sqrt(1 + 1 / len(x) + (x0 - x.mean()) ** 2 / ((x - x.mean()) ** 2).sum())
    half = stats.t.ppf(0.5 + LEVEL / 2, len(x) - 2) * spread
    return Fit(float(intercept + slope * x0), float(half), float(slope), len(x))


@dataclass(frozen=True)
class Trend:
    """A metric's trend over seeds and its value at the paper's budget with an interval."""

    slope: float  # per decade of budget, on the fit scale, the mean over seeds
    at_paper: float
    low: float
    high: float
    points: int  # per seed
    seeds: int


def combine(fits: list[Fit], metric: str, floor: float = np.nan) -> Trend | None:
    """The seeds' trends as one: their mean at the paper's budget, with a half width whose
    square is the fits' mean squared half width plus the squared spread of the seeds' values
    (Student's t over seeds); one seed's is at least ``RESOLVE x floor``, the seed spread
    measured elsewhere."""
    if not fits:
        return None
    centres = np.array([f.centre for f in fits])
    halves = np.array([f.half for f in fits])
    centre = centres.mean()
    if len(fits) > 1:
        between = stats.t.ppf(0.5 + LEVEL / 2, len(fits) - 1) * centres.std(ddof=1)
        half = np.sqrt((halves**2).mean() + between**2)
    else:
        half = max(halves[0], RESOLVE * floor) if np.isfinite(floor) else halves[0]
    back = SCALES[metric][1]
    return Trend(
        float(np.mean([f.slope for f in fits])),
        float(back(centre)),
        float(back(centre - half)),
        float(back(centre + half)),
        int(np.mean([f.points for f in fits])),
        len(fits),
    )


def seed_trend(group: pd.DataFrame, metric: str, window: str, floor: float) -> Trend | None:
    """The trend of one configuration's points (every study, every seed): a fit per seed."""
    fits = []
    for _, seed in group.groupby("seed", sort=True):
        one = fit(seed["seen"].to_numpy(float), seed[metric].to_numpy(float), metric, window)
        if one is not None:
            fits.append(one)
    return combine(fits, metric, floor)


def direction(seen: np.ndarray, values: np.ndarray, metric: str) -> int:
    """Which way the budget moves the metric: the sign of its slope over every point on the fit
    scale where that slope is resolved (its 95 % interval excludes 0), else 0: a flat metric
    has no direction, and noise gives it none."""
    keep = in_range(values, metric) if metric in SCALES else np.isfinite(values)
    forward = SCALES[metric][0] if metric in SCALES else (lambda v: v)
    x, y = np.log10(seen[keep]), forward(values[keep])
    if len(x) < 3 or np.ptp(x) == 0:
        return 0
    result = stats.linregress(x, y)
    resolved = abs(result.slope) > stats.t.ppf(0.5 + LEVEL / 2, len(x) - 2) * result.stderr
    return int(np.sign(result.slope)) if resolved else 0


def measured_verdict(
    paper: float, seen: np.ndarray, values: np.ndarray, metric: str, spread: float
) -> str | None:
    """What the measured points alone say: "matched at B" where every value at the largest
    budget B lies within RESOLVE seed spreads of the paper's (on the fit scale); "passed at B"
    where, from budget B on, every value lies beyond the paper's in the direction the budget
    moves the metric (more budget takes it further); else None."""
    forward = SCALES[metric][0] if metric in SCALES else (lambda v: v)
    largest = seen.max()
    last = values[seen == largest]
    off = np.abs(forward(last) - forward(np.array([paper])))
    if np.isfinite(spread) and (off <= RESOLVE * spread).all():
        return f"matched at {budget_text(largest)}"
    way = direction(seen, values, metric)
    if way == 0:
        return None
    beyond = way * (values - paper) >= 0
    budgets = np.sort(np.unique(seen))
    passed = [b for b in budgets if beyond[seen >= b].all()]
    return f"passed at {budget_text(passed[0])}" if passed else None


def trend_verdict(paper: float, measured: float, fitted: Trend | None) -> str:
    """What a trend says at the paper's budget: it "closes by" it where the paper's value lies in
    the interval and the largest budget's mean does not (the trend carries it there), it "does not
    close by" it where the interval excludes the paper's value, "not resolved" where the interval
    holds both, or without a trend."""
    if fitted is None:
        return "not resolved"
    at = budget_text(PAPER_BUDGET)
    if not fitted.low <= paper <= fitted.high:
        return f"does not close by {at}"
    return "not resolved" if fitted.low <= measured <= fitted.high else f"closes by {at}"


def verdict(
    paper: float,
    seen: np.ndarray,
    values: np.ndarray,
    metric: str,
    spread: float,
    fitted: dict[str, Trend | None],
) -> str:
    """A configuration's verdict on one metric (docs/method.md §7): the measured points' where
    they decide it, else the trends', "fragile: ..." where the two fit windows disagree."""
    if pd.isna(paper):
        return "no paper value"
    measured = measured_verdict(paper, seen, values, metric, spread)
    if measured is not None:
        return measured
    mean_at_largest = float(values[seen == seen.max()].mean())
    said = {w: trend_verdict(paper, mean_at_largest, fitted[w]) for w in WINDOWS}
    if len(set(said.values())) == 1:
        return said[WINDOWS[0]]
    return "fragile: " + ", ".join(f"{said[w]} ({WINDOW_TEXT[w]})" for w in WINDOWS)


def archive_points(folders: Sequence[Path | str]) -> pd.DataFrame:
    """The points of archived studies (docs/results/<study>), each from its own files, the
    archives of one study at other seeds joined under its name."""
    return join_points(
        [
            points(load_metrics(folder), name, load_study(folder).n_train)
            for name, seeds in join_seeds(folders).items()
            for folder in seeds
        ]
    )


def join_points(parts: Sequence[pd.DataFrame]) -> pd.DataFrame:
    """Several studies' points as one curve, a run that two studies trained alike counted once
    (the same model, seed and budget with every metric the same: the same config and seed give
    the same numbers, so the second is a rerun, not a second measurement), in the first's name."""
    parts = [p for p in parts if len(p)]
    if not parts:
        return points_frame()
    curve = pd.concat(parts, ignore_index=True)
    same = ["variant", "model", "seed", "seen", *CURVE_METRICS]
    return curve[~curve[same].duplicated()].reset_index(drop=True)


def studies_of(curve: pd.DataFrame, variant: str) -> str:
    """The studies with points of ``variant`` in the joined ``curve``, in its order: what its
    table and figure name (a study of 2d alone adds nothing to 3d's)."""
    return ", ".join(dict.fromkeys(curve.loc[curve["variant"] == variant, "study"]))


def points_frame() -> pd.DataFrame:
    """No points, with the columns of some."""
    keys = ["variant", "model", "beta", "gamma", "seed", "epoch", "study", "seen"]
    return pd.DataFrame(columns=[*keys, *CURVE_METRICS])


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


def column_of(seen: float, study: str, shared: set[float]) -> str:
    """A budget's column: ``7e5``, or ``7e5 (budget)`` where several studies reach it."""
    return f"{budget_text(seen)} ({study})" if seen in shared else budget_text(seen)


def budget_table(
    curve: pd.DataFrame, variant: str, spreads: dict[str, float] | None = None
) -> pd.DataFrame:
    """Per configuration and metric: the mean over seeds at each budget of each study (a column
    per budget, one per study where several reach it), the largest budget's and its seeds, the
    trend at the paper's budget on both fit windows with their intervals, the paper's value and
    the verdict. ``spreads`` (on the fit scales, armvae.report.budget.spreads_of) size the
    intervals and the "matched" verdict of configurations trained with one seed."""
    spreads = spreads or {}
    curve = curve[curve["variant"] == variant]
    paper = paper_values()
    cells = curve.groupby(["study", "seen"]).size().reset_index()
    shared = {b for b, n in cells.groupby("seen").size().items() if n > 1}
    columns = [
        column_of(b, st, shared)
        for st, b in cells.sort_values("seen")[["study", "seen"]].itertuples(index=False)
    ]
    rows = []
    for model, group in curve.groupby("model", sort=False):
        for metric in CURVE_METRICS:
            if group[metric].isna().all():
                continue
            present = group.dropna(subset=[metric])
            means = present.groupby(["study", "seen"])[metric].mean().reset_index()
            seen, values = present["seen"].to_numpy(float), present[metric].to_numpy(float)
            largest = seen.max()
            at_largest = present[present["seen"] == largest]
            spread = spreads.get(metric, np.nan)
            if metric in SCALES and at_largest["seed"].nunique() > 1:
                scaled = SCALES[metric][0](at_largest[metric].to_numpy(float))
                spread = float(
                    pd.Series(scaled).groupby(at_largest["study"].to_numpy()).std().max()
                )
            fitted = {
                w: seed_trend(present, metric, w, spreads.get(metric, np.nan)) for w in WINDOWS
            }
            published = paper.loc[model, metric]
            row = {
                "variant": variant,
                "model": model,
                "label": paper.loc[model, "label"],
                "metric": metric,
                **dict.fromkeys(columns, np.nan),
                **{
                    column_of(b, st, shared): v
                    for st, b, v in means[["study", "seen", metric]].itertuples(index=False)
                },
                "largest_budget": largest,
                "largest": float(at_largest[metric].mean()),
                "seeds": at_largest["seed"].nunique(),  # behind the largest budget's value
            }
            for window in WINDOWS:
                trend = fitted[window]
                prefix = "" if window == "largest" else "all_"
                row |= {
                    f"{prefix}fit_points": 0 if trend is None else trend.points,
                    f"{prefix}at_paper_budget": np.nan if trend is None else trend.at_paper,
                    f"{prefix}low": np.nan if trend is None else trend.low,
                    f"{prefix}high": np.nan if trend is None else trend.high,
                }
            row |= {
                "paper": published,
                "verdict": verdict(published, seen, values, metric, spread, fitted),
            }
            rows.append(row)
    return pd.DataFrame(rows)


def formatted(table: pd.DataFrame) -> pd.DataFrame:
    """The table as strings: three significant digits, "–" where a value is missing."""
    budgets = [c for c in table.columns if c[0].isdigit()]

    def text(value: float) -> str:
        return cell(value, np.nan, False, False, ".3g")

    def interval(prefix: str) -> list[str]:
        values = zip(
            table[f"{prefix}at_paper_budget"],
            table[f"{prefix}low"],
            table[f"{prefix}high"],
            strict=True,
        )
        return [interval_text(v, lo, hi) for v, lo, hi in values]

    out = pd.DataFrame(
        {"Configuration": table["label"], "Metric": [LABELS[m] for m in table["metric"]]}
    )
    for budget in budgets:
        out[budget] = [text(v) for v in table[budget]]
    out["Seeds"] = table["seeds"].astype(int).astype(str)
    at = budget_text(PAPER_BUDGET)
    out[f"at {at}, {WINDOW_TEXT['largest']} (95 %)"] = interval("")
    out[f"at {at}, {WINDOW_TEXT['all']} (95 %)"] = interval("all_")
    out["Paper"] = [text(v) for v in table["paper"]]
    out["Verdict"] = table["verdict"]
    return out


def caption(variant: str, studies: str, training: dict) -> str:
    """The budget table's caption: the studies it joins and how they all trained."""
    return (
        f"Budget curves ({variant} variant; studies {studies}): each paper configuration's "
        "metrics at every budget (trajectories seen; mean over seeds, a column per study where "
        "several reach a budget), the trend extrapolated to the paper's "
        f"{budget_text(PAPER_BUDGET)} with its 95 % interval on two fit windows, the paper's "
        "value and the "
        f"verdict (docs/method.md section 7). Every study trained with {training_text(training)}."
    )


def write_budget_table(table: pd.DataFrame, stem: Path | str, caption: str) -> None:
    """The budget table as ``stem``.csv (every value), .md and .html (shown in the report)."""
    write_table(stem, table, formatted(table), caption)
