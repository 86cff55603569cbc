"""The paper's families beside the field's: each configuration's disentanglement, in four
readings, against the latent KL it pays for it; a colour per family, the field's hollow."""

import matplotlib.pyplot as plt
import pandas as pd
import seaborn as sns
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ...families import family
from ..summary import members
from .style import AXIS_LABELS, WIDTHS, foot_legend, message, styled

NAME = "families"
FILE = "families_{variant}"
READINGS = ("mean_corr", "probe_corr", "mig", "dci_disentanglement")  # the panels' y axes


@styled
def draw(configurations: pd.DataFrame, names: list[str], title: str) -> Figure:
    """A point per configuration (its mean over seeds) of each family in ``names``, latent KL on
    a log axis against each reading (those the table has); the AE has no KL and is left out."""
    names = [n for n in names if n != "AE" and len(members(configurations, n))]
    readings = [m for m in READINGS if m in configurations.columns]
    if not names or "kl_latent" not in configurations.columns or not readings:
        return message([title, "no family with a completed configuration"])
    colours = dict(zip(names, sns.color_palette("tab10", len(names)), strict=True))
    fig, axes = plt.subplots(2, 2, figsize=(WIDTHS["page"], 5.2), layout="constrained", sharex=True)
    for ax in axes.flat[len(readings) :]:
        ax.set_visible(False)
    for ax, metric in zip(axes.flat, readings, strict=False):
        for name in names:
            rows = members(configurations, name).dropna(subset=["kl_latent", metric])
            rows = rows[rows["kl_latent"] > 0]
            field = not family(name).paper
            ax.scatter(
                rows["kl_latent"],
                rows[metric],
                s=22,
                facecolors="none" if field else colours[name],
                edgecolors=colours[name],
                marker="D" if field else "o",
                linewidths=1.1,
                zorder=3,
            )
        ax.set_xscale("log")
        ax.set_ylabel(AXIS_LABELS[metric], fontsize=7)
        ax.tick_params(labelsize=6)
    for ax in axes[-1]:
        ax.set_xlabel(AXIS_LABELS["kl_latent"], fontsize=7)
    handles = [
        Line2D(
            [],
            [],
            linestyle="",
            marker="o" if family(n).paper else "D",
            markerfacecolor=colours[n] if family(n).paper else "none",
            markeredgecolor=colours[n],
            label=n + ("" if family(n).paper else " (field)"),
        )
        for n in names
    ]
    foot_legend(fig, handles, ncols=4)
    fig.suptitle(title, fontsize=9)
    return fig
