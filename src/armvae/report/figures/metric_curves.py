"""The metric curves: the selected models' metrics against epoch, whether a number has converged
at the study's scale."""

import matplotlib.pyplot as plt
import pandas as pd
import seaborn as sns
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator, NullFormatter

from .style import AXIS_LABELS, CURVE_LEGEND, MARKERS, WIDTHS, foot_legend, styled

NAME = "metric_curves"
FILE = "metric_curves_{variant}"
METRICS = ("recon_mae", "kl_latent", "mean_corr", "active_units")  # a panel each


@styled
def draw(curves: dict[str, pd.DataFrame], title: str = "") -> Figure:
    """Metrics against epoch for several runs, one panel per metric: whether a number has
    converged at this scale. ``curves`` maps a label to the run's rows (epoch, metrics); a label
    of a model without any completed epoch is left out by the caller."""
    fig, axes = plt.subplots(
        1, len(METRICS), figsize=(WIDTHS["page"], 2.4), layout="constrained", sharex=True
    )
    palette = sns.color_palette("colorblind", len(curves))
    epochs = sorted({int(e) for rows in curves.values() for e in rows["epoch"]})
    for i, (label, rows) in enumerate(curves.items()):
        rows = rows.sort_values("epoch")
        for ax, metric in zip(axes, METRICS, strict=True):
            ax.plot(
                rows["epoch"],
                rows[metric],
                color=palette[i],
                marker=MARKERS[i % len(MARKERS)],
                markersize=3,
                linewidth=1,
                label=label,
            )
    for ax, metric in zip(axes, METRICS, strict=True):
        ax.set_xscale("log", base=2)
        ax.set_xticks(epochs, [str(e) for e in epochs])
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set(xlabel="epoch", ylabel=AXIS_LABELS[metric])
        ax.tick_params(labelsize=6)
        ax.xaxis.label.set_size(7)
        ax.yaxis.label.set_size(7)
    axes[-1].yaxis.set_major_locator(MaxNLocator(integer=True))  # the active units, a count
    handles, names = axes[0].get_legend_handles_labels()
    foot_legend(fig, handles, names, ncols=3, title=CURVE_LEGEND)
    if title:
        fig.suptitle(title, fontsize=8)
    return fig
