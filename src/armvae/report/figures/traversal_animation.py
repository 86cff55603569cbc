"""The animated traversal (an animated PNG per selected model, which the report and browsers play
inline): a panel per variant, a frame per value of its highest-scoring latent, the arm posed by
the decoded joint angles following the decoded path."""

from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple, cast

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation, PillowWriter
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import MaxNLocator
from mpl_toolkits.mplot3d.art3d import Line3D

from ...data.dataset import spatial_channels
from ...data.kinematics import joint_positions
from ...files import replacing
from .panels import END, ORIGIN, START, value_colours
from .style import WIDTHS, styled

if TYPE_CHECKING:  # the 3D panels' axes, which matplotlib makes for projection="3d"
    from mpl_toolkits.mplot3d import Axes3D

NAME = "traversal_animation"
FILE = "traversal_{model}"  # below the results' figures/ too
EXTENSION = "png"  # an animated PNG (APNG): shown and played where a PNG is, the report's pane too
# The arm at ARM_POSES time steps of each decoded trajectory, light to dark from start to end;
# small enough to keep (700 x 340 px)
ARM_POSES, ARM_SHADES = 6, (0.78, 0.1)
ANIMATION_SIZE, ANIMATION_DPI, ANIMATION_FPS = (WIDTHS["page"], 3.4), 100, 4


@styled
def draw(panels: dict[str, "ArmTraversal"], values: Iterable[float], title: str) -> FuncAnimation:
    """The animated traversal: a panel per variant, a frame per value v of its latent (every
    other latent 0), the arm at ARM_POSES time steps over the decoded path (coloured by v as in
    figure 5) and the path of z = 0. Each panel's scale holds every frame, so that only the arm
    and the path move."""
    values = np.asarray(values, dtype=float)
    colours, norm = value_colours(values)
    shades = [str(g) for g in np.linspace(*ARM_SHADES, ARM_POSES)]
    styles = line_styles(shades)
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
    legend(fig, shades[-1])

    def show(frame: int) -> list[Line2D]:
        for (variant, panel), (ax, lines) in zip(panels.items(), drawn, strict=True):
            for line, points in zip(lines, frame_points(panel, frame), strict=True):
                place(line, points)
            lines[0].set_color(colours(norm(values[frame])))
            ax.set_title(f"{variant}: latent {panel.latent + 1} = {values[frame]:+.2f}", fontsize=7)
        return [line for _, lines in drawn for line in lines]

    show(0)
    return FuncAnimation(fig, show, frames=len(values), interval=1000 / ANIMATION_FPS)


def line_styles(shades: list[str]) -> list[dict]:
    """The style of each line a frame moves (frame_points): the path, its start and its end,
    then the arm at each time step, in its shade."""
    return [
        {"linewidth": 1.2, "zorder": 3},
        {"marker": "o", "markersize": 4.5, "color": START, "zorder": 4},
        {"marker": "s", "markersize": 4.5, "color": END, "zorder": 4},
        *({"color": c, "marker": "o", "markersize": 2.5, "linewidth": 1.5} for c in shades),
    ]


def legend(fig: Figure, darkest: str) -> None:
    """The legend under the panels: the markers, the path of z = 0, the arm (``darkest``: the
    shade of its last pose)."""
    handles = [
        Line2D([], [], color=START, marker="o", linestyle="", label="start"),
        Line2D([], [], color=END, marker="s", linestyle="", label="end"),
        Line2D([], [], color=ORIGIN, linestyle="--", linewidth=0.8, label="z = 0"),
        Line2D([], [], color=darkest, marker="o", markersize=2.5, label="arm (light: early)"),
    ]
    fig.legend(handles=handles, loc="lower center", ncols=4, fontsize=6, frameon=False)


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


def common_limits(paths: Iterable[np.ndarray]) -> tuple[float, float]:
    """One (low, high) range that holds every path on every axis, with a small margin."""
    paths = list(paths)
    lo, hi = min(p.min() for p in paths), max(p.max() for p in paths)
    margin = 0.05 * (hi - lo) or 0.05
    return lo - margin, hi + margin


@styled  # the frames are drawn as they are written: in the style too
def save_animation(animation: FuncAnimation, stem: Path | str | None) -> Path | None:
    """Save ``animation`` as ``stem.png``, an animated PNG looping forever, by Pillow's writer
    (no ffmpeg), written whole then renamed; nothing where ``stem`` is None (a notebook run by
    hand)."""
    if stem is None:
        return None
    path = Path(f"{stem}.{EXTENSION}")
    with replacing(path, keep_extension=True) as tmp:
        animation.save(tmp, writer=PillowWriter(fps=ANIMATION_FPS), dpi=ANIMATION_DPI)
    return path
