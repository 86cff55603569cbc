"""The budget curves (docs/method.md §7): the paper's configurations' metrics against the number of
trajectories seen in training, joining every study that trained them, each from its own files, and
each metric's trend extrapolated to the paper's budget.

A point is one scored model of one seed: a run's final model or a kept snapshot, at
``epoch x n_train`` trajectories seen, labelled with its study. Points of different studies stay
apart (a column and a marker each), even at one budget: one epoch of 700,000 trajectories is not
twenty of 35,000. A study's seeds are one study (armvae.records.archive.join_seeds). Each
metric's trend and verdict: armvae.report.trends.
"""

from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from ..evaluate.metrics_table import REFERENCE_FAMILY
from ..records.archive import join_seeds, load_metrics, load_study
from ..study import BASELINE, training_choices
from .paper import COMPARED, paper_configurations, paper_table1
from .render import LABELS, cell, interval_text, write_table
from .trends import (
    PAPER_BUDGET,
    SCALES,
    WINDOW_TEXT,
    WINDOWS,
    budget_text,
    seed_trend,
    usable,
    verdict,
)

CURVE_METRICS = (
    "recon_mae",
    "kl_latent",
    "mean_corr",
    "probe_corr",
    "mean_corr_active",
    "active_units",
)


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
