"""Figures of the study, shared by the notebooks: each function returns a matplotlib Figure."""

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import seaborn as sns

from .files import replacing
from .kinematics import joint_positions

START, END, PATH = "tab:green", "tab:red", "0.55"
SPATIAL = ("x", "y", "z")

sns.set_theme(context="paper", style="whitegrid")


def save_figure(fig, stem, formats=("png", "pdf")) -> list[Path]:
    """Save ``fig`` as ``stem.<format>`` for each format, each written whole then renamed."""
    paths = [Path(f"{stem}.{fmt}") for fmt in formats]
    for path, fmt in zip(paths, formats):
        with replacing(path) as tmp:
            fig.savefig(tmp, format=fmt, dpi=150, bbox_inches="tight")
    return paths


def spatial_channels(channels) -> list[int]:
    """Indices of the end-effector coordinates among a variant's channels."""
    return [channels.index(c) for c in SPATIAL if c in channels]


def draw_path(ax, path: np.ndarray, size: float = 4.0) -> None:
    """Scatter an end-effector path (T, 2 or 3): start point green, end point red."""
    ax.scatter(*path[1:-1].T, s=size, color=PATH, linewidths=0)
    ax.scatter(*path[0], s=6 * size, color=START, zorder=3, label="start")
    ax.scatter(*path[-1], s=6 * size, color=END, zorder=3, label="end")


def trajectory_examples(splits: dict, channels, examples: int, seed: int):
    """Figure 1: ``examples`` random trajectories of each split (a row each), one panel each."""
    rng = np.random.default_rng(seed)
    spatial = spatial_channels(channels)
    projection = "3d" if len(spatial) == 3 else None
    fig, axes = plt.subplots(len(splits), examples, figsize=(2.0 * examples, 2.3 * len(splits)),
                             subplot_kw={"projection": projection}, squeeze=False,
                             layout="constrained")
    for row, (split, data) in zip(axes, splits.items()):
        for ax, index in zip(row, np.sort(rng.choice(len(data), examples, replace=False))):
            draw_path(ax, np.asarray(data[index])[:, spatial])
            ax.set_title(f"{split} #{index}", fontsize=7)
            ax.tick_params(labelsize=5)
    axes[0, 0].legend(fontsize=6, loc="best")
    fig.suptitle(f"{examples} random trajectories per split, "
                 f"path of ({', '.join(channels[i] for i in spatial)})")
    return fig


def arm_pose(q, link_lengths):
    """Figure 2: the arm at joint angles ``q`` = (q1, q2, q3), in 3D and in its vertical plane."""
    points = joint_positions(*q, link_lengths)
    rho = np.hypot(points[:, 0], points[:, 1])
    names = ["base (q1 pan, q2 tilt)", "elbow (q3)", "end effector"]
    fig = plt.figure(figsize=(9, 4.2))
    ax3d = fig.add_subplot(1, 2, 1, projection="3d")
    ax3d.plot(*points.T, color="0.2", linewidth=3)
    ax3d.scatter(*points.T, s=60, c=["0.2", "tab:blue", END], depthshade=False, zorder=3)
    for point, name in zip(points, names):
        ax3d.text(*point, f"  {name}", fontsize=7)
    reach = sum(link_lengths)
    ax3d.set(xlim=(-reach, reach), ylim=(-reach, reach), zlim=(-reach, reach),
             xlabel="x [m]", ylabel="y [m]", zlabel="z [m]", title="3D view")
    ax = fig.add_subplot(1, 2, 2)
    ax.plot(rho, points[:, 2], color="0.2", linewidth=3)
    ax.scatter(rho, points[:, 2], s=60, c=["0.2", "tab:blue", END], zorder=3)
    for r, z, name in zip(rho, points[:, 2], names):
        ax.annotate(name, (r, z), textcoords="offset points", xytext=(6, 4), fontsize=7)
    ax.axhline(0, color="0.7", linewidth=0.8)
    ax.set(xlim=(-0.1, reach + 0.2), ylim=(-reach, reach), aspect="equal",
           xlabel="rho = sqrt(x² + y²) [m]", ylabel="z [m]", title="vertical plane of the arm")
    fig.suptitle(f"3-DoF arm at q = ({q[0]:.2f}, {q[1]:.2f}, {q[2]:.2f}) rad, "
                 f"l1 = {link_lengths[0]} m, l2 = {link_lengths[1]} m")
    return fig
