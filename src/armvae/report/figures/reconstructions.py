"""Test trajectories beside their reconstructions: for a selected model, a few trajectories of
each variant's test split, the end-effector path of the data and of the model's reconstruction
(decoded from the code mu) in one panel each, on the arm's workspace, in metres."""

from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from .panels import END, START, metre_axes, titled_grid, workspace
from .style import SMALLEST, WIDTHS, fitted, styled

NAME = "reconstructions"
FILE = "reconstructions_{model}"
EXAMPLES = 4  # test trajectories per variant: a row that reads at a column's width
DATA, DECODED = "0.25", "tab:blue"  # the test trajectory's path, solid; its reconstruction's
# The grid, in inches (panels.titled_grid): margins left (2D tick labels), right (3D ones), the
# gap between columns, room above a panel (its title) and below it, the legend at the foot
MARGINS, AROUND, FOOT = (0.6, 0.55, 0.3), (0.3, 0.32), 0.45


class Reconstructed(NamedTuple):
    """One variant's panels: the test trajectories' ``indices`` (K,), their end-effector paths
    ``data`` and the reconstructions' ``decoded`` (K, T, C) in metres, and each one's mean
    absolute error of the path in metres, ``errors`` (K,)."""

    indices: np.ndarray
    data: np.ndarray
    decoded: np.ndarray
    errors: np.ndarray


def reconstructed(indices: np.ndarray, data: np.ndarray, decoded: np.ndarray) -> Reconstructed:
    """The panels of end-effector paths (K, T, C) and their reconstructions: each one's error
    the mean over its time steps and axes of the absolute difference, in metres."""
    errors = np.abs(decoded - data).mean(axis=(1, 2))
    return Reconstructed(np.asarray(indices), data, decoded, errors)


@styled
def draw(
    blocks: dict[str, Reconstructed],
    link_lengths: Sequence[float],
    title: str = "",
    width: float = WIDTHS["page"],
) -> Figure:
    """A row per variant, a panel per test trajectory: its path (solid) and the reconstruction's
    (dashed), each start a circle and end a square, on equal axes spanning the workspace, so that
    the models and variants compare; the panel's title the trajectory's index and error."""
    cols = max(len(b.indices) for b in blocks.values())
    heading = fitted(title.split(", "), width, 9) if title else ""
    fig, grid, _ = titled_grid(width, heading, (len(blocks), cols), MARGINS, AROUND, FOOT)
    limits = workspace(link_lengths)
    for r, (variant, block) in enumerate(blocks.items()):
        dims = block.data.shape[-1]
        for c, index in enumerate(block.indices):
            ax = fig.add_subplot(grid[r, c], projection="3d" if dims == 3 else None)
            draw_pair(ax, block.data[c], block.decoded[c])
            last = (r, c) == (len(blocks) - 1, cols - 1)
            labelled = (last, last) if dims == 3 else (True, c == 0)
            metre_axes(ax, limits, dims, *labelled)
            ax.set_title(
                f"{variant} #{index}\nMAE {block.errors[c]:.3f} m", fontsize=SMALLEST, pad=2
            )
    fig.legend(handles=legend_handles(), loc="lower center", ncols=4, fontsize=SMALLEST)
    return fig


def draw_pair(ax: Axes, data: np.ndarray, decoded: np.ndarray) -> None:
    """A trajectory's path and its reconstruction's, the ends of each marked; a 3D panel's
    lines clipped to its axes (2D clips anyway)."""
    clip: dict[str, Any] = {"axlim_clip": True} if data.shape[-1] == 3 else {}
    for path, colour, dash in ((data, DATA, "-"), (decoded, DECODED, "--")):
        ax.plot(*path.T, color=colour, linestyle=dash, linewidth=1.0, **clip)
        for end, marker, edge in ((path[:1], "o", START), (path[-1:], "s", END)):
            ax.plot(*end.T, marker, color=colour, markeredgecolor=edge, markersize=3.5, **clip)


def legend_handles() -> list[Line2D]:
    """The foot's legend: the two paths, then the two ends' markers."""
    return [
        Line2D([], [], color=DATA, linewidth=1.0, label="test trajectory"),
        Line2D([], [], color=DECODED, linestyle="--", linewidth=1.0, label="reconstruction"),
        Line2D([], [], color="0.6", marker="o", markeredgecolor=START, ls="", label="start"),
        Line2D([], [], color="0.6", marker="s", markeredgecolor=END, ls="", label="end"),
    ]
