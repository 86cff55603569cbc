"""The training curves: each loss term per epoch of the selected models' runs, train and test."""

from collections.abc import Iterable

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import MaxNLocator

from ...layout import TERMS
from .style import CURVE_LEGEND, MARKERS, WIDTHS, foot_legend, plain_log_y, styled

NAME = "training_curves"
FILE = "training_curves_{variant}"
# per trajectory, as the loss is (docs/method.md §4): sums over its T x D normalised values
TERM_LABELS = {
    "total": "total loss per trajectory",
    "recon": "recon. (sum of sq. errors)",
    "kl": "KL to the prior (nats)",
    "decov": "DeCov of the batch's codes",
}


@styled
def draw(histories: dict[str, pd.DataFrame], title: str = "") -> Figure:
    """Loss terms per epoch of several runs: train solid, test dashed; one panel per term, the
    runs' legend below the panels."""
    fig, axes = plt.subplots(
        1, len(TERMS), figsize=(WIDTHS["page"], 2.6), layout="constrained", sharex=True
    )
    palette = sns.color_palette("colorblind", len(histories))
    for i, (label, history) in enumerate(histories.items()):
        for ax, term in zip(axes, TERMS, strict=True):
            style = {
                "color": palette[i],
                "marker": MARKERS[i % len(MARKERS)],
                "markersize": 2.5,
                "linewidth": 1,
            }
            ax.plot(history["epoch"], history[f"train_{term}"], label=label, **style)
            ax.plot(history["epoch"], history[f"test_{term}"], linestyle="--", **style)
    for ax, term in zip(axes, TERMS, strict=True):
        columns = [h[f"{s}_{term}"] for h in histories.values() for s in ("train", "test")]
        loss_axis(ax, np.concatenate(columns) if columns else [])
        ax.set(xlabel="epoch", ylabel=TERM_LABELS[term])
        ax.xaxis.label.set_size(7)
        ax.yaxis.label.set_size(7)
        ax.tick_params(labelsize=6, which="both")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    handles = axes[0].get_legend_handles_labels()[0]
    handles += [
        Line2D([], [], color="0.3", label="train (solid)"),
        Line2D([], [], color="0.3", linestyle="--", label="test (dashed)"),
    ]
    foot_legend(fig, handles, title=CURVE_LEGEND)
    if title:
        fig.suptitle(title, fontsize=8)
    return fig


def loss_axis(ax: Axes, values: Iterable[float]) -> None:
    """A loss term's axis: log where every value is positive, else symmetric-log (the DeCov
    term may be 0); labelled ticks inside a decade too."""
    finite = np.asarray(values, dtype=float)
    finite = finite[np.isfinite(finite)]
    positive = finite[finite > 0]
    if positive.size and positive.size == finite.size:
        plain_log_y(ax)
    elif positive.size:
        ax.set_yscale("symlog", linthresh=positive.min())
