"""The sensitivity study's figure: per Table 1 metric, each of the paper's configurations' ratio
run / paper in every setting, the paper at 1."""

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from .style import AXIS_LABELS, MARKERS, WIDTHS, foot_legend, styled

NAME = "sensitivity"
FILE = "sensitivity_{variant}"
RATIO_FLOOR = 0.01  # the lowest ratio drawn: a collapsed KL would squash the rest


@styled
def draw(long: pd.DataFrame, title: str = "") -> Figure:
    """The sensitivity study: per Table 1 metric (a panel), the ratio run / paper of each of the
    paper's configurations (a marker each) in every setting (the x axis, the baseline first); the
    paper is the line at 1."""
    settings = list(dict.fromkeys(long["setting"]))
    labels = list(dict.fromkeys(long["label"]))
    metrics = list(dict.fromkeys(long["metric"]))
    fig, axes = plt.subplots(
        1, len(metrics), figsize=(WIDTHS["page"], 3.2), layout="constrained", sharey=True
    )
    axes = np.atleast_1d(axes)
    for ax, metric in zip(axes, metrics, strict=True):
        ratio_points(ax, long[long["metric"] == metric], labels, settings)
        ax.axhline(1.0, color="0.3", linewidth=0.8, zorder=2)
        ax.set_yscale("log")
        ax.set_ylim(RATIO_FLOOR / 1.5, None)
        ax.set_xticks(range(len(settings)), settings, rotation=60, ha="right", fontsize=6)
        ax.set_xlim(-0.6, len(settings) - 0.4)
        ax.set_title(AXIS_LABELS[metric], fontsize=7)
        ax.tick_params(axis="y", labelsize=6)
    axes[0].set_ylabel("run / paper (log scale; 1: the paper's value)", fontsize=7)
    handles, names = axes[0].get_legend_handles_labels()
    if (long["ratio"] < RATIO_FLOOR).any():
        handles.append(
            Line2D([], [], linestyle="", marker="v", markerfacecolor="none", markeredgecolor="0.3")
        )
        names.append(f"below {RATIO_FLOOR:g} (collapsed KL), drawn at it")
    foot_legend(fig, handles, names)
    if title:
        fig.suptitle(title, fontsize=8)
    return fig


def ratio_points(ax: Axes, rows: pd.DataFrame, labels: list[str], settings: list[str]) -> None:
    """One metric's ratios: a marker per configuration (``labels``, a colour each, set a little
    apart within a setting so that equal ratios stay seen) in each setting; a ratio under
    RATIO_FLOOR drawn on the floor and marked there."""
    palette = sns.color_palette("colorblind", len(labels))
    offsets = np.linspace(-0.3, 0.3, len(labels))
    for i, label in enumerate(labels):
        mine = rows[rows["label"] == label]
        x = np.array([settings.index(s) + offsets[i] for s in mine["setting"]])
        ratio = mine["ratio"].to_numpy(dtype=float)
        ax.scatter(
            x,
            np.maximum(ratio, RATIO_FLOOR),
            color=palette[i],
            marker=MARKERS[i % len(MARKERS)],
            s=14,
            label=label,
            zorder=3,
        )
        low = ratio < RATIO_FLOOR  # a collapsed KL: drawn on the floor, marked
        ax.scatter(
            x[low],
            np.full(low.sum(), RATIO_FLOOR),
            marker="v",
            s=30,
            facecolors="none",
            edgecolors=palette[i],
            zorder=4,
        )
