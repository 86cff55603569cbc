"""Whole trajectories as an arm would do them, the explore notebook's figure: each one's
end-effector path and its joint angles against time. Drawn to be shown, never saved."""

from collections.abc import Sequence
from typing import TYPE_CHECKING, cast

import matplotlib.pyplot as plt
import numpy as np
import seaborn as sns
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.typing import LineStyleType

from ...data.dataset import spatial_channels
from .panels import END, START
from .style import WIDTHS, foot_legend, styled

if TYPE_CHECKING:  # the 3D path's axes, which matplotlib makes for projection="3d"
    from mpl_toolkits.mplot3d import Axes3D

NAME = "trajectory_panels"
FILE = None  # shown in the notebook only: the workflow saves no such file
LINE_STYLES: tuple[LineStyleType, ...] = ("-", "--", ":", "-.")  # one per trajectory, in turn


@styled
def draw(trajectories: dict[str, np.ndarray], channels: Sequence[str], title: str = "") -> Figure:
    """Whole trajectories (label -> (T, D) in metres and radians) as an arm would do them: the
    end-effector path (equal axes; 3D for the 3d variant) and every joint angle against time,
    one line style per trajectory, one colour per joint; the legend of both under the panels,
    where it covers no path."""
    channels = list(channels)
    spatial = spatial_channels(channels)
    joints = [i for i in range(len(channels)) if i not in spatial]
    fig = plt.figure(figsize=(WIDTHS["page"], 3.0), layout="constrained")
    path_ax = fig.add_subplot(1, 2, 1, projection="3d" if len(spatial) == 3 else None)
    angle_ax = fig.add_subplot(1, 2, 2)
    for (label, trajectory), style in zip(trajectories.items(), LINE_STYLES * 4, strict=False):
        path = np.asarray(trajectory)[:, spatial]
        path_ax.plot(*path.T, style, color="0.3", linewidth=1.2, label=label)
        path_ax.plot(*path[:1].T, "o", color=START, markersize=4)
        path_ax.plot(*path[-1:].T, "o", color=END, markersize=4)
        for colour, j in zip(sns.color_palette("deep"), joints, strict=False):
            angle_ax.plot(trajectory[:, j], style, color=colour, linewidth=1.2)
    path_axes(path_ax, [f"{channels[i]} [m]" for i in spatial])
    angle_ax.set(xlabel="time step t", ylabel="joint angle [rad]", title="joint angles")
    handles = [
        Line2D([], [], color="0.3", linestyle=style, label=label)
        for label, style in zip(trajectories, LINE_STYLES * 4, strict=False)
    ]
    handles += [
        Line2D([], [], color=c, label=channels[j])
        for c, j in zip(sns.color_palette("deep"), joints, strict=False)
    ]
    foot_legend(fig, handles, ncols=len(handles))
    if title:
        fig.suptitle(title, fontsize=9)
    return fig


def path_axes(ax: Axes, names: list[str]) -> None:
    """The path's axes, named by the observed channels, equal in every direction (a cube in
    3D)."""
    ax.set(xlabel=names[0], ylabel=names[1], title="end-effector path (start green, end red)")
    if len(names) == 3:
        path_3d = cast("Axes3D", ax)
        path_3d.set_zlabel(names[2])
        path_3d.set_box_aspect((1, 1, 1))
    else:
        ax.set_aspect("equal", adjustable="datalim")
