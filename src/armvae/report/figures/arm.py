"""Figure 2: the 3-DoF arm at one pose, as its variant observes the end effector and in the
arm's vertical plane, with its joint angles drawn as arcs."""

from collections.abc import Sequence
from typing import TYPE_CHECKING, cast

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from ...data.kinematics import joint_positions
from .panels import END
from .style import SMALLEST, WIDTHS, at_size, fitted, styled

if TYPE_CHECKING:  # the 3D view's axes, which matplotlib makes for projection="3d"
    from mpl_toolkits.mplot3d import Axes3D

NAME = "arm"
FILE = "fig2_arm_{variant}"
JOINTS = ["base", "elbow", "end effector"]  # the points joint_positions gives, named
ANGLE = "tab:orange"  # a joint angle's arc and name


@styled
def draw(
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
    points = joint_positions(q1, q2, q3, link_lengths)
    abreast = width >= WIDTHS["page"]
    shape = (1, 2) if abreast else (2, 1)
    fig = plt.figure(figsize=(width, 3.3 if abreast else 5.6))
    # under a 3D view above the other, room for its axis names, which the layout misses
    fig.set_layout_engine("constrained", h_pad=0.04 if abreast else 0.1)
    observed = ", ".join(c for c in channels if c in ("x", "y", "z"))
    if "z" in channels:
        ax = fig.add_subplot(*shape, 1, projection="3d")
        in_3d(cast("Axes3D", ax), points, q1, l1 + l2)
    else:
        ax = fig.add_subplot(*shape, 1)
        from_above(ax, points, q1, l1 + l2)
    view = "in 3D" if "z" in channels else "from above"
    ax.set_title(f"{view}: the end effector's {observed} are observed", fontsize=8)
    vertical_plane(fig.add_subplot(*shape, 2), (q1, q2, q3), (l1, l2), points)
    pose = fitted(
        [f"3-DoF arm at q = ({q1:.2f}, {q2:.2f}, {q3:.2f}) rad", f"l1 = {l1} m", f"l2 = {l2} m"],
        width,
        9,
    )
    fig.suptitle(f"{pose}\n{title}" if title else pose, fontsize=9)
    return at_size(fig)


def in_3d(ax: "Axes3D", points: np.ndarray, q1: float, reach: float) -> None:
    """The arm in 3D (the 3d variant observes x, y and z), over its shadow on the floor, where
    the pan q1 is measured."""
    ax.plot(*points.T, color="0.2", linewidth=3)
    ax.scatter(*points.T, s=45, c=["0.2", "tab:blue", END], depthshade=False, zorder=3)
    floor = points * [1, 1, 0]
    ax.plot(*floor.T, color="0.6", linewidth=1, linestyle="--")
    t = np.linspace(0, q1, 40)
    ax.plot(0.25 * reach * np.cos(t), 0.25 * reach * np.sin(t), 0 * t, color=ANGLE)
    ax.text(
        0.32 * reach * np.cos(q1 / 2),
        0.32 * reach * np.sin(q1 / 2),
        0,
        "q1",
        color=ANGLE,
        fontsize=8,
    )
    for point, name in zip(points, JOINTS, strict=True):
        ax.text(*(point + [0, 0, 0.06]), name, fontsize=7, ha="center")
    box = [(-0.2 * reach, reach), (-0.2 * reach, reach), (-0.45 * reach, 0.8 * reach)]
    ax.set(xlim=box[0], ylim=box[1], zlim=box[2], xlabel="x [m]", ylabel="y [m]", zlabel="z [m]")
    ax.set_box_aspect([hi - lo for lo, hi in box])
    ax.tick_params(labelsize=SMALLEST)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(4))


def from_above(ax: Axes, points: np.ndarray, q1: float, reach: float) -> None:
    """The arm seen from above (the 2d variant observes x and y), with the pan q1."""
    draw_links(ax, points[:, :2], [(0, -10), (0, 10), (0, 10)])
    ax.axhline(0, color="0.6", linewidth=0.8, linestyle=":")
    angle_arc(ax, (0, 0), 0.0, q1, 0.25 * reach, "q1")
    ax.set(
        xlim=(-0.2 * reach, 1.05 * reach),
        ylim=(-0.2 * reach, 1.05 * reach),
        aspect="equal",
        xlabel="x [m]",
        ylabel="y [m]",
    )


def vertical_plane(
    ax: Axes, q: tuple[float, float, float], lengths: tuple[float, float], points: np.ndarray
) -> None:
    """The arm in its vertical plane (signed distance from the z axis along the pan direction,
    and z), where the tilt q2 and the elbow q3 are seen as they are; q3 from link 1 prolonged,
    its zero."""
    _, q2, q3 = q
    l1, l2 = lengths
    reach = l1 + l2
    rho = np.array([0.0, l1 * np.cos(q2), l1 * np.cos(q2) + l2 * np.cos(q2 + q3)])
    plane = np.column_stack([rho, points[:, 2]])
    ax.plot(
        *np.array([plane[1], plane[1] + 0.6 * l2 * np.array([np.cos(q2), np.sin(q2)])]).T,
        color="0.6",
        linewidth=0.8,
        linestyle=":",
    )
    ax.axhline(0, color="0.6", linewidth=0.8, linestyle=":")
    draw_links(ax, plane, [(0, -10), (0, 10), (0, -10)])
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


def draw_links(ax: Axes, points: np.ndarray, offsets: list[tuple[int, int]]) -> None:
    """The arm's links through its joints (2-D ``points``), each joint named beside it, at its
    offset in points (clear of the links)."""
    ax.plot(*points.T, color="0.2", linewidth=3, solid_capstyle="round")
    ax.scatter(points[:, 0], points[:, 1], s=45, c=["0.2", "tab:blue", END], zorder=3)
    for point, name, offset in zip(points, JOINTS, offsets, strict=True):
        ax.annotate(
            name,
            point,
            textcoords="offset points",
            xytext=offset,
            fontsize=7,
            ha="center",
            va="center",
        )


def angle_arc(
    ax: Axes, centre: Sequence[float], start: float, stop: float, radius: float, label: str
) -> None:
    """A joint angle as an arc from direction ``start`` to ``stop`` (radians) about ``centre``,
    labelled at its middle."""
    t = np.linspace(start, stop, 40)
    ax.plot(
        centre[0] + radius * np.cos(t),
        centre[1] + radius * np.sin(t),
        color=ANGLE,
        linewidth=1.2,
    )
    mid = (start + stop) / 2
    ax.annotate(
        label,
        (centre[0] + 1.35 * radius * np.cos(mid), centre[1] + 1.35 * radius * np.sin(mid)),
        ha="center",
        va="center",
        fontsize=8,
        color=ANGLE,
    )
