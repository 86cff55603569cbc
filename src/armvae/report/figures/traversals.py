"""Figure 5: a model's latent traversals, each latent's decoded end-effector paths at every value
overlaid in its panel, a row (or column) per variant, every panel on the arm's workspace."""

from collections.abc import Iterable, Sequence
from typing import Any

import matplotlib as mpl
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from .panels import ORIGIN, metre_axes, titled_grid, value_colours, workspace
from .style import SMALLEST, WIDTHS, fitted, styled

NAME = "traversals"
FILE = "fig5_traversals_{model}"
# variant -> (paths, scores, origin): each latent's paths (V, T, C) in metres, its traversal
# score, and the path of z = 0 (T, C)
Blocks = dict[str, tuple[dict[int, np.ndarray], dict[int, float], np.ndarray]]
# The grid, in inches, laid out by hand (a layout engine measures 3D axes for seconds): the
# margins left (2D tick labels), right (3D ones), the gap between columns, the room above a
# panel (its title) and below it (2D tick labels), and the colour bar and legend at the foot
TRAVERSAL_MARGINS, TRAVERSAL_GAP = (0.6, 0.55), 0.3
PANEL_TOP, PANEL_FOOT, TRAVERSAL_FOOT = 0.27, 0.32, 0.85


@styled
def draw(
    blocks: Blocks,
    values: Iterable[float],
    link_lengths: Sequence[float],
    title: str = "",
    width: float = WIDTHS["page"],
) -> Figure:
    """Figure 5, ``width`` inches wide: a panel per variant and latent with its decoded
    end-effector paths at every value v overlaid (coloured by v, start a circle, end a square)
    over the path of the code z = 0 (dashed), on equal axes, each the arm's workspace: one scale
    for every panel and every model, so that they compare. A row per variant at a page's width,
    a column per variant at a column's.

    ``blocks[variant] = (paths, scores, origin)`` with ``paths[latent]`` (V, T, C) in metres,
    ``scores[latent]`` that latent's traversal score and ``origin`` (T, C) the path of z = 0.
    """
    values = np.asarray(values, dtype=float)
    colours, norm = value_colours(values)
    limits = workspace(link_lengths)
    transposed = width < WIDTHS["page"]
    latents = max(len(paths) for paths, _, _ in blocks.values())
    rows, cols = (latents, len(blocks)) if transposed else (len(blocks), latents)
    heading = fitted(title.split(", "), width, 9) if title else ""
    margins = (*TRAVERSAL_MARGINS, TRAVERSAL_GAP)
    fig, grid, _ = titled_grid(
        width, heading, (rows, cols), margins, (PANEL_TOP, PANEL_FOOT), TRAVERSAL_FOOT
    )
    height = fig.get_figheight()
    places = traversal_grid(rows, cols, transposed)
    last_3d = labelled_3d(blocks, places)
    for (variant, (paths, scores, origin)), cells in zip(blocks.items(), places, strict=True):
        dims = origin.shape[-1]
        for (latent, latent_paths), (r, c) in zip(paths.items(), cells, strict=False):
            ax = fig.add_subplot(grid[r, c], projection="3d" if dims == 3 else None)
            draw_paths(ax, origin, latent_paths, values, (colours, norm))
            if dims == 3:
                label_x = label_y = (r, c) == last_3d
            else:
                label_x, label_y = True, c == 0
            metre_axes(ax, limits, dims, label_x, label_y)
            ax.set_title(
                f"{variant}, latent {latent + 1}\ns = {scores[latent]:.3f}",
                fontsize=SMALLEST,
                pad=2,
            )
    traversal_key(fig, colours, norm, values, height)
    return fig


def traversal_grid(rows: int, cols: int, transposed: bool) -> list[list[tuple[int, int]]]:
    """Where figure 5 puts each variant's latents: ``[variant][latent] = (row, col)`` of a
    rows x cols grid, a row per variant, or (``transposed``) a column per variant."""
    variants, latents = (cols, rows) if transposed else (rows, cols)
    return [[(k, b) if transposed else (b, k) for k in range(latents)] for b in range(variants)]


def labelled_3d(blocks: Blocks, places: list[list[tuple[int, int]]]) -> tuple[int, int] | None:
    """The bottom right 3D panel, (row, col): the one 3D panel whose axes are labelled (their
    tick labels would reach into a neighbour); None where no variant is 3D."""
    drawn_3d = [
        place
        for (paths, _, origin), cells in zip(blocks.values(), places, strict=True)
        if origin.shape[-1] == 3
        for place in cells[: len(paths)]
    ]
    return max(drawn_3d, default=None)


def draw_paths(
    ax: Axes,
    origin: np.ndarray,
    paths: np.ndarray,
    values: np.ndarray,
    colouring: tuple[mpl.colors.ListedColormap, mpl.colors.BoundaryNorm],
) -> None:
    """One latent's panel: the path of z = 0 (dashed), then each value's path in its colour,
    its start a circle and its end a square, edged so that they are seen on a line; a 3D
    panel's lines clipped to its axes (2D clips anyway)."""
    colours, norm = colouring
    clip: dict[str, Any] = {"axlim_clip": True} if origin.shape[-1] == 3 else {}
    ax.plot(*origin.T, color=ORIGIN, linestyle="--", linewidth=0.8, **clip)
    for value, path in zip(values, paths, strict=True):
        colour = colours(norm(value))
        ax.plot(*path.T, color=colour, linewidth=0.9, **clip)
        for end, marker in ((path[:1], "o"), (path[-1:], "s")):
            ax.plot(
                *end.T,
                marker,
                color=colour,
                markersize=3.5,
                markeredgecolor="0.2",
                markeredgewidth=0.4,
                zorder=3,
                **clip,
            )


def traversal_key(
    fig: Figure,
    colours: mpl.colors.ListedColormap,
    norm: mpl.colors.BoundaryNorm,
    values: np.ndarray,
    height: float,
) -> None:
    """Figure 5's foot: the colour bar of the values v, over the legend of the markers and the
    path of z = 0."""
    width = fig.get_figwidth()
    length = min(3.2, 0.7 * width)
    bar_ax = fig.add_axes(((1 - length / width) / 2, 0.6 / height, length / width, 0.1 / height))
    every = 1 if length / len(values) >= 0.3 else 2  # tick labels that keep apart
    bar = fig.colorbar(
        mpl.cm.ScalarMappable(norm, colours),
        cax=bar_ax,
        orientation="horizontal",
        ticks=values[::every],
        format="{x:.1f}",
    )
    bar.set_label("value v of the latent", fontsize=SMALLEST, labelpad=1)
    bar.ax.tick_params(labelsize=SMALLEST)
    handles = [
        Line2D(
            [],
            [],
            color="0.6",
            marker=m,
            linestyle="",
            markersize=3.5,
            markeredgecolor="0.2",
            markeredgewidth=0.4,
            label=name,
        )
        for m, name in (("o", "start"), ("s", "end"))
    ]
    handles.append(Line2D([], [], color=ORIGIN, linestyle="--", linewidth=0.8, label="z = 0"))
    fig.legend(handles=handles, loc="lower center", ncols=3, fontsize=SMALLEST, frameon=False)
