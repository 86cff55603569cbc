"""Figure 3: each model's |correlation| between the true factors and its latents, one matrix a
model on one colour scale, the latents in the order of the optimal matching."""

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.image import AxesImage
from matplotlib.patches import Rectangle

from ...evaluate.metrics import matched_order
from .style import SMALLEST, WIDTHS, at_size, fitted, message, styled, wrapped_label

NAME = "correlations"
FILE = "fig3_correlations_{variant}"
CORRELATION_NAMES = {"pearson": "Pearson's", "spearman": "Spearman's"}  # evaluation.correlation
Panels = dict[str, tuple[np.ndarray | list, list[int] | None]]  # label -> (matrix, active)


@styled
def draw(
    panels: Panels,
    factor_names: Sequence[str],
    title: str = "",
    correlation: str = "pearson",
    active_threshold: float | None = None,
    width: float = WIDTHS["page"],
) -> Figure:
    """Figure 3: |correlation| matrices (factors x latents), one panel per model, one colour
    scale, ``width`` inches wide (three panels abreast at a page's width, two at a column's).
    ``panels[label] = (matrix, active)``, ``active`` the indices of the latents the model uses
    (None: unknown). Each panel's latents are ordered by the optimal matching, so that the
    pairs ``mean_corr`` averages lie on the diagonal; inactive latents' columns are hatched (their
    colours stay those of the colour bar) and their labels grey: Pearson's r, blind to scale, may
    be high for a latent the model does not use. ``correlation`` and ``active_threshold`` are
    the evaluation's, named in the colour bar and the note. A line of a label wraps between its
    parts (", "; " = " between the names of families that share a panel)."""
    if not panels:
        return message([title, "no completed run: no correlation matrix to draw"], width)
    columns = min(len(panels), 3 if width >= WIDTHS["page"] else 2)
    fig, axes, titles = panel_grid(list(panels), columns, width)
    for i, (heading, (matrix, active)) in enumerate(zip(titles, panels.values(), strict=True)):
        first, lowest = i % columns == 0, i + columns >= len(panels)
        matrix = np.asarray(matrix)
        image = matrix_panel(axes.flat[i], heading, matrix, active, factor_names, first, lowest)
    for ax in axes.flat[len(panels) :]:
        ax.set_visible(False)
    bar = fig.colorbar(image, ax=axes, location="bottom", shrink=min(0.6, 2.5 / width), aspect=25)
    bar.set_label(f"|r|, {CORRELATION_NAMES[correlation]}", fontsize=SMALLEST)
    bar.ax.tick_params(labelsize=SMALLEST)
    if any(active is not None and len(active) < len(m[0]) for m, active in panels.values()):
        below = "the active threshold" if active_threshold is None else f"{active_threshold:g}"
        note = ["hatched columns, grey labels:", f"inactive latents (Var(mu) at most {below})"]
        fig.supxlabel(fitted(note, width, SMALLEST, " "), fontsize=SMALLEST)
    if title:
        fig.suptitle(title, fontsize=8)
    return at_size(fig)


def panel_grid(
    labels: list[str], columns: int, width: float
) -> tuple[Figure, np.ndarray, list[str]]:
    """The figure, its (rows, columns) axes and each panel's wrapped title: square panels as
    wide as the factors' names leave room for, as tall as the longest title needs."""
    rows = -(-len(labels) // columns)
    side = (width - 0.8) / columns  # a panel's, in inches: the factors' names take the rest
    titles = [wrapped_label(label, side) for label in labels]
    lines = max(t.count("\n") + 1 for t in titles)
    fig, axes = plt.subplots(
        rows,
        columns,
        figsize=(width, rows * (side + 0.14 * lines + 0.35) + 1.2),
        squeeze=False,
        layout="constrained",
    )
    return fig, axes, titles


def matrix_panel(
    ax: Axes,
    heading: str,
    matrix: np.ndarray,
    active: list[int] | None,
    factor_names: Sequence[str],
    first: bool,
    lowest: bool,
) -> AxesImage:
    """One model's matrix, its latents in matched order; the factors named in a row's
    ``first`` panel, the latents' axis under a column's ``lowest`` panel. Its image, whose
    colours the colour bar explains."""
    order = matched_order(matrix)
    # an image, not sns.heatmap: that draws the whole figure once per panel (9 s for five)
    image = ax.imshow(
        matrix[:, order], vmin=0, vmax=1, cmap="viridis", aspect="auto", interpolation="nearest"
    )
    ax.grid(False)
    ax.set_xticks(range(len(order)), [f"z{j + 1}" for j in order])
    ax.set_yticks(range(len(factor_names)), factor_names if first else [])
    for spine in ax.spines.values():
        spine.set_visible(False)
    ax.set_title(heading, fontsize=SMALLEST)
    if lowest:
        ax.set_xlabel("latent, in matched order", fontsize=SMALLEST)
    ax.tick_params(labelsize=SMALLEST, length=0)
    ax.tick_params(axis="x", labelrotation=90)
    if first:
        ax.set_ylabel("factor (joint j, coefficient k)", fontsize=SMALLEST)
    inactive = set() if active is None else set(range(len(order))) - set(active)
    hatch_inactive(ax, order, inactive, len(matrix))
    return image


def hatch_inactive(ax: Axes, order: np.ndarray, inactive: set[int], factors: int) -> None:
    """Hatch the columns of the latents the model does not use and grey their labels, their
    colours left as the colour bar reads them: a high |r| there is no latent the model uses."""
    for column, (tick, j) in enumerate(zip(ax.get_xticklabels(), order, strict=True)):
        tick.set_color("0.6" if j in inactive else "black")
        if j in inactive:
            ax.add_patch(
                Rectangle(
                    (column - 0.5, -0.5),
                    1,
                    factors,
                    fill=False,
                    hatch="////",
                    edgecolor="white",
                    linewidth=0,
                )
            )
