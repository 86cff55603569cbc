"""The one style of every figure of the study, and what all of them share: their widths and
smallest text, how a figure is saved, its legend and notes, the labels of its axes.

Every figure is drawn in one style (seaborn's "paper" context on "whitegrid"), applied inside the
figures' draw functions only (``styled``): importing a figure changes nobody's matplotlib
settings.
"""

import functools
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import ParamSpec, TypeVar

import matplotlib as mpl
import matplotlib.pyplot as plt
import seaborn as sns
from cycler import cycler
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import LogFormatter

from ...evaluate import catalogue
from ...families import HYPER_NAMES
from ...files import replacing

# What sns.set_theme(context="paper", style="whitegrid") would set globally
STYLE = {
    **sns.axes_style("whitegrid"),
    **sns.plotting_context("paper"),
    "axes.prop_cycle": cycler(color=sns.color_palette("deep")),
    "pdf.fonttype": 42,  # TrueType in the PDFs: publishers refuse matplotlib's Type 3 fonts
    "ps.fonttype": 42,
}
# one per labelled run, configuration or study, in turn; figure 4's first hyper-parameter's
MARKERS = "osD^vPX*"
# Every metric's axis label, with its unit (armvae.evaluate.catalogue), and each family's
# hyper-parameters (armvae.families), in every figure
AXIS_LABELS = {**catalogue.AXIS_LABELS, **{h: h for h in HYPER_NAMES}}
CURVE_LEGEND = "family (beta, gamma)"  # what the workflow's labels of selected models say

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


# The width of every figure, in inches: a paper prints figures 1, 2, 3 and 5 at the config's
# figures.width, a column or a page of a two-column paper, every other at a page's; its
# smallest text, in points, is SMALLEST at either width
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


def wrapped_label(label: str, width: float) -> str:
    """A panel's label, each line wrapped between its parts to ``width`` inches: between the
    names of the families that share the panel (" = "), else at its commas."""
    lines = label.splitlines()
    return "\n".join(
        fitted(line.split(sep), width, SMALLEST, sep)
        for line in lines
        for sep in [" = " if " = " in line else ", "]
    )


def empty_panels(fig: Figure) -> list[str]:
    """The panels of ``fig`` that are shown with their axes yet draw nothing of the data: no
    line in data coordinates (a reference line across the panel, axhline's, is not data), no
    points, image, patch or text. Each named by its title or axis label, else its place."""
    empty = []
    for k, ax in enumerate(fig.axes):
        lines = [line for line in ax.get_lines() if line.get_transform() is ax.transData]
        if (
            ax.get_visible()
            and ax.axison
            and not (lines or ax.collections or ax.images or ax.patches or ax.texts)
        ):
            empty.append(ax.get_title() or ax.get_ylabel() or f"panel {k + 1}")
    return empty


@styled  # matplotlib makes some artists (ticks) only when it draws: in the style too
def save_figure(
    fig: Figure, stem: Path | str | None, formats: Sequence[str] = ("png", "pdf")
) -> list[Path]:
    """Save ``fig`` as ``stem.<format>`` for each format, each written whole then renamed;
    cropped to what is drawn, except a figure drawn to its size (at_size), saved as it is.
    Nothing is saved where ``stem`` is None (a notebook run by hand: armvae.layout.output_stem).
    The files carry no date, so that the same figure is the same bytes. A figure with a panel
    that draws nothing is refused (empty_panels): an empty frame shows nothing; draw a message
    saying what is missing instead."""
    empty = empty_panels(fig)
    if empty:
        raise ValueError(f"{stem}: nothing drawn in {', '.join(empty)}: a message says why")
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


class PlainLogFormatter(LogFormatter):
    """LogFormatter's choice of which ticks to label, each written plainly (0.6, 20, 300)
    rather than as 6e-01 or a power of ten, so that one axis reads in one notation."""

    def _num_to_string(self, x: float, vmin: float, vmax: float) -> str:
        return f"{x:g}"


def plain_log_y(ax: Axes) -> None:
    """A log y axis whose ticks read plainly (PlainLogFormatter), labelled inside a decade too:
    a loss or an MAE spans less than a decade or two, where the decades alone say little."""
    ax.set_yscale("log")
    ax.yaxis.set_major_formatter(PlainLogFormatter())
    ax.yaxis.set_minor_formatter(PlainLogFormatter(labelOnlyBase=False, minor_thresholds=(2, 1)))
