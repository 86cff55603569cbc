"""Figures of the study, shared by the notebooks: each function returns a matplotlib Figure.

Every figure is drawn in one style (seaborn's "paper" context on "whitegrid"), applied inside
these functions only: importing the module changes nobody's matplotlib settings.
"""

import functools
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import seaborn as sns
from cycler import cycler
from matplotlib.lines import Line2D
from matplotlib.ticker import MaxNLocator, NullFormatter

from .dataset import spatial_channels
from .files import replacing
from .kinematics import joint_positions
from .models import TERMS

START, END, PATH = "tab:green", "tab:red", "0.55"
# What sns.set_theme(context="paper", style="whitegrid") would set globally
STYLE = {
    **sns.axes_style("whitegrid"),
    **sns.plotting_context("paper"),
    "axes.prop_cycle": cycler(color=sns.color_palette("deep")),
}


def styled(draw):
    """Run a figure function in the study's style, restoring the caller's settings after."""

    @functools.wraps(draw)
    def in_style(*args, **kwargs):
        with plt.rc_context(STYLE):
            return draw(*args, **kwargs)

    return in_style


@styled  # matplotlib makes some artists (ticks) only when it draws: in the style too
def save_figure(fig, stem, formats=("png", "pdf")) -> list[Path]:
    """Save ``fig`` as ``stem.<format>`` for each format, each written whole then renamed;
    cropped to what is drawn, except a panel grid, which has its margins (and would take long)."""
    paths = [Path(f"{stem}.{fmt}") for fmt in formats]
    crop = None if fig.get_gid() == PANEL_GRID else "tight"
    for path, fmt in zip(paths, formats, strict=True):
        with replacing(path) as tmp:
            fig.savefig(tmp, format=fmt, dpi=150, bbox_inches=crop)
    return paths


@styled
def footnote(fig, text: str) -> None:
    """A small note in the figure's bottom-right corner (which config made it)."""
    fig.text(0.995, 0.005, text, ha="right", va="bottom", fontsize=6)


@styled
def message(lines):
    """A figure that only says why there is nothing to draw."""
    fig, ax = plt.subplots(figsize=(6, 1.5))
    ax.axis("off")
    ax.text(0.5, 0.5, "\n".join(lines), ha="center", va="center")
    return fig


def draw_path(ax, path: np.ndarray, size: float = 2.0) -> None:
    """An end-effector path (T, 2 or 3) as points: start green, end red (markers, not a scatter
    collection: as clear, and far cheaper to draw in many panels)."""
    ax.plot(*path[1:-1].T, ".", markersize=size, color=PATH, markeredgewidth=0)
    ax.plot(*path[:1].T, "o", markersize=1.6 * size, color=START, label="start")
    ax.plot(*path[-1:].T, "o", markersize=1.6 * size, color=END, label="end")


# The panel grids of figures 1 and 5, in inches: laid out by hand because a layout engine or a
# tight bounding box measures every tick label of every panel, tens of seconds for 60 panels
CELL, COL_GAP, ROW_GAP, LEFT, RIGHT, TITLE, BOTTOM = 1.35, 0.2, 0.38, 1.15, 0.15, 0.45, 0.45
PANEL_GRID = "armvae-panel-grid"  # the gid that marks such a figure


def panel_grids(blocks: list[tuple[str, int, int]], cols: int):
    """A figure of blocks, each (title, rows, dims): a title line over a rows x cols grid of
    square panels, 3D where dims is 3. Returns the figure and one (rows, cols) axes array per
    block."""
    heights = [TITLE + rows * (CELL + ROW_GAP) + BOTTOM for _, rows, _ in blocks]
    width, height = LEFT + cols * CELL + (cols - 1) * COL_GAP + RIGHT, sum(heights)
    fig = plt.figure(figsize=(width, height))
    fig.set_gid(PANEL_GRID)
    grids, top = [], height
    for (title, rows, dims), block_height in zip(blocks, heights, strict=True):
        fig.text(0.5, (top - TITLE / 2) / height, title, ha="center", va="center", fontsize=9)
        grid = fig.add_gridspec(
            rows, cols, left=LEFT / width, right=1 - RIGHT / width, top=(top - TITLE) / height,
            bottom=(top - block_height + BOTTOM) / height, wspace=COL_GAP / CELL,
            hspace=ROW_GAP / CELL,
        )  # fmt: skip
        projection = "3d" if dims == 3 else None
        grids.append(np.array([[fig.add_subplot(grid[r, c], projection=projection)
                                for c in range(cols)] for r in range(rows)]))  # fmt: skip
        top -= block_height
    handles = [Line2D([], [], marker="o", linestyle="", color=c, label=n)
               for n, c in (("start", START), ("end", END))]  # fmt: skip
    fig.legend(handles=handles, loc="upper left", bbox_to_anchor=(0, 1 - TITLE / height),
               fontsize=7, frameon=False)  # fmt: skip
    return fig, grids


def common_limits(paths) -> tuple[float, float]:
    """One (low, high) range that holds every path on every axis, with a small margin."""
    paths = list(paths)
    lo, hi = min(p.min() for p in paths), max(p.max() for p in paths)
    margin = 0.05 * (hi - lo) or 0.05
    return lo - margin, hi + margin


def path_panel(ax, path: np.ndarray, limits: tuple[float, float], first_column: bool,
               last_row: bool) -> None:  # fmt: skip
    """One panel of a grid: ``path`` in metres on equal axes ``limits``, three ticks per axis,
    tick labels and axis names on the grid's outer panels only."""
    draw_path(ax, path)
    for name in "xyz"[: path.shape[-1]]:
        getattr(ax, f"set_{name}lim")(limits)
        getattr(ax, f"{name}axis").set_major_locator(MaxNLocator(3))
    ax.tick_params(labelsize=5, pad=0)
    if path.shape[-1] == 3:
        ax.set_box_aspect((1, 1, 1))
        if first_column:
            ax.set(xlabel="x [m]", ylabel="y [m]", zlabel="z [m]")
            for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
                axis.label.set_size(5)
                axis.labelpad = -6
        else:
            ax.set(xticklabels=[], yticklabels=[], zticklabels=[])
        return
    ax.set_aspect("equal")
    ax.tick_params(labelleft=first_column, labelbottom=last_row)
    if first_column:
        ax.set_ylabel("y [m]", fontsize=6, labelpad=1)
    if last_row:
        ax.set_xlabel("x [m]", fontsize=6, labelpad=1)


def row_label(ax, text: str) -> None:
    """A row's label, left of its first panel."""
    ax.annotate(text, xy=(0, 0.5), xycoords="axes fraction", xytext=(-32, 0),
                textcoords="offset points", ha="right", va="center", fontsize=7)  # fmt: skip


@styled
def trajectory_examples(splits: dict, channels, examples: int, seed: int):
    """Figure 1: ``examples`` random trajectories of each split (a row each), one panel each, on
    one scale."""
    rng = np.random.default_rng(seed)
    spatial = spatial_channels(channels)
    names = ", ".join(channels[i] for i in spatial)
    title = f"{examples} random trajectories per split: the end-effector path ({names})"
    fig, (axes,) = panel_grids([(title, len(splits), len(spatial))], examples)
    chosen = {split: np.sort(rng.choice(len(data), examples, replace=False))
              for split, data in splits.items()}  # fmt: skip
    paths = {split: [np.asarray(data[i])[:, spatial] for i in chosen[split]]
             for split, data in splits.items()}  # fmt: skip
    limits = common_limits(p for split_paths in paths.values() for p in split_paths)
    for r, (row, split) in enumerate(zip(axes, splits, strict=True)):
        for c, (ax, index, path) in enumerate(zip(row, chosen[split], paths[split], strict=True)):
            path_panel(ax, path, limits, first_column=c == 0, last_row=r == len(axes) - 1)
            ax.set_title(f"#{index}", fontsize=6, pad=2)
        row_label(row[0], split)
    return fig


@styled
def arm_pose(q, link_lengths):
    """Figure 2: the arm at joint angles ``q`` = (q1, q2, q3), in 3D and in its vertical plane."""
    points = joint_positions(*q, link_lengths)
    rho = np.hypot(points[:, 0], points[:, 1])
    names = ["base (q1 pan, q2 tilt)", "elbow (q3)", "end effector"]
    fig = plt.figure(figsize=(9, 4.2))
    ax3d = fig.add_subplot(1, 2, 1, projection="3d")
    ax3d.plot(*points.T, color="0.2", linewidth=3)
    ax3d.scatter(*points.T, s=60, c=["0.2", "tab:blue", END], depthshade=False, zorder=3)
    for point, name in zip(points, names, strict=True):
        ax3d.text(*point, f"  {name}", fontsize=7)
    reach = sum(link_lengths)
    ax3d.set(
        xlim=(-reach, reach),
        ylim=(-reach, reach),
        zlim=(-reach, reach),
        xlabel="x [m]",
        ylabel="y [m]",
        zlabel="z [m]",
        title="3D view",
    )
    ax = fig.add_subplot(1, 2, 2)
    ax.plot(rho, points[:, 2], color="0.2", linewidth=3)
    ax.scatter(rho, points[:, 2], s=60, c=["0.2", "tab:blue", END], zorder=3)
    for r, z, name in zip(rho, points[:, 2], names, strict=True):
        ax.annotate(name, (r, z), textcoords="offset points", xytext=(6, 4), fontsize=7)
    ax.axhline(0, color="0.7", linewidth=0.8)
    ax.set(
        xlim=(-0.1, reach + 0.2),
        ylim=(-reach, reach),
        aspect="equal",
        xlabel="rho = sqrt(x² + y²) [m]",
        ylabel="z [m]",
        title="vertical plane of the arm",
    )
    fig.suptitle(
        f"3-DoF arm at q = ({q[0]:.2f}, {q[1]:.2f}, {q[2]:.2f}) rad, "
        f"l1 = {link_lengths[0]} m, l2 = {link_lengths[1]} m"
    )
    return fig


@styled
def correlation_matrices(matrices: dict, factor_names, title: str = ""):
    """Figure 3: |correlation| matrices (factors x latents), one panel each, one colour scale."""
    if not matrices:
        return message([title, "no completed run: no correlation matrix to draw"])
    fig, axes = plt.subplots(
        1,
        len(matrices),
        figsize=(3.3 * len(matrices) + 0.8, 4.0),
        squeeze=False,
        layout="constrained",
    )
    for i, (ax, (label, matrix)) in enumerate(zip(axes[0], matrices.items(), strict=True)):
        sns.heatmap(
            matrix,
            ax=ax,
            vmin=0,
            vmax=1,
            cmap="viridis",
            square=True,
            cbar=i == len(matrices) - 1,
            cbar_kws={"label": "|Pearson r|", "shrink": 0.8},
            xticklabels=[str(j + 1) for j in range(matrix.shape[1])],
            yticklabels=list(factor_names) if i == 0 else False,
        )
        ax.set_title(label, fontsize=8)
        ax.set_xlabel("latent")
        ax.tick_params(labelsize=5)
    if title:
        fig.suptitle(title)
    return fig


def _hyper_axis(ax, axis: str, values) -> None:
    """Log scale for a hyper-parameter; symmetric-log when it includes 0 (e.g. gamma = 0)."""
    values = np.asarray(values, dtype=float)
    positive = values[values > 0]
    setter = ax.set_xscale if axis == "x" else ax.set_yscale
    if (values == 0).any() and positive.size:
        setter("symlog", linthresh=positive.min())
        (ax.set_xlim if axis == "x" else ax.set_ylim)(-0.5 * positive.min(), None)
    elif positive.size:
        setter("log")
    (ax.xaxis if axis == "x" else ax.yaxis).set_minor_formatter(NullFormatter())


SWEEP_PAIRS = (("recon_mae", "mean_corr"), ("recon_mae", "kl_latent"), ("mean_corr", "kl_latent"))
HYPER_TARGETS = ("kl_latent", "recon_mae", "decorrelation")


@styled
def sweep_scatter(sweeps: dict, title: str = ""):
    """Figure 4: per family (a row each; ``sweeps[family]`` its configurations) its sweep: MAE vs
    mean corr, MAE vs KL, mean corr vs KL, then each hyper-parameter that varies in the family
    (log axis) against KL, MAE and decorrelation."""
    if not sweeps:
        return message([title, "no family with two or more completed configurations to draw"])
    rows = [
        (family, data, [h for h in ("beta", "gamma") if data[h].nunique() > 1])
        for family, data in sweeps.items()
    ]
    columns = len(SWEEP_PAIRS) + len(HYPER_TARGETS) * max(len(v) for _, _, v in rows)
    fig, axes = plt.subplots(
        len(rows),
        columns,
        figsize=(2.4 * columns, 2.4 * len(rows)),
        squeeze=False,
        layout="constrained",
    )
    for ax_row, (family, data, varying) in zip(axes, rows, strict=True):
        hue = varying[-1] if varying else None
        if hue:  # a categorical colour per value: the values are log-spaced
            order = [f"{v:g}" for v in sorted(data[hue].unique())]
            data = data.assign(**{f"{hue} ": data[hue].map("{:g}".format)})
        panels = [(x, y, False) for x, y in SWEEP_PAIRS]
        panels += [(h, target, True) for h in varying for target in HYPER_TARGETS]
        for ax, (x, y, hyper) in zip(ax_row, panels, strict=False):  # spare axes are hidden below
            colour = (
                {"hue": f"{hue} ", "hue_order": order, "palette": "viridis"}
                if hue and not hyper
                else {}
            )
            sns.scatterplot(
                data=data, x=x, y=y, ax=ax, s=25, legend=bool(colour) and ax is ax_row[0], **colour
            )
            if hyper:
                _hyper_axis(ax, "x", data[x])
            ax.tick_params(labelsize=6)
        for ax in ax_row[len(panels) :]:
            ax.axis("off")
        ax_row[0].set_title(family, loc="left", fontsize=9, fontweight="bold")
    if title:
        fig.suptitle(title)
    return fig


@styled
def traversals(blocks: dict, values):
    """Figure 5: one block per variant; in it a row per latent with its decoded end-effector paths
    at each value (left to right), start green and end red, all on one scale per block.

    ``blocks[title] = (paths, scores)`` with ``paths[latent]`` (V, T, C) in metres and
    ``scores[latent]`` that latent's traversal score.
    """
    layout = [(title, len(paths), next(iter(paths.values())).shape[-1])
              for title, (paths, _) in blocks.items()]  # fmt: skip
    fig, grids = panel_grids(layout, len(values))
    for axes, (paths, scores) in zip(grids, blocks.values(), strict=True):
        limits = common_limits(p for latent_paths in paths.values() for p in latent_paths)
        for r, (row, (latent, latent_paths)) in enumerate(zip(axes, paths.items(), strict=True)):
            for c, (ax, value, path) in enumerate(zip(row, values, latent_paths, strict=True)):
                path_panel(ax, path, limits, first_column=c == 0, last_row=r == len(axes) - 1)
                ax.set_title(f"z{latent + 1} = {value:.2g}", fontsize=6, pad=2)
            row_label(row[0], f"latent {latent + 1}\ns = {scores[latent]:.3f}")
    return fig


@styled
def training_curves(histories: dict, title: str = ""):
    """Loss terms per epoch of several runs: train solid, test dashed; one panel per term."""
    fig, axes = plt.subplots(1, len(TERMS), figsize=(3.4 * len(TERMS), 3.2), layout="constrained")
    palette = sns.color_palette("tab10", len(histories))
    for color, (label, history) in zip(palette, histories.items(), strict=True):
        for ax, term in zip(axes, TERMS, strict=True):
            ax.plot(history["epoch"], history[f"train_{term}"], color=color, label=label)
            ax.plot(history["epoch"], history[f"test_{term}"], color=color, linestyle="--")
    for ax, term in zip(axes, TERMS, strict=True):
        ax.set(title=term, xlabel="epoch", yscale="symlog" if term != "total" else "log")
    axes[0].legend(fontsize=6, title="solid: train, dashed: test", title_fontsize=6)
    if title:
        fig.suptitle(title)
    return fig


CURVE_METRICS = ("recon_mae", "kl_latent", "mean_corr", "active_units")
CURVE_UNITS = {"recon_mae": "Recon. MAE (normalised)", "kl_latent": "Latent KL (nats)",
               "mean_corr": "Mean corr. (|r|)", "active_units": "Active units"}  # fmt: skip


@styled
def metric_curves(curves: dict, title: str = ""):
    """Metrics against epoch for several runs, one panel per metric: whether a number has
    converged at this scale. ``curves`` maps a label to the run's rows (epoch, metrics); a label
    of a model without any completed epoch is left out by the caller."""
    fig, axes = plt.subplots(
        1, len(CURVE_METRICS), figsize=(7.0, 2.4), layout="constrained", sharex=True
    )
    palette = sns.color_palette("colorblind", len(curves))
    markers = "osD^vP*Xh<>"
    epochs = sorted({int(e) for rows in curves.values() for e in rows["epoch"]})
    for i, (label, rows) in enumerate(curves.items()):
        rows = rows.sort_values("epoch")
        for ax, metric in zip(axes, CURVE_METRICS, strict=True):
            ax.plot(rows["epoch"], rows[metric], color=palette[i], marker=markers[i % 11],
                    markersize=3, linewidth=1, label=label)  # fmt: skip
    for ax, metric in zip(axes, CURVE_METRICS, strict=True):
        ax.set_xscale("log", base=2)
        ax.set_xticks(epochs, [str(e) for e in epochs])
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set(xlabel="epoch", ylabel=CURVE_UNITS[metric])
        ax.tick_params(labelsize=6)
        ax.xaxis.label.set_size(7)
        ax.yaxis.label.set_size(7)
    axes[-1].yaxis.set_major_locator(MaxNLocator(integer=True))
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center",
               ncols=min(len(curves), 3), fontsize=6, frameon=False)  # fmt: skip
    if title:
        fig.suptitle(title, fontsize=8)
    return fig


@styled
def sensitivity_ratios(long, title: str = ""):
    """The sensitivity study: per Table 1 metric (a panel), the ratio run / paper of each of the
    paper's configurations (a marker each) in every setting (the x axis, the baseline first); the
    paper is the line at 1."""
    settings = list(dict.fromkeys(long["setting"]))
    labels = list(dict.fromkeys(long["label"]))
    palette = sns.color_palette("colorblind", len(labels))
    markers = "osD^vP*Xh<>"
    metrics = list(dict.fromkeys(long["metric"]))
    fig, axes = plt.subplots(1, len(metrics), figsize=(7.0, 3.2), layout="constrained", sharey=True)
    axes = np.atleast_1d(axes)
    offsets = np.linspace(-0.3, 0.3, len(labels))
    for ax, metric in zip(axes, metrics, strict=True):
        rows = long[long["metric"] == metric]
        for i, label in enumerate(labels):
            mine = rows[rows["label"] == label]
            x = [settings.index(s) + offsets[i] for s in mine["setting"]]
            ax.scatter(x, mine["ratio"], color=palette[i], marker=markers[i % 11], s=14,
                       label=label, zorder=3)  # fmt: skip
        ax.axhline(1.0, color="0.3", linewidth=0.8, zorder=2)
        ax.set_yscale("log")
        ax.set_xticks(range(len(settings)), settings, rotation=60, ha="right", fontsize=6)
        ax.set_xlim(-0.6, len(settings) - 0.4)
        ax.set_title(CURVE_UNITS[metric], fontsize=7)
        ax.tick_params(axis="y", labelsize=6)
    axes[0].set_ylabel("run / paper (log scale; 1: the paper's value)", fontsize=7)
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center",
               ncols=min(len(labels), 4), fontsize=6, frameon=False)  # fmt: skip
    if title:
        fig.suptitle(title, fontsize=8)
    return fig
