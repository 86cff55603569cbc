"""Figure 1: random trajectories of each split of a variant's dataset, a panel each, their
end-effector paths on one scale, the arm's workspace."""

from collections.abc import Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ...data.dataset import spatial_channels
from .panels import END, START, metre_axes, titled_grid, workspace
from .style import SMALLEST, WIDTHS, fitted, styled

NAME = "trajectories"
FILE = "fig1_trajectories_{variant}"
EXAMPLES_PER_ROW = 5  # so that ten examples a split read at a column's width
PATH = "0.55"  # a path's points between its start and its end
# The panel grid, in inches (panels.titled_grid). A 2D grid names its first column's y axes and
# its last row's x axes; a 3D grid its last panel's alone, whose tick labels reach into the
# margins at its right and below rather than into a neighbour
ROW_GAP, LEGEND = 0.24, 0.25  # above each row (its panels' titles); the markers' legend
# by dims: the margins left, right and below, and the gap between columns (in 2D, the tick
# labels at the ends of two neighbours' x axes keep apart)
GRID_MARGINS = {2: (0.85, 0.08, 0.55, 0.14), 3: (0.45, 0.55, 0.75, 0.08)}
ROW_LABEL_OFFSET = {2: -33, 3: -4}  # points left of a row's first panel: past its tick labels


@styled
def draw(
    splits: dict[str, np.ndarray],
    channels: Sequence[str],
    examples: int,
    seed: int,
    link_lengths: Sequence[float],
    width: float = WIDTHS["page"],
) -> Figure:
    """Figure 1: ``examples`` random trajectories of each split (rows of five each), one panel
    each, on one scale, the arm's workspace, ``width`` inches wide."""
    rng = np.random.default_rng(seed)
    spatial = spatial_channels(channels)
    dims = len(spatial)
    names = ", ".join(channels[i] for i in spatial)
    title = f"{examples} random trajectories per split: the end-effector path ({names})"
    columns = min(examples, EXAMPLES_PER_ROW)
    per_split = -(-examples // columns)  # rows of panels per split
    fig, axes = panel_grid(title, len(splits) * per_split, columns, dims, width)
    chosen = {
        split: np.sort(rng.choice(len(data), examples, replace=False))
        for split, data in splits.items()
    }
    limits = workspace(link_lengths)
    for ax in axes.flat:
        ax.set_visible(False)  # until a trajectory is drawn in it
    for s, split in enumerate(splits):
        for k, index in enumerate(chosen[split]):
            r, c = s * per_split + k // columns, k % columns
            ax = axes[r, c]
            ax.set_visible(True)
            draw_path(ax, np.asarray(splits[split][index])[:, spatial])
            if dims == 3:  # the last panel alone
                label_x = label_y = (s, k) == (len(splits) - 1, examples - 1)
            else:
                label_x, label_y = r == len(axes) - 1, c == 0
            metre_axes(ax, limits, dims, label_x, label_y)
            ax.set_title(f"#{index}", fontsize=SMALLEST, pad=2)
        for r in range(s * per_split, (s + 1) * per_split):
            row_label(axes[r, 0], split, dims)
    return fig


def panel_grid(
    title: str, rows: int, cols: int, dims: int, width: float
) -> tuple[Figure, np.ndarray]:
    """A figure ``width`` inches wide of ``title`` over a legend of the start and end markers
    over a rows x cols grid of square panels, 3D where dims is 3; and its (rows, cols) axes."""
    left, right, bottom, gap = GRID_MARGINS[dims]
    heading = fitted(title.split(": "), width, 9, ": ")
    fig, grid, top = titled_grid(
        width, heading, (rows, cols), (left, right, gap), (ROW_GAP, 0.0), bottom, LEGEND
    )
    height = fig.get_figheight()
    projection = "3d" if dims == 3 else None
    axes = np.array(
        [
            [fig.add_subplot(grid[r, c], projection=projection) for c in range(cols)]
            for r in range(rows)
        ]
    )
    handles = [
        Line2D([], [], marker="o", linestyle="", color=c, label=n)
        for n, c in (("start", START), ("end", END))
    ]
    fig.legend(
        handles=handles,
        loc="upper center",
        bbox_to_anchor=(0.5, 1 - (top - LEGEND) / height),
        ncols=2,
        fontsize=SMALLEST,
        frameon=False,
    )
    return fig, axes


def draw_path(ax: Axes, path: np.ndarray, size: float = 2.0) -> None:
    """An end-effector path (T, 2 or 3) as points: start green, end red (markers, not a scatter
    collection: as clear, and far cheaper to draw in many panels)."""
    ax.plot(*path[1:-1].T, ".", markersize=size, color=PATH, markeredgewidth=0)
    ax.plot(*path[:1].T, "o", markersize=1.6 * size, color=START, label="start")
    ax.plot(*path[-1:].T, "o", markersize=1.6 * size, color=END, label="end")


def row_label(ax: Axes, text: str, dims: int) -> None:
    """A row's label, left of its first panel (and of its tick labels, in 2D)."""
    ax.annotate(
        text,
        xy=(0, 0.5),
        xycoords="axes fraction",
        xytext=(ROW_LABEL_OFFSET[dims], 0),
        textcoords="offset points",
        ha="right",
        va="center",
        fontsize=SMALLEST,
    )
