"""What the figures of the arm's paths share (figures 1 and 5, the animated traversal, the
explorer's panels, figure 2's colours): the start and end markers' colours, the arm's workspace
on metre axes, a grid of square panels laid out by hand, and the colours of a traversal's values.
"""

from collections.abc import Sequence
from typing import TYPE_CHECKING, cast

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.gridspec import GridSpec

from .style import SMALLEST, at_size

if TYPE_CHECKING:  # the 3D panels' axes, which matplotlib makes for projection="3d"
    from mpl_toolkits.mplot3d import Axes3D

START, END = "tab:green", "tab:red"  # a path's first and last points, in every figure
ORIGIN = "0.15"  # figure 5 and the animation: the path of the code z = 0, dashed
TRAVERSAL_COLOURS = "coolwarm"  # figure 5 and the animation: the traversed value, negative blue
WORKSPACE_MARGIN = 1.05  # the workspace's axes reach this far beyond the arm's reach
TITLE_LINE = 0.17  # inches: a line of a grid's heading, at 9 points


def workspace(link_lengths: Sequence[float]) -> tuple[float, float]:
    """The range of every axis, in metres, that holds the arm's reach (l1 + l2) about its base,
    with a small margin: one scale for every trajectory, data and decoded alike."""
    reach = float(sum(link_lengths))
    return -WORKSPACE_MARGIN * reach, WORKSPACE_MARGIN * reach


def metre_axes(
    ax: Axes, limits: tuple[float, float], dims: int, label_x: bool, label_y: bool
) -> None:
    """Equal axes ``limits`` in metres (the workspace), ticked at 0 and the reach each way;
    tick labels and axis names where asked (a 3D panel labels all three of its axes or none:
    its tick labels reach into a neighbour, so that a grid labels one, where they have room)."""
    reach = limits[1] / WORKSPACE_MARGIN
    middle = "0" if dims == 2 else ""  # a 3D axis is short: its ends' labels alone keep apart
    ticks = [-reach, 0, reach], [f"\N{MINUS SIGN}{reach:g}", middle, f"{reach:g}"]
    for name in "xyz"[:dims]:
        getattr(ax, f"set_{name}lim")(limits)
        getattr(ax, f"set_{name}ticks")(*ticks)
    ax.tick_params(labelsize=SMALLEST, pad=0)
    if dims == 3:
        label_3d(cast("Axes3D", ax), label_x and label_y)
        return
    ax.set_aspect("equal")
    # tick marks rather than grid lines, which would double the frame at the reach
    ax.grid(False)
    ax.tick_params(bottom=True, left=True, length=2, labelleft=label_y, labelbottom=label_x)
    if label_y:
        ax.set_ylabel("y [m]", fontsize=SMALLEST, labelpad=1)
    if label_x:
        ax.set_xlabel("x [m]", fontsize=SMALLEST, labelpad=1)


def label_3d(ax: "Axes3D", labelled: bool) -> None:
    """A 3D panel's cube, zoomed into the margin its axes keep around it; its three axes named
    close to their tick labels where ``labelled``, else no tick labels at all."""
    ax.set_box_aspect((1, 1, 1), zoom=1.1)
    if labelled:
        ax.set(xlabel="x [m]", ylabel="y [m]", zlabel="z [m]")
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            axis.label.set_fontsize(SMALLEST)
            axis.labelpad = -4
    else:
        ax.set(xticklabels=[], yticklabels=[], zticklabels=[])


def titled_grid(
    width: float,
    heading: str,
    shape: tuple[int, int],
    margins: tuple[float, float, float],
    around: tuple[float, float],
    foot: float,
    reserve: float = 0.0,
) -> tuple[Figure, GridSpec, float]:
    """A figure ``width`` inches wide with ``heading`` at its top and ``reserve`` inches below
    it (a legend's), over a (rows, cols) grid of square cells; in inches, ``margins`` left, right
    and between columns, ``around`` each row above and below its cells, ``foot`` below the grid.
    The figure, its grid, and the inches above the grid's first row. Laid out by hand: a layout
    engine or a tight bounding box measures every tick label of every panel, seconds for tens
    of panels."""
    (rows, cols), (left, right, gap), (above, below) = shape, margins, around
    cell = (width - left - right - (cols - 1) * gap) / cols
    top = (TITLE_LINE * (heading.count("\n") + 1) + 0.1 if heading else 0.0) + reserve
    height = top + rows * (above + cell + below) + foot
    fig = at_size(plt.figure(figsize=(width, height)))
    if heading:
        fig.text(0.5, 1 - 0.08 / height, heading, ha="center", va="top", fontsize=9)
    grid = fig.add_gridspec(
        rows,
        cols,
        left=left / width,
        right=1 - right / width,
        top=1 - (top + above) / height,
        bottom=(foot + below) / height,
        wspace=gap / cell,
        hspace=(above + below) / cell,
    )
    return fig, grid, top


def value_colours(values: np.ndarray) -> tuple[mpl.colors.ListedColormap, mpl.colors.BoundaryNorm]:
    """One colour per traversed value, as a discrete colour map and the norm that picks them:
    ``TRAVERSAL_COLOURS`` without its pale middle, so that no path fades into the page (a value
    of exactly 0, whose path is the dashed one of z = 0, keeps the middle)."""
    u = (values - values.min()) / (np.ptp(values) or 1.0) - 0.5
    picked = mpl.colormaps[TRAVERSAL_COLOURS](0.5 + np.sign(u) * (0.15 + 0.7 * np.abs(u)))
    middles = (values[1:] + values[:-1]) / 2
    step = np.diff(values).min() if len(values) > 1 else 1.0
    edges = np.concatenate([[values[0] - step / 2], middles, [values[-1] + step / 2]])
    return mpl.colors.ListedColormap(picked), mpl.colors.BoundaryNorm(edges, len(values))
