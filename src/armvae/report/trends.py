"""The trends of the budget curves (docs/method.md §7) and the verdicts they give.

A trend is fitted per seed, on a scale that keeps the metric in its range (``SCALES``): log for the
MAE and the KL (a power law), Fisher z for the correlations (a line there stays inside [-1, 1]);
the active units, a count, get none. It is fitted on two windows, the largest ``FIT_POINTS``
budgets and every budget, and a verdict that differs between them says so. The interval at the
paper's budget adds the spread of the per-seed trends to the fits' prediction intervals; with one
seed it is never narrower than ``RESOLVE`` times the default study's seed spread.
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import stats

from .claims import RESOLVE

PAPER_BUDGET = 700_000 * 100  # the paper: 700,000 training trajectories, 100 epochs
Scale = tuple[Callable[[np.ndarray], np.ndarray], Callable[[np.ndarray], np.ndarray]]
# The scale each trend is fitted on (there, and back): a metric without one gets no trend
SCALES: dict[str, Scale] = {
    "recon_mae": (np.log, np.exp),
    "kl_latent": (np.log, np.exp),
    "mean_corr": (np.arctanh, np.tanh),
    "probe_corr": (np.arctanh, np.tanh),
    "mean_corr_active": (np.arctanh, np.tanh),
}
FIT_POINTS = 5  # the "largest" window: this many largest budgets
WINDOWS = ("largest", "all")  # the two fit windows every verdict is computed on
WINDOW_TEXT = {"largest": f"{FIT_POINTS} largest budgets", "all": "every budget"}
REACH = 100  # a trend extrapolates at most this factor beyond its largest budget
LEVEL = 0.95  # of the prediction interval


def budget_text(value: float) -> str:
    """A budget of trajectories seen as the verdicts and the prose say it: ``7e6``, ``2.1e6``,
    ``1.12e5`` (three significant digits, no padding)."""
    mantissa, exponent = f"{value:.2e}".split("e")
    return f"{mantissa.rstrip('0').rstrip('.')}e{int(exponent)}"


def usable(values: np.ndarray, forward: Callable) -> np.ndarray:
    """Which values a scale can take: positive for the log, inside (-1, 1) for Fisher z."""
    inside = values > 0 if forward is np.log else np.abs(values) < 1
    return np.isfinite(values) & inside


def in_range(values: np.ndarray, metric: str) -> np.ndarray:
    """Which values the metric's fit scale can take."""
    return usable(values, SCALES[metric][0])


@dataclass(frozen=True)
class Fit:
    """One seed's trend on the fit scale: its value at the paper's budget, the half width of its
    prediction interval there, its slope per decade of budget, and its points."""

    centre: float
    half: float
    slope: float
    points: int


def fit(seen: np.ndarray, values: np.ndarray, metric: str, window: str) -> Fit | None:
    """One seed's trend over the ``window``'s points (the ``FIT_POINTS`` largest budgets, or
    every budget), extrapolated to PAPER_BUDGET; None for a metric without a scale, with fewer
    than three points in range (no residual to size an interval), or points that stop more than
    ``REACH`` times below the paper's budget (an interval so far out says nothing)."""
    if metric not in SCALES:
        return None
    keep = in_range(values, metric)
    seen, values = seen[keep], values[keep]
    if not len(seen) or seen.max() * REACH < PAPER_BUDGET:
        return None
    if window == "largest":
        chosen = np.isin(seen, np.sort(np.unique(seen))[-FIT_POINTS:])
        seen, values = seen[chosen], values[chosen]
    x, y = np.log10(seen), SCALES[metric][0](values)
    if len(x) < 3 or np.ptp(x) == 0:
        return None
    slope, intercept = np.polyfit(x, y, 1)
    residual = y - (intercept + slope * x)
    s = np.sqrt(residual @ residual / (len(x) - 2))
    x0 = np.log10(PAPER_BUDGET)
    spread = s * np.sqrt(1 + 1 / len(x) + (x0 - x.mean()) ** 2 / ((x - x.mean()) ** 2).sum())
    half = stats.t.ppf(0.5 + LEVEL / 2, len(x) - 2) * spread
    return Fit(float(intercept + slope * x0), float(half), float(slope), len(x))


@dataclass(frozen=True)
class Trend:
    """A metric's trend over seeds and its value at the paper's budget with an interval."""

    slope: float  # per decade of budget, on the fit scale, the mean over seeds
    at_paper: float
    low: float
    high: float
    points: int  # per seed
    seeds: int


def combine(fits: list[Fit], metric: str, floor: float = np.nan) -> Trend | None:
    """The seeds' trends as one: their mean at the paper's budget, with a half width whose
    square is the fits' mean squared half width plus the squared spread of the seeds' values
    (Student's t over seeds); one seed's is at least ``RESOLVE x floor``, the seed spread
    measured elsewhere."""
    if not fits:
        return None
    centres = np.array([f.centre for f in fits])
    halves = np.array([f.half for f in fits])
    centre = centres.mean()
    if len(fits) > 1:
        between = stats.t.ppf(0.5 + LEVEL / 2, len(fits) - 1) * centres.std(ddof=1)
        half = np.sqrt((halves**2).mean() + between**2)
    else:
        half = max(halves[0], RESOLVE * floor) if np.isfinite(floor) else halves[0]
    back = SCALES[metric][1]
    return Trend(
        float(np.mean([f.slope for f in fits])),
        float(back(centre)),
        float(back(centre - half)),
        float(back(centre + half)),
        int(np.mean([f.points for f in fits])),
        len(fits),
    )


def seed_trend(group: pd.DataFrame, metric: str, window: str, floor: float) -> Trend | None:
    """The trend of one configuration's points (every study, every seed): a fit per seed."""
    fits = []
    for _, seed in group.groupby("seed", sort=True):
        one = fit(seed["seen"].to_numpy(float), seed[metric].to_numpy(float), metric, window)
        if one is not None:
            fits.append(one)
    return combine(fits, metric, floor)


def direction(seen: np.ndarray, values: np.ndarray, metric: str) -> int:
    """Which way the budget moves the metric: the sign of its slope over every point on the fit
    scale where that slope is resolved (its 95 % interval excludes 0), else 0: a flat metric
    has no direction, and noise gives it none."""
    keep = in_range(values, metric) if metric in SCALES else np.isfinite(values)
    forward = SCALES[metric][0] if metric in SCALES else (lambda v: v)
    x, y = np.log10(seen[keep]), forward(values[keep])
    if len(x) < 3 or np.ptp(x) == 0:
        return 0
    result = stats.linregress(x, y)
    resolved = abs(result.slope) > stats.t.ppf(0.5 + LEVEL / 2, len(x) - 2) * result.stderr
    return int(np.sign(result.slope)) if resolved else 0


def measured_verdict(
    paper: float, seen: np.ndarray, values: np.ndarray, metric: str, spread: float
) -> str | None:
    """What the measured points alone say: "matched at B" where every value at the largest
    budget B lies within RESOLVE seed spreads of the paper's (on the fit scale); "passed at B"
    where, from budget B on, every value lies beyond the paper's in the direction the budget
    moves the metric (more budget takes it further); else None."""
    forward = SCALES[metric][0] if metric in SCALES else (lambda v: v)
    largest = seen.max()
    last = values[seen == largest]
    off = np.abs(forward(last) - forward(np.array([paper])))
    if np.isfinite(spread) and (off <= RESOLVE * spread).all():
        return f"matched at {budget_text(largest)}"
    way = direction(seen, values, metric)
    if way == 0:
        return None
    beyond = way * (values - paper) >= 0
    budgets = np.sort(np.unique(seen))
    passed = [b for b in budgets if beyond[seen >= b].all()]
    return f"passed at {budget_text(passed[0])}" if passed else None


def trend_verdict(paper: float, measured: float, fitted: Trend | None) -> str:
    """What a trend says at the paper's budget: it "closes by" it where the paper's value lies in
    the interval and the largest budget's mean does not (the trend carries it there), it "does not
    close by" it where the interval excludes the paper's value, "not resolved" where the interval
    holds both, or without a trend."""
    if fitted is None:
        return "not resolved"
    at = budget_text(PAPER_BUDGET)
    if not fitted.low <= paper <= fitted.high:
        return f"does not close by {at}"
    return "not resolved" if fitted.low <= measured <= fitted.high else f"closes by {at}"


def verdict(
    paper: float,
    seen: np.ndarray,
    values: np.ndarray,
    metric: str,
    spread: float,
    fitted: dict[str, Trend | None],
) -> str:
    """A configuration's verdict on one metric (docs/method.md §7): the measured points' where
    they decide it, else the trends', "fragile: ..." where the two fit windows disagree."""
    if pd.isna(paper):
        return "no paper value"
    measured = measured_verdict(paper, seen, values, metric, spread)
    if measured is not None:
        return measured
    mean_at_largest = float(values[seen == seen.max()].mean())
    said = {w: trend_verdict(paper, mean_at_largest, fitted[w]) for w in WINDOWS}
    if len(set(said.values())) == 1:
        return said[WINDOWS[0]]
    return "fragile: " + ", ".join(f"{said[w]} ({WINDOW_TEXT[w]})" for w in WINDOWS)
