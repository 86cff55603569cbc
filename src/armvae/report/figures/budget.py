"""The budget curves (armvae.report.budget): the paper's configurations' metrics against the
trajectories seen in training, every study that trained them joined, each trend's value at the
paper's budget beside the paper's."""

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ..budget import CURVE_METRICS
from .style import AXIS_LABELS, MARKERS, WIDTHS, foot_legend, message, plain_log_y, styled

NAME = "budget"
FILE = "budget_{variant}"
COLUMNS = 3  # panels abreast
LOG_METRICS = ("recon_mae", "kl_latent")  # on a log axis, as their trends are fitted


@styled
def draw(curve: pd.DataFrame, table: pd.DataFrame, paper_budget: float, title: str = "") -> Figure:
    """The budget curves: per metric (a panel), each configuration's value (a colour, the mean
    over seeds) against the trajectories seen (log axis), a line and a marker per study; the
    trend's value at the paper's budget with its 95 % interval, and the paper's value as a
    dashed line in the configuration's colour.
    Only the configurations with a trend are drawn (armvae.report.budget.trend: those trained
    near enough to the paper's budget), and ``title`` is followed by the studies that have
    points of them; the table holds the others. Without a trend, a figure that says so."""
    metrics = [m for m in CURVE_METRICS if m in set(table["metric"])]
    table = table[table.groupby("model")["at_paper_budget"].transform("count") > 0]
    labels = list(dict.fromkeys(table["label"]))
    studies = list(dict.fromkeys(curve.loc[curve["model"].isin(table["model"]), "study"]))
    heading = "; ".join(filter(None, [title, f"studies {', '.join(studies)}" if studies else ""]))
    if not labels:
        why = "no configuration was trained near enough to the paper's budget for a trend"
        return message([heading, f"{why}: the budget table lists its points"])
    palette = dict(zip(labels, sns.color_palette("colorblind", len(labels)), strict=True))
    rows = -(-len(metrics) // COLUMNS)
    fig, axes = plt.subplots(
        rows,
        COLUMNS,
        figsize=(WIDTHS["page"], 2.2 * rows + 0.8),
        layout="constrained",
        sharex=True,
        squeeze=False,
    )
    label_of = dict(zip(table["model"], table["label"], strict=False))
    # the configurations' marks at the paper's budget, set a little apart so that none hides
    offsets = dict(zip(labels, np.geomspace(0.8, 1.25, len(labels)), strict=True))
    for ax, metric in zip(axes.flat, metrics, strict=False):
        for model, group in curve.groupby("model", sort=False):
            label = label_of.get(model)
            if label is None or group[metric].isna().all():
                continue
            study_lines(ax, group, metric, studies, palette[label])
            row = table[(table["model"] == model) & (table["metric"] == metric)].iloc[0]
            paper_marks(ax, row, paper_budget * offsets[label], palette[label])
        metric_axes(ax, metric, paper_budget)
    name_lowest(axes, len(metrics))
    legend(fig, labels, palette, studies)
    fig.suptitle(heading, fontsize=8)
    return fig


def study_lines(
    ax: Axes, group: pd.DataFrame, metric: str, studies: list[str], colour: tuple
) -> None:
    """One configuration's points, a line and a marker per study (its mean over seeds at each
    budget): the points of studies at one budget stay apart."""
    for study, marker in zip(studies, MARKERS, strict=False):
        mine = group[group["study"] == study].groupby("seen")[metric].mean().dropna()
        if mine.empty:
            continue
        ax.plot(mine.index, mine, color=colour, linewidth=0.8, zorder=2)
        ax.scatter(mine.index, mine, color=colour, marker=marker, s=10, zorder=3)


def paper_marks(ax: Axes, row: pd.Series, x: float, colour: tuple) -> None:
    """A configuration's budget-table ``row`` beside its curve: the trend's value at the paper's
    budget (drawn at ``x``, near it) with its 95 % interval, and the paper's value dashed; each
    where it has one."""
    if pd.notna(row["at_paper_budget"]):
        ax.errorbar(
            x,
            row["at_paper_budget"],
            color=colour,
            fmt="_",
            markersize=6,
            yerr=[
                [row["at_paper_budget"] - row["low"]],
                [row["high"] - row["at_paper_budget"]],
            ],
            elinewidth=0.8,
            capsize=1.5,
            zorder=3,
        )
    if pd.notna(row["paper"]):
        ax.axhline(row["paper"], color=colour, linestyle="--", linewidth=0.7, zorder=1)


def metric_axes(ax: Axes, metric: str, paper_budget: float) -> None:
    """A metric's panel: the paper's budget dotted, the budgets on a log axis, the metric on
    one where its trend is a power law (LOG_METRICS)."""
    ax.axvline(paper_budget, color="0.4", linewidth=0.6, linestyle=":", zorder=1)
    ax.set_xscale("log")
    if metric in LOG_METRICS:
        plain_log_y(ax)
    ax.set_ylabel(AXIS_LABELS[metric], fontsize=7)
    ax.tick_params(which="both", labelsize=6)


def name_lowest(axes: np.ndarray, drawn: int) -> None:
    """Hide the panels past the ``drawn`` ones and name the x axis under each column's lowest
    panel (the axes are shared: the others' tick labels are hidden)."""
    for ax in list(axes.flat)[drawn:]:
        ax.set_visible(False)
    for column in axes.T:
        lowest = [ax for ax in column if ax.get_visible()][-1]
        lowest.xaxis.set_tick_params(labelbottom=True)
        lowest.set_xlabel("trajectories seen in training", fontsize=7)


def legend(fig: Figure, labels: list[str], palette: dict, studies: list[str]) -> None:
    """The legend under the panels: a colour per configuration, a marker per study, and the
    paper's value, the trend at its budget and the budget itself."""
    handles = [Line2D([], [], color=palette[label], linewidth=1.2) for label in labels]
    handles += [
        Line2D([], [], color="0.3", marker=m, linestyle="") for m in MARKERS[: len(studies)]
    ]
    handles += [
        Line2D([], [], color="0.3", linestyle="--", linewidth=0.7),
        Line2D([], [], color="0.3", marker="_", linestyle="", markersize=6),
        Line2D([], [], color="0.4", linestyle=":", linewidth=0.6),
    ]
    names = [
        *labels,
        *(f"study {s}" for s in studies),
        "the paper's value",
        "trend at the paper's budget (95 % interval)",
        "the paper's budget",
    ]
    foot_legend(fig, handles, names, ncols=3)
