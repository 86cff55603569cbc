"""Figures of the study, shared by the notebooks: each function returns a matplotlib Figure.

Every figure is drawn in one style (seaborn's "paper" context on "whitegrid"), applied inside
these functions only: importing the module changes nobody's matplotlib settings.
"""

import functools
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple, ParamSpec, TypeVar, cast

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns
from cycler import cycler
from matplotlib.animation import FuncAnimation, PillowWriter
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.gridspec import GridSpec
from matplotlib.lines import Line2D
from matplotlib.patches import Rectangle
from matplotlib.ticker import LogFormatter, MaxNLocator, NullFormatter
from matplotlib.typing import LineStyleType
from mpl_toolkits.mplot3d.art3d import Line3D

from ..data.dataset import spatial_channels
from ..data.kinematics import joint_positions
from ..evaluate import catalogue
from ..evaluate.metrics import matched_order
from ..families import HYPER_NAMES
from ..files import replacing
from ..layout import TERMS
from .budget import CURVE_METRICS as BUDGET_METRICS

if TYPE_CHECKING:  # the 3D panels' axes, which matplotlib makes for projection="3d"
    from mpl_toolkits.mplot3d import Axes3D

START, END, PATH = "tab:green", "tab:red", "0.55"
MARKERS = "osD^vP*Xh<>"  # one per labelled run or configuration, in turn
# What sns.set_theme(context="paper", style="whitegrid") would set globally
STYLE = {
    **sns.axes_style("whitegrid"),
    **sns.plotting_context("paper"),
    "axes.prop_cycle": cycler(color=sns.color_palette("deep")),
    "pdf.fonttype": 42,  # TrueType in the PDFs: publishers refuse matplotlib's Type 3 fonts
    "ps.fonttype": 42,
}


P = ParamSpec("P")
R = TypeVar("R")


def styled(draw: Callable[P, R]) -> Callable[P, R]:
    """Run a figure function in the study's style, restoring the caller's settings after."""

    @functools.wraps(draw)
    def in_style(*args: P.args, **kwargs: P.kwargs) -> R:
        with plt.rc_context(STYLE):
            result = draw(*args, **kwargs)
            interactive = mpl.is_interactive()
        # a backend chosen while drawing (IPython's inline one, on the first figure) switches
        # interactive mode on, which the context would undo: later figures would not be shown
        mpl.interactive(interactive)
        return result

    return in_style


# The width of a figure that a paper prints (1, 2, 3, 5), in inches, by the config's
# figures.width: a column or a page of a two-column paper; its smallest text, in points, is
# SMALLEST at either width
WIDTHS = {"column": 3.5, "page": 7.0}
SMALLEST = 7
# of the PNGs: the report (snakemake --report) shows an image at its pixel size in a pane of a
# 900-pixel-high window's height less 24, so that a figure 7 in tall (840 pixels) is shown whole
DPI = 120
AT_SIZE = "armvae-at-size"  # the gid of a figure drawn to its size: saved uncropped


def at_size(fig: Figure) -> Figure:
    """Mark ``fig`` to be saved at its size (a paper's width; or a grid laid out by hand, which
    a crop would take seconds to measure), not cropped to what is drawn."""
    fig.set_gid(AT_SIZE)
    return fig


def fitted(parts: Sequence[str], width: float, size: float = SMALLEST, sep: str = ", ") -> str:
    """``parts`` joined by ``sep`` into as few lines as fit ``width`` inches at ``size`` points
    (the style's characters are about 0.55 of a point size wide on average), a part never
    broken and a line that breaks ending in the separator: a title that reads at a page's width
    and at a column's."""
    chars = width * 72 / (0.55 * size)
    lines: list[str] = []
    for part in parts:
        if lines and len(lines[-1]) + len(sep) + len(part) <= chars:
            lines[-1] += sep + part
        else:
            if lines:
                lines[-1] += sep.rstrip()
            lines.append(part)
    return "\n".join(lines)


@styled  # matplotlib makes some artists (ticks) only when it draws: in the style too
def save_figure(
    fig: Figure, stem: Path | str | None, formats: Sequence[str] = ("png", "pdf")
) -> list[Path]:
    """Save ``fig`` as ``stem.<format>`` for each format, each written whole then renamed;
    cropped to what is drawn, except a figure drawn to its size (at_size), saved as it is.
    Nothing is saved where ``stem`` is None (a notebook run by hand: armvae.layout.output_stem).
    The files carry no date, so that the same figure is the same bytes."""
    if stem is None:
        return []
    paths = [Path(f"{stem}.{fmt}") for fmt in formats]
    crop = None if fig.get_gid() == AT_SIZE else "tight"
    for path, fmt in zip(paths, formats, strict=True):
        undated = {"CreationDate": None} if fmt == "pdf" else None
        with replacing(path) as tmp:
            fig.savefig(tmp, format=fmt, dpi=DPI, bbox_inches=crop, metadata=undated)
    return paths


def foot_legend(
    fig: Figure,
    handles: Sequence[Artist],
    labels: Sequence[str] | None = None,
    ncols: int = 4,
    title: str = "",
) -> None:
    """The legend of a figure's runs or markers under its panels, clear of them (constrained
    layout keeps room for it), at most ``ncols`` to a row; ``labels`` default to the handles'."""
    if labels is None:
        labels = [str(h.get_label()) for h in handles]
    fig.legend(
        handles,
        labels,
        loc="outside lower center",
        ncols=min(len(labels), ncols),
        fontsize=6,
        title=title or None,
        title_fontsize=6,
        frameon=False,
    )


@styled
def footnote(fig: Figure, text: str) -> None:
    """A note in the figure's bottom-right corner (which config made it), in the smallest text
    a printed figure carries."""
    fig.text(0.995, 0.005, text, ha="right", va="bottom", fontsize=SMALLEST)


@styled
def message(lines: Iterable[str], width: float = 6.0) -> Figure:
    """A figure that only says why there is nothing to draw, ``width`` inches wide."""
    fig, ax = plt.subplots(figsize=(width, 1.5))
    ax.axis("off")
    ax.text(0.5, 0.5, "\n".join(lines), ha="center", va="center", fontsize=9, wrap=True)
    return at_size(fig)


def draw_path(ax: Axes, path: np.ndarray, size: float = 2.0) -> None:
    """An end-effector path (T, 2 or 3) as points: start green, end red (markers, not a scatter
    collection: as clear, and far cheaper to draw in many panels)."""
    ax.plot(*path[1:-1].T, ".", markersize=size, color=PATH, markeredgewidth=0)
    ax.plot(*path[:1].T, "o", markersize=1.6 * size, color=START, label="start")
    ax.plot(*path[-1:].T, "o", markersize=1.6 * size, color=END, label="end")


# Figure 1's panel grid, in inches: laid out by hand because a layout engine or a tight bounding
# box measures every tick label of every panel, seconds for tens of panels. A 2D grid names its
# first column's y axes and its last row's x axes; a 3D grid its last panel's alone, whose tick
# labels reach into the margins at its right and below rather than into a neighbour
ROW_GAP, TITLE_LINE, LEGEND = 0.24, 0.17, 0.25
# by dims: the margins left, right and below, and the gap between columns (in 2D, the tick
# labels at the ends of two neighbours' x axes keep apart)
GRID_MARGINS = {2: (0.85, 0.08, 0.55, 0.14), 3: (0.45, 0.55, 0.75, 0.08)}
ROW_LABEL_OFFSET = {2: -33, 3: -4}  # points left of a row's first panel: past its tick labels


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
    The figure, its grid, and the inches above the grid's first row."""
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


WORKSPACE_MARGIN = 1.05  # the workspace's axes reach this far beyond the arm's reach


def workspace(link_lengths: Sequence[float]) -> tuple[float, float]:
    """The range of every axis, in metres, that holds the arm's reach (l1 + l2) about its base,
    with a small margin: one scale for every trajectory, data and decoded alike."""
    reach = float(sum(link_lengths))
    return -WORKSPACE_MARGIN * reach, WORKSPACE_MARGIN * reach


def common_limits(paths: Iterable[np.ndarray]) -> tuple[float, float]:
    """One (low, high) range that holds every path on every axis, with a small margin."""
    paths = list(paths)
    lo, hi = min(p.min() for p in paths), max(p.max() for p in paths)
    margin = 0.05 * (hi - lo) or 0.05
    return lo - margin, hi + margin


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
        ax3 = cast("Axes3D", ax)
        ax3.set_box_aspect((1, 1, 1), zoom=1.1)  # into the margin the 3D axes keep around it
        if label_x and label_y:
            ax3.set(xlabel="x [m]", ylabel="y [m]", zlabel="z [m]")
            for axis in (ax3.xaxis, ax3.yaxis, ax3.zaxis):
                axis.label.set_fontsize(SMALLEST)
                axis.labelpad = -4
        else:
            ax3.set(xticklabels=[], yticklabels=[], zticklabels=[])
        return
    ax.set_aspect("equal")
    # tick marks rather than grid lines, which would double the frame at the reach
    ax.grid(False)
    ax.tick_params(bottom=True, left=True, length=2, labelleft=label_y, labelbottom=label_x)
    if label_y:
        ax.set_ylabel("y [m]", fontsize=SMALLEST, labelpad=1)
    if label_x:
        ax.set_xlabel("x [m]", fontsize=SMALLEST, labelpad=1)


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


EXAMPLES_PER_ROW = 5  # figure 1: so that ten examples a split read at a column's width


@styled
def trajectory_examples(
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


def angle_arc(
    ax: Axes, centre: Sequence[float], start: float, stop: float, radius: float, label: str
) -> None:
    """A joint angle as an arc from direction ``start`` to ``stop`` (radians) about ``centre``,
    labelled at its middle."""
    t = np.linspace(start, stop, 40)
    ax.plot(
        centre[0] + radius * np.cos(t),
        centre[1] + radius * np.sin(t),
        color="tab:orange",
        linewidth=1.2,
    )
    mid = (start + stop) / 2
    ax.annotate(
        label,
        (centre[0] + 1.35 * radius * np.cos(mid), centre[1] + 1.35 * radius * np.sin(mid)),
        ha="center",
        va="center",
        fontsize=8,
        color="tab:orange",
    )


def draw_links(
    ax: Axes, points: np.ndarray, names: list[str], offsets: list[tuple[int, int]]
) -> None:
    """The arm's links through its joints (2-D ``points``), each joint named beside it."""
    ax.plot(*points.T, color="0.2", linewidth=3, solid_capstyle="round")
    ax.scatter(points[:, 0], points[:, 1], s=45, c=["0.2", "tab:blue", END], zorder=3)
    for point, name, offset in zip(points, names, offsets, strict=True):
        ax.annotate(
            name,
            point,
            textcoords="offset points",
            xytext=offset,
            fontsize=7,
            ha="center",
            va="center",
        )


@styled
def arm_pose(
    q: Sequence[float],
    link_lengths: Sequence[float],
    channels: Sequence[str],
    title: str = "",
    width: float = WIDTHS["page"],
) -> Figure:
    """Figure 2: the arm at joint angles ``q`` = (q1, q2, q3) as the variant with ``channels``
    observes its end effector (from above, x and y, for 2d; in 3D for 3d), and in the arm's
    vertical plane, where q2 (tilt of link 1) and q3 (elbow, relative to link 1) are drawn; q1
    (pan about z) is drawn from above. ``title`` (which variant and config) goes under the
    pose's. ``width`` inches wide: the two views abreast at a page's width, one above the other
    at a column's."""
    q1, q2, q3 = q
    l1, l2 = link_lengths
    reach = l1 + l2
    points = joint_positions(q1, q2, q3, link_lengths)
    names = ["base", "elbow", "end effector"]
    abreast = width >= WIDTHS["page"]
    shape = (1, 2) if abreast else (2, 1)
    fig = plt.figure(figsize=(width, 3.3 if abreast else 5.6))
    # under a 3D view above the other, room for its axis names, which the layout misses
    fig.set_layout_engine("constrained", h_pad=0.04 if abreast else 0.1)
    observed = ", ".join(c for c in channels if c in ("x", "y", "z"))
    if "z" in channels:
        ax = fig.add_subplot(*shape, 1, projection="3d")
        ax.plot(*points.T, color="0.2", linewidth=3)
        ax.scatter(*points.T, s=45, c=["0.2", "tab:blue", END], depthshade=False, zorder=3)
        floor = points * [1, 1, 0]  # the arm's shadow on the floor, where q1 is measured
        ax.plot(*floor.T, color="0.6", linewidth=1, linestyle="--")
        t = np.linspace(0, q1, 40)
        ax.plot(0.25 * reach * np.cos(t), 0.25 * reach * np.sin(t), 0 * t, color="tab:orange")
        ax.text(
            0.32 * reach * np.cos(q1 / 2),
            0.32 * reach * np.sin(q1 / 2),
            0,
            "q1",
            color="tab:orange",
            fontsize=8,
        )
        for point, name in zip(points, names, strict=True):
            ax.text(*(point + [0, 0, 0.06]), name, fontsize=7, ha="center")
        box = [(-0.2 * reach, reach), (-0.2 * reach, reach), (-0.45 * reach, 0.8 * reach)]
        ax.set(
            xlim=box[0], ylim=box[1], zlim=box[2], xlabel="x [m]", ylabel="y [m]", zlabel="z [m]"
        )
        ax.set_box_aspect([hi - lo for lo, hi in box])
        ax.tick_params(labelsize=SMALLEST)
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            axis.set_major_locator(MaxNLocator(4))
    else:
        ax = fig.add_subplot(*shape, 1)
        draw_links(ax, points[:, :2], names, [(0, -10), (0, 10), (0, 10)])
        ax.axhline(0, color="0.6", linewidth=0.8, linestyle=":")
        angle_arc(ax, (0, 0), 0.0, q1, 0.25 * reach, "q1")
        ax.set(
            xlim=(-0.2 * reach, 1.05 * reach),
            ylim=(-0.2 * reach, 1.05 * reach),
            aspect="equal",
            xlabel="x [m]",
            ylabel="y [m]",
        )
    view = "in 3D" if "z" in channels else "from above"
    ax.set_title(f"{view}: the end effector's {observed} are observed", fontsize=8)

    # the arm's vertical plane: signed distance from the z axis along the pan direction
    rho = np.array([0.0, l1 * np.cos(q2), l1 * np.cos(q2) + l2 * np.cos(q2 + q3)])
    plane = np.column_stack([rho, points[:, 2]])
    ax = fig.add_subplot(*shape, 2)
    ax.plot(
        *np.array([plane[1], plane[1] + 0.6 * l2 * np.array([np.cos(q2), np.sin(q2)])]).T,
        color="0.6",
        linewidth=0.8,
        linestyle=":",
    )  # link 1 prolonged: q3's zero
    ax.axhline(0, color="0.6", linewidth=0.8, linestyle=":")
    draw_links(ax, plane, names, [(0, -10), (0, 10), (0, -10)])
    angle_arc(ax, plane[0], 0.0, q2, 0.25 * l1, "q2")
    angle_arc(ax, plane[1], q2, q2 + q3, 0.3 * l2, "q3")
    ax.set(
        xlim=(-0.2 * reach, 1.05 * reach),
        ylim=(-0.45 * reach, 0.8 * reach),
        aspect="equal",
        xlabel="distance from the z axis [m]",
        ylabel="z [m]",
    )
    ax.set_title("the arm's vertical plane: tilt q2, elbow q3", fontsize=8)
    pose = fitted(
        [f"3-DoF arm at q = ({q1:.2f}, {q2:.2f}, {q3:.2f}) rad", f"l1 = {l1} m", f"l2 = {l2} m"],
        width,
        9,
    )
    fig.suptitle(f"{pose}\n{title}" if title else pose, fontsize=9)
    return at_size(fig)


@styled
def correlation_matrices(
    panels: dict[str, tuple[np.ndarray | list, list[int] | None]],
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
    rows = -(-len(panels) // columns)
    side = (width - 0.8) / columns  # a panel's, in inches: the factors' names take the rest
    titles = [wrapped_label(label, side) for label in panels]
    lines = max(t.count("\n") + 1 for t in titles)
    fig, axes = plt.subplots(
        rows,
        columns,
        figsize=(width, rows * (side + 0.14 * lines + 0.35) + 1.2),
        squeeze=False,
        layout="constrained",
    )
    for i, (heading, (matrix, active)) in enumerate(zip(titles, panels.values(), strict=True)):
        ax = axes.flat[i]
        matrix = np.asarray(matrix)
        order = matched_order(matrix)
        # an image, not sns.heatmap: that draws the whole figure once per panel (9 s for five)
        image = ax.imshow(
            matrix[:, order], vmin=0, vmax=1, cmap="viridis", aspect="auto", interpolation="nearest"
        )
        ax.grid(False)
        ax.set_xticks(range(len(order)), [f"z{j + 1}" for j in order])
        ax.set_yticks(range(len(factor_names)), factor_names if i % columns == 0 else [])
        for spine in ax.spines.values():
            spine.set_visible(False)
        ax.set_title(heading, fontsize=SMALLEST)
        if i + columns >= len(panels):  # the lowest panel of its column
            ax.set_xlabel("latent, in matched order", fontsize=SMALLEST)
        ax.tick_params(labelsize=SMALLEST, length=0)
        ax.tick_params(axis="x", labelrotation=90)
        if i % columns == 0:
            ax.set_ylabel("factor (joint j, coefficient k)", fontsize=SMALLEST)
        inactive = set() if active is None else set(range(len(order))) - set(active)
        for column, (tick, j) in enumerate(zip(ax.get_xticklabels(), order, strict=True)):
            tick.set_color("0.6" if j in inactive else "black")
            if j in inactive:
                ax.add_patch(
                    Rectangle(
                        (column - 0.5, -0.5),
                        1,
                        len(matrix),
                        fill=False,
                        hatch="////",
                        edgecolor="white",
                        linewidth=0,
                    )
                )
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


def wrapped_label(label: str, width: float) -> str:
    """A panel's label, each line wrapped between its parts to ``width`` inches: between the
    names of the families that share the panel (" = "), else at its commas."""
    lines = label.splitlines()
    return "\n".join(
        fitted(line.split(sep), width, SMALLEST, sep)
        for line in lines
        for sep in [" = " if " = " in line else ", "]
    )


def _hyper_axis(ax: Axes, axis: str, values: Iterable[float]) -> None:
    """Log scale for a hyper-parameter; symmetric-log when it includes 0 (e.g. gamma = 0)."""
    values = np.asarray(values, dtype=float)
    positive = values[values > 0]
    setter = ax.set_xscale if axis == "x" else ax.set_yscale
    if (values == 0).any() and positive.size:
        setter("symlog", linthresh=positive.min())
        (ax.set_xlim if axis == "x" else ax.set_ylim)(-0.5 * positive.min(), 2 * positive.max())
    elif positive.size:
        setter("log")
    (ax.xaxis if axis == "x" else ax.yaxis).set_minor_formatter(NullFormatter())


SWEEP_PAIRS = (("recon_mae", "mean_corr"), ("recon_mae", "kl_latent"), ("mean_corr", "kl_latent"))
HYPER_TARGETS = ("kl_latent", "recon_mae", "decorrelation")
# Every metric's axis label, with its unit (armvae.evaluate.catalogue), and each family's
# hyper-parameters (armvae.families), in every figure
AXIS_LABELS = {**catalogue.AXIS_LABELS, **{h: h for h in HYPER_NAMES}}
# figure 4's baselines: colour and line style
REFERENCE_STYLES: dict[str, tuple[str, LineStyleType]] = {
    "AE": ("0.2", ":"),
    "VAE": ("0.2", "--"),  # grey as the AE's: in figure 4 colour is a hyper-parameter's
}
# figure 4: colour by a hyper-parameter (the paper's gamma, else the flare of beta)
HUE_PALETTES = {"gamma": "viridis"}
HUE_PALETTE = "flare"
MARKERS = "osD^vPX*"  # figure 4: the first hyper-parameter's marker where two vary


def sweep_panels(h: str | None) -> list[tuple[str, str]]:
    """(x, y) of each panel of a row: the metric pairs, or the hyper-parameter ``h`` against
    each target."""
    return list(SWEEP_PAIRS) if h is None else [(h, y) for y in HYPER_TARGETS]


def sweep_style(
    data: pd.DataFrame, hue: str | None, varying: list[str]
) -> tuple[pd.DataFrame, dict]:
    """The configurations with the columns their points are styled by, and scatterplot's style
    arguments: a categorical colour per value of ``hue`` (log-spaced values), and where two
    hyper-parameters vary the first one's marker (the paper's beta), which tells the points of
    one ``hue`` apart."""
    style: dict = {}
    if hue:
        order = [f"{v:g}" for v in sorted(data[hue].unique())]
        data = data.assign(**{hue + " ": data[hue].map("{:g}".format)})
        palette = HUE_PALETTES.get(hue, HUE_PALETTE)
        style = {"hue": hue + " ", "hue_order": order, "palette": palette}
    if len(varying) == 2:
        values = sorted(data[varying[0]].unique())
        data = data.assign(marker=data[varying[0]].map(values.index))
        style |= {"style": "marker", "markers": dict(enumerate(MARKERS))}
    return data, style


def sweep_limits(
    families: Iterable[pd.DataFrame], baselines: dict[str, pd.Series]
) -> dict[str, tuple[float, float]]:
    """Each metric's axis range over every family's configurations and the baselines' lines,
    with a tenth of it to spare each side: one range per metric in every family's figure 4, so
    that the figures compare."""
    families = list(families)
    limits = {}
    for metric in {*HYPER_TARGETS, *(m for pair in SWEEP_PAIRS for m in pair)}:
        values = [f[metric] for f in families if metric in f]
        if metric != "decorrelation":  # no baseline line: the AE's codes are free
            values.append(pd.Series([row.get(metric) for row in baselines.values()], dtype=float))
        finite = pd.concat(values).dropna() if values else pd.Series(dtype=float)
        if finite.empty:
            continue
        low, high = float(finite.min()), float(finite.max())
        spare = 0.1 * (high - low) or 0.05 * (abs(high) or 1.0)
        limits[metric] = (low - spare, high + spare)
    return limits


def sweep_panel(
    ax: Axes,
    data: pd.DataFrame,
    x: str,
    y: str,
    hue: str | None,
    varying: list[str],
    baselines: dict[str, pd.Series],
    limits: dict[str, tuple[float, float]],
) -> None:
    """One panel of figure 4: a point per configuration, above the baselines' lines (which would
    hide the points on them); a metric's axis over ``limits``, where given."""
    data, style = sweep_style(data, hue, varying)
    sns.scatterplot(data=data, x=x, y=y, ax=ax, s=22, legend=False, zorder=3, **style)
    for name, row in baselines.items():
        tint, dash = REFERENCE_STYLES[name]
        if y != "decorrelation" and pd.notna(row.get(y)):  # the AE's codes are free
            ax.axhline(row[y], color=tint, linestyle=dash, linewidth=0.9)
        if x not in HYPER_NAMES and pd.notna(row.get(x)):
            ax.axvline(row[x], color=tint, linestyle=dash, linewidth=0.9)
    ax.margins(0.1)
    if x in HYPER_NAMES:
        _hyper_axis(ax, "x", data[x])
    else:  # a metric: few enough ticks that a narrow range's labels keep apart
        ax.xaxis.set_major_locator(MaxNLocator(4))
        if x in limits:
            ax.set_xlim(limits[x])
    if y in limits:
        ax.set_ylim(limits[y])
    ax.set_xlabel(AXIS_LABELS[x], fontsize=7)
    ax.set_ylabel(AXIS_LABELS[y], fontsize=7)
    ax.tick_params(labelsize=6)


def sweep_legend(
    fig: Figure,
    data: pd.DataFrame,
    hue: str | None,
    varying: list[str],
    baselines: dict[str, pd.Series],
) -> None:
    """The figure's legend, under its panels: the colour of each value of ``hue``, the first
    hyper-parameter's markers (in grey: colour is ``hue``'s alone), the baselines' lines."""
    handles = []
    if hue:
        values = sorted(data[hue].unique())
        palette = sns.color_palette(HUE_PALETTES.get(hue, HUE_PALETTE), len(values))
        handles += [
            Line2D([], [], linestyle="", marker="o", color=c, label=f"{hue} {v:g}")
            for v, c in zip(values, palette, strict=True)
        ]
    if len(varying) == 2:
        first = varying[0]
        handles += [
            Line2D([], [], linestyle="", marker=m, color="0.4", label=f"{first} {v:g}")
            for v, m in zip(sorted(data[first].unique()), MARKERS, strict=False)
        ]
    handles += [
        Line2D([], [], color=REFERENCE_STYLES[n][0], linestyle=REFERENCE_STYLES[n][1], label=n)
        for n in baselines
    ]
    foot_legend(fig, handles, ncols=7)


@styled
def sweep_scatter(
    family: str,
    data: pd.DataFrame,
    title: str = "",
    baselines: dict[str, pd.Series] | None = None,
    limits: dict[str, tuple[float, float]] | None = None,
) -> Figure:
    """Figure 4 of one family (``data``, its configurations): a row of its metrics against each
    other (MAE vs mean corr, MAE vs KL, mean corr vs KL), then a row per hyper-parameter it varies
    (log axis) against KL, MAE and decorrelation; three panels abreast, at a page's width and at
    most as tall. Colour is one hyper-parameter in every panel (gamma where the family varies it,
    else beta), and beta's marker where both vary; ``baselines`` (name -> a configuration's row:
    AE, VAE) are lines where they have a value; ``limits`` (sweep_limits) spans the metrics' axes
    alike in every family's figure."""
    heading = f"{family}: {title}" if title else family
    if len(data) < 2:
        return message([heading, "fewer than two completed configurations: no sweep to draw"])
    baselines = baselines or {}
    varying = [h for h in HYPER_NAMES if h in data and data[h].nunique() > 1]
    hue = varying[-1] if varying else None
    rows = [None, *varying]
    fig, axes = plt.subplots(
        len(rows),
        len(SWEEP_PAIRS),
        figsize=(7.0, 1.95 * len(rows) + 0.9),
        squeeze=False,
        layout="constrained",
    )
    for ax_row, h in zip(axes, rows, strict=True):
        for ax, (x, y) in zip(ax_row, sweep_panels(h), strict=True):
            sweep_panel(ax, data, x, y, hue, varying, baselines, limits or {})
    sweep_legend(fig, data, hue, varying, baselines)
    fig.suptitle(heading, fontsize=9)
    return fig


CORRELATION_NAMES = {"pearson": "Pearson's", "spearman": "Spearman's"}  # evaluation.correlation
TRAVERSAL_COLOURS = "coolwarm"  # figure 5: the traversed latent's value, negative blue
ORIGIN = "0.15"  # figure 5: the path of the code z = 0, dashed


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


def traversal_grid(rows: int, cols: int, transposed: bool) -> list[list[tuple[int, int]]]:
    """Where figure 5 puts each variant's latents: ``[variant][latent] = (row, col)`` of a
    rows x cols grid, a row per variant, or (``transposed``) a column per variant."""
    variants, latents = (cols, rows) if transposed else (rows, cols)
    return [[(k, b) if transposed else (b, k) for k in range(latents)] for b in range(variants)]


# Figure 5's grid, in inches, laid out by hand (a layout engine measures 3D axes for seconds):
# the margins left (2D tick labels), right (3D ones), the gap between columns, the room above a
# panel (its title) and below it (2D tick labels), and the colour bar and legend at the foot
TRAVERSAL_MARGINS, TRAVERSAL_GAP = (0.6, 0.55), 0.3
PANEL_TOP, PANEL_FOOT, TRAVERSAL_FOOT = 0.27, 0.32, 0.85


@styled
def traversals(
    blocks: dict[str, tuple[dict[int, np.ndarray], dict[int, float], np.ndarray]],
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
    drawn_3d = [
        place
        for (paths, _, origin), cells in zip(blocks.values(), places, strict=True)
        if origin.shape[-1] == 3
        for place in cells[: len(paths)]
    ]
    last_3d = max(drawn_3d, default=None)  # the bottom right 3D panel: the one labelled
    for (variant, (paths, scores, origin)), cells in zip(blocks.items(), places, strict=True):
        dims = origin.shape[-1]
        clip: dict[str, Any] = {"axlim_clip": True} if dims == 3 else {}  # 2D clips anyway
        for (latent, latent_paths), (r, c) in zip(paths.items(), cells, strict=False):
            ax = fig.add_subplot(grid[r, c], projection="3d" if dims == 3 else None)
            ax.plot(*origin.T, color=ORIGIN, linestyle="--", linewidth=0.8, **clip)
            for value, path in zip(values, latent_paths, strict=True):
                colour = colours(norm(value))
                ax.plot(*path.T, color=colour, linewidth=0.9, **clip)
                for end, marker in ((path[:1], "o"), (path[-1:], "s")):  # edged: seen on a line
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


# The animated traversal (a GIF per selected model): the arm at ARM_POSES time steps of each
# decoded trajectory, light to dark from start to end; small enough to keep (700 x 340 px)
ARM_POSES, ARM_SHADES = 6, (0.78, 0.1)
ANIMATION_SIZE, ANIMATION_DPI, ANIMATION_FPS = (7.0, 3.4), 100, 4


class ArmTraversal(NamedTuple):
    """One variant's panel of the animated traversal: the swept ``latent``; at each of its V
    values the decoded end-effector path (V, T, C) in metres and the arm posed by the decoded
    joint angles at ARM_POSES time steps (V, ARM_POSES, 3 joints, C); the path of z = 0 (T, C)."""

    latent: int
    paths: np.ndarray
    arms: np.ndarray
    origin: np.ndarray


def arm_traversal(
    latent: int,
    trajectories: np.ndarray,
    origin: np.ndarray,
    channels: Sequence[str],
    link_lengths: Sequence[float],
) -> ArmTraversal:
    """A panel from a traversal's decoded whole trajectories (V, T, D): the arm seen as the
    variant sees its end effector (from above, x and y, where z is not observed). Posed by the
    decoded joint angles, its tip meets the decoded path where the decoder is consistent."""
    spatial = spatial_channels(channels)
    joints = [i for i in range(len(channels)) if i not in spatial]  # q1, q2, q3
    steps = np.linspace(0, trajectories.shape[1] - 1, ARM_POSES).round().astype(int)
    q1, q2, q3 = np.moveaxis(trajectories[:, steps][..., joints], -1, 0)
    arms = joint_positions(q1, q2, q3, link_lengths)[..., : len(spatial)]
    return ArmTraversal(latent, trajectories[..., spatial], arms, origin)


def frame_points(panel: ArmTraversal, frame: int) -> list[np.ndarray]:
    """What a panel draws in a frame, line by line: the path, its start and its end, then each
    pose of the arm."""
    path = panel.paths[frame]
    return [path, path[:1], path[-1:], *panel.arms[frame]]


def arm_axes(ax: Axes, limits: tuple[float, float], dims: int) -> None:
    """Equal axes ``limits`` in metres, each named and with three labelled ticks (one panel to a
    variant: no neighbour for a 3D panel's tick labels to reach into, unlike metre_axes')."""
    for name in "xyz"[:dims]:
        getattr(ax, f"set_{name}lim")(limits)
        getattr(ax, f"{name}axis").set_major_locator(MaxNLocator(3))
        getattr(ax, f"set_{name}label")(f"{name} [m]", fontsize=7)
    ax.tick_params(labelsize=6)
    if dims == 3:
        cast("Axes3D", ax).set_box_aspect((1, 1, 1))
    else:
        ax.set_aspect("equal")


def place(line: Line2D, points: np.ndarray) -> None:
    """Move a drawn line (2D or 3D) to ``points`` (n, C)."""
    if isinstance(line, Line3D):
        line.set_data_3d(*points.T)
    else:
        line.set_data(*points.T)


@styled
def arm_traversal_animation(
    panels: dict[str, ArmTraversal], values: Iterable[float], title: str
) -> FuncAnimation:
    """The animated traversal: a panel per variant, a frame per value v of its latent (every
    other latent 0), the arm at ARM_POSES time steps over the decoded path (coloured by v as in
    figure 5) and the path of z = 0. Each panel's scale holds every frame, so that only the arm
    and the path move."""
    values = np.asarray(values, dtype=float)
    colours, norm = value_colours(values)
    shades = [str(g) for g in np.linspace(*ARM_SHADES, ARM_POSES)]
    styles: list[dict] = [
        {"linewidth": 1.2, "zorder": 3},
        {"marker": "o", "markersize": 4.5, "color": START, "zorder": 4},
        {"marker": "s", "markersize": 4.5, "color": END, "zorder": 4},
        *({"color": c, "marker": "o", "markersize": 2.5, "linewidth": 1.5} for c in shades),
    ]
    fig = plt.figure(figsize=ANIMATION_SIZE)
    fig.subplots_adjust(left=0.07, right=0.95, top=0.86, bottom=0.16, wspace=0.25)
    fig.suptitle(title, fontsize=8)
    drawn = []  # per panel: its axes and the lines each frame moves
    for k, panel in enumerate(panels.values()):
        dims = panel.origin.shape[-1]
        ax = fig.add_subplot(1, len(panels), k + 1, projection="3d" if dims == 3 else None)
        ax.plot(*panel.origin.T, color=ORIGIN, linestyle="--", linewidth=0.8)
        lines = [
            ax.plot(*points.T, **style)[0]
            for points, style in zip(frame_points(panel, 0), styles, strict=True)
        ]
        arm_axes(ax, common_limits([panel.origin, panel.paths, panel.arms]), dims)
        drawn.append((ax, lines))
    handles = [
        Line2D([], [], color=START, marker="o", linestyle="", label="start"),
        Line2D([], [], color=END, marker="s", linestyle="", label="end"),
        Line2D([], [], color=ORIGIN, linestyle="--", linewidth=0.8, label="z = 0"),
        Line2D([], [], color=shades[-1], marker="o", markersize=2.5, label="arm (light: early)"),
    ]
    fig.legend(handles=handles, loc="lower center", ncols=4, fontsize=6, frameon=False)

    def show(frame: int) -> list[Line2D]:
        for (variant, panel), (ax, lines) in zip(panels.items(), drawn, strict=True):
            for line, points in zip(lines, frame_points(panel, frame), strict=True):
                place(line, points)
            lines[0].set_color(colours(norm(values[frame])))
            ax.set_title(f"{variant}: latent {panel.latent + 1} = {values[frame]:+.2f}", fontsize=7)
        return [line for _, lines in drawn for line in lines]

    show(0)
    return FuncAnimation(fig, show, frames=len(values), interval=1000 / ANIMATION_FPS)


@styled  # the frames are drawn as they are written: in the style too
def save_animation(animation: FuncAnimation, stem: Path | str | None) -> Path | None:
    """Save ``animation`` as ``stem.gif`` by Pillow's writer (no ffmpeg), written whole then
    renamed; nothing where ``stem`` is None (a notebook run by hand)."""
    if stem is None:
        return None
    path = Path(f"{stem}.gif")
    with replacing(path, keep_extension=True) as tmp:
        animation.save(tmp, writer=PillowWriter(fps=ANIMATION_FPS), dpi=ANIMATION_DPI)
    return path


# per trajectory, as the loss is (docs/method.md §4): sums over its T x D normalised values
TERM_LABELS = {
    "total": "total loss per trajectory",
    "recon": "recon. (sum of sq. errors)",
    "kl": "KL to the prior (nats)",
    "decov": "DeCov of the batch's codes",
}


class PlainLogFormatter(LogFormatter):
    """LogFormatter's choice of which ticks to label, each written plainly (0.6, 20, 300)
    rather than as 6e-01 or a power of ten, so that one axis reads in one notation."""

    def _num_to_string(self, x: float, vmin: float, vmax: float) -> str:
        return f"{x:g}"


def loss_axis(ax: Axes, values: Iterable[float]) -> None:
    """A loss term's axis: log where every value is positive, else symmetric-log; labelled
    ticks inside a decade too."""
    finite = np.asarray(values, dtype=float)
    finite = finite[np.isfinite(finite)]
    positive = finite[finite > 0]
    if positive.size and positive.size == finite.size:
        ax.set_yscale("log")
        ax.yaxis.set_major_formatter(PlainLogFormatter())
        ax.yaxis.set_minor_formatter(
            PlainLogFormatter(labelOnlyBase=False, minor_thresholds=(2, 1))
        )
    elif positive.size:
        ax.set_yscale("symlog", linthresh=positive.min())


CURVE_LEGEND = "family (beta, gamma)"  # what the workflow's labels of selected models say


@styled
def training_curves(histories: dict[str, pd.DataFrame], title: str = "") -> Figure:
    """Loss terms per epoch of several runs: train solid, test dashed; one panel per term, the
    runs' legend below the panels."""
    fig, axes = plt.subplots(1, len(TERMS), figsize=(7.0, 2.6), layout="constrained", sharex=True)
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


CURVE_METRICS = ("recon_mae", "kl_latent", "mean_corr", "active_units")


@styled
def metric_curves(curves: dict[str, pd.DataFrame], title: str = "") -> Figure:
    """Metrics against epoch for several runs, one panel per metric: whether a number has
    converged at this scale. ``curves`` maps a label to the run's rows (epoch, metrics); a label
    of a model without any completed epoch is left out by the caller."""
    fig, axes = plt.subplots(
        1, len(CURVE_METRICS), figsize=(7.0, 2.4), layout="constrained", sharex=True
    )
    palette = sns.color_palette("colorblind", len(curves))
    epochs = sorted({int(e) for rows in curves.values() for e in rows["epoch"]})
    for i, (label, rows) in enumerate(curves.items()):
        rows = rows.sort_values("epoch")
        for ax, metric in zip(axes, CURVE_METRICS, strict=True):
            ax.plot(
                rows["epoch"],
                rows[metric],
                color=palette[i],
                marker=MARKERS[i % len(MARKERS)],
                markersize=3,
                linewidth=1,
                label=label,
            )
    for ax, metric in zip(axes, CURVE_METRICS, strict=True):
        ax.set_xscale("log", base=2)
        ax.set_xticks(epochs, [str(e) for e in epochs])
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set(xlabel="epoch", ylabel=AXIS_LABELS[metric])
        ax.tick_params(labelsize=6)
        ax.xaxis.label.set_size(7)
        ax.yaxis.label.set_size(7)
    axes[-1].yaxis.set_major_locator(MaxNLocator(integer=True))
    handles, names = axes[0].get_legend_handles_labels()
    foot_legend(fig, handles, names, ncols=3, title=CURVE_LEGEND)
    if title:
        fig.suptitle(title, fontsize=8)
    return fig


RATIO_FLOOR = 0.01  # the sensitivity figure's lowest ratio: a collapsed KL would squash the rest


@styled
def sensitivity_ratios(long: pd.DataFrame, title: str = "") -> Figure:
    """The sensitivity study: per Table 1 metric (a panel), the ratio run / paper of each of the
    paper's configurations (a marker each) in every setting (the x axis, the baseline first); the
    paper is the line at 1."""
    settings = list(dict.fromkeys(long["setting"]))
    labels = list(dict.fromkeys(long["label"]))
    palette = sns.color_palette("colorblind", len(labels))
    metrics = list(dict.fromkeys(long["metric"]))
    fig, axes = plt.subplots(1, len(metrics), figsize=(7.0, 3.2), layout="constrained", sharey=True)
    axes = np.atleast_1d(axes)
    offsets = np.linspace(-0.3, 0.3, len(labels))
    for ax, metric in zip(axes, metrics, strict=True):
        rows = long[long["metric"] == metric]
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


@styled
def trajectory_panels(
    trajectories: dict[str, np.ndarray], channels: Sequence[str], title: str = ""
) -> Figure:
    """Whole trajectories (label -> (T, D) in metres and radians) as an arm would do them: the
    end-effector path (equal axes; 3D for the 3d variant) and every joint angle against time,
    one line style per trajectory, one colour per joint."""
    channels = list(channels)
    spatial = spatial_channels(channels)
    joints = [i for i in range(len(channels)) if i not in spatial]
    fig = plt.figure(figsize=(7.0, 3.0), layout="constrained")
    path_ax = fig.add_subplot(1, 2, 1, projection="3d" if len(spatial) == 3 else None)
    angle_ax = fig.add_subplot(1, 2, 2)
    styles = ("-", "--", ":", "-.")
    for (label, trajectory), style in zip(trajectories.items(), styles * 4, strict=False):
        path = np.asarray(trajectory)[:, spatial]
        path_ax.plot(*path.T, style, color="0.3", linewidth=1.2, label=label)
        path_ax.plot(*path[:1].T, "o", color=START, markersize=4)
        path_ax.plot(*path[-1:].T, "o", color=END, markersize=4)
        for colour, j in zip(sns.color_palette("deep"), joints, strict=False):
            angle_ax.plot(trajectory[:, j], style, color=colour, linewidth=1.2)
    names = [f"{channels[i]} [m]" for i in spatial]
    path_ax.set(xlabel=names[0], ylabel=names[1], title="end-effector path (start green, end red)")
    if len(spatial) == 3:
        path_3d = cast("Axes3D", path_ax)
        path_3d.set_zlabel(names[2])
        path_3d.set_box_aspect((1, 1, 1))
    else:
        path_ax.set_aspect("equal", adjustable="datalim")
    path_ax.legend(loc="best", fontsize=7)
    angle_ax.set(xlabel="time step t", ylabel="joint angle [rad]", title="joint angles")
    joint_handles = [
        Line2D([], [], color=c, label=channels[j])
        for c, j in zip(sns.color_palette("deep"), joints, strict=False)
    ]
    angle_ax.legend(handles=joint_handles, loc="best", fontsize=7)
    if title:
        fig.suptitle(title, fontsize=9)
    return fig


@styled
def budget_curves(
    curve: pd.DataFrame, table: pd.DataFrame, paper_budget: float, title: str = ""
) -> Figure:
    """The budget curves: per metric (a panel), each configuration's value (a colour, the mean
    over seeds) against the trajectories seen (log axis), a line and a marker per study; the
    trend's value at the paper's budget
    with its 95 % interval, and the paper's value as a dashed line in the configuration's colour.
    Only the configurations with a trend are drawn (armvae.report.budget.trend: those trained
    near enough to the paper's budget); the table holds the others."""
    metrics = [m for m in BUDGET_METRICS if m in set(table["metric"])]
    table = table[table.groupby("model")["at_paper_budget"].transform("count") > 0]
    labels = list(dict.fromkeys(table["label"]))
    studies = list(dict.fromkeys(curve["study"]))
    palette = dict(zip(labels, sns.color_palette("colorblind", len(labels)), strict=True))
    cols = 3
    rows = -(-len(metrics) // cols)
    fig, axes = plt.subplots(
        rows,
        cols,
        figsize=(7.0, 2.2 * rows + 0.8),
        layout="constrained",
        sharex=True,
        squeeze=False,
    )
    label_of = dict(zip(table["model"], table["label"], strict=False))
    offsets = dict(zip(labels, np.geomspace(0.8, 1.25, len(labels)), strict=True))
    for ax, metric in zip(axes.flat, metrics, strict=False):
        for model, group in curve.groupby("model", sort=False):
            label = label_of.get(model)
            if label is None or group[metric].isna().all():
                continue
            colour = palette[label]
            for study, marker in zip(studies, MARKERS, strict=False):
                # a line per study (its mean over seeds): studies at one budget stay apart
                mine = group[group["study"] == study].groupby("seen")[metric].mean().dropna()
                if mine.empty:
                    continue
                ax.plot(mine.index, mine, color=colour, linewidth=0.8, zorder=2)
                ax.scatter(mine.index, mine, color=colour, marker=marker, s=10, zorder=3)
            row = table[(table["model"] == model) & (table["metric"] == metric)].iloc[0]
            if pd.notna(row["at_paper_budget"]):
                x = paper_budget * offsets[label]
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
        ax.axvline(paper_budget, color="0.4", linewidth=0.6, linestyle=":", zorder=1)
        ax.set_xscale("log")
        if metric in ("recon_mae", "kl_latent"):
            ax.set_yscale("log")
            ax.yaxis.set_major_formatter(PlainLogFormatter())
            ax.yaxis.set_minor_formatter(
                PlainLogFormatter(labelOnlyBase=False, minor_thresholds=(2, 1))
            )
        ax.set_ylabel(AXIS_LABELS[metric], fontsize=7)
        ax.tick_params(which="both", labelsize=6)
    for ax in list(axes.flat)[len(metrics) :]:
        ax.set_visible(False)
    for column in axes.T:  # the x axis named under each column's lowest panel
        lowest = [ax for ax in column if ax.get_visible()][-1]
        lowest.xaxis.set_tick_params(labelbottom=True)
        lowest.set_xlabel("trajectories seen in training", fontsize=7)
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
    if title:
        fig.suptitle(title, fontsize=8)
    return fig
