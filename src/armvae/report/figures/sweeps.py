"""Figure 4: one family's sweep, a point per configuration: its metrics against each other,
then each hyper-parameter it varies against the latent KL, the MAE and the decorrelation, beside
the baselines' lines; every family's figure on the same metric ranges (sweep_limits)."""

from collections.abc import Iterable

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import seaborn as sns
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import MaxNLocator, NullFormatter
from matplotlib.typing import LineStyleType

from ...families import HYPER_NAMES
from .style import AXIS_LABELS, MARKERS, WIDTHS, foot_legend, message, styled

NAME = "sweeps"
FILE = "fig4_sweeps_{variant}_{family}"  # a figure per family: armvae.layout.family_slug
SWEEP_PAIRS = (("recon_mae", "mean_corr"), ("recon_mae", "kl_latent"), ("mean_corr", "kl_latent"))
HYPER_TARGETS = ("kl_latent", "recon_mae", "decorrelation")
# the baselines: colour and line style
REFERENCE_STYLES: dict[str, tuple[str, LineStyleType]] = {
    "AE": ("0.2", ":"),
    "VAE": ("0.2", "--"),  # grey as the AE's: colour is a hyper-parameter's
}
# colour by a hyper-parameter (the paper's gamma, else the flare of beta); the first
# hyper-parameter's marker (style.MARKERS) where two vary
HUE_PALETTES = {"gamma": "viridis"}
HUE_PALETTE = "flare"


@styled
def draw(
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
        figsize=(WIDTHS["page"], 1.95 * len(rows) + 0.9),
        squeeze=False,
        layout="constrained",
    )
    for ax_row, h in zip(axes, rows, strict=True):
        for ax, (x, y) in zip(ax_row, sweep_panels(h), strict=True):
            sweep_panel(ax, data, x, y, hue, varying, baselines, limits or {})
    sweep_legend(fig, data, hue, varying, baselines)
    fig.suptitle(heading, fontsize=9)
    return fig


def hyper_axis(ax: Axes, axis: str, values: Iterable[float]) -> None:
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
        hyper_axis(ax, "x", data[x])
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
