"""The paper's findings as claims (docs/method.md §7), each judged on a run against its seed
spread (the table ``claims_<variant>``).

A claim is data: what it says, the metric whose seed spread is its yardstick, and how it is
measured on the run's trained configurations (summarised over seeds): a margin that is positive
where the run agrees and the configurations it compared, or why the run cannot test it. One
function judges any claim.
"""

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..study import model_name
from .render import cell, latex_table, stamp_config, tex, write_table
from .summary import best, by_configuration, members, of_the_paper

BEST_MEAN_CORR = 0.64  # the paper's best mean correlation (its beta-Decorr VAE and its AE)
ABOUT = 0.05  # "about 0.64": within this of it
BARELY = 0.10  # "barely moves": by less than this fraction
RESOLVE = 2.0  # a margin counts where it exceeds this many seed standard deviations

# What a claim measures on the trained configurations: what it read, the margin and the models
# it compared, or why the run cannot test it
Reading = tuple[str, float, tuple[str, ...]]
Measure = Callable[[pd.DataFrame], Reading | str]


@dataclass(frozen=True)
class Claim:
    id: str  # its letter and gist: the table's first column
    statement: str
    metric: str  # whose seed spread is the margin's yardstick
    measure: Measure


def along_beta(metric: str, falls: bool) -> Measure:
    """``metric`` from the smallest beta of the beta-VAE family to its largest: the margin is
    its fall (``falls``) or its rise."""

    def measure(trained: pd.DataFrame) -> Reading | str:
        beta_vae = members(trained, "beta-VAE").sort_values("beta")
        if len(beta_vae) < 2:
            return "fewer than two beta-VAE configurations"
        low, high = beta_vae.iloc[0], beta_vae.iloc[-1]
        steps = f"beta {low['beta']:g} -> {high['beta']:g}"
        margin = low[metric] - high[metric] if falls else high[metric] - low[metric]
        measured = f"{low[metric]:.3g} -> {high[metric]:.3g} ({steps})"
        return measured, margin, (low["model"], high["model"])

    return measure


def gamma_barely_moves_mae(trained: pd.DataFrame) -> Reading | str:
    """``BARELY`` of the MAE at (1, 0) less the largest change of the MAE over the Decorr VAE's
    gammas."""
    decorr = members(trained, "Decorr VAE")
    gamma0 = trained[trained["model"] == model_name(1.0, 0.0)]
    if not (len(gamma0) and len(decorr) > 1):
        return "no Decorr VAE sweep at beta 1"
    base = gamma0["recon_mae"].iloc[0]
    moved = (decorr["recon_mae"] - base).abs().max()
    models = (gamma0["model"].iloc[0], *decorr["model"])
    return f"largest change {moved:.3g} of {base:.3g}", BARELY * base - moved, models


def ae_lowest_mae(trained: pd.DataFrame) -> Reading | str:
    """The lowest MAE of any VAE configuration less the AE's."""
    ae, vaes = trained[trained["model"] == "ae"], trained[trained["model"] != "ae"]
    if not (len(ae) and len(vaes)):
        return "no AE or no VAE completed"
    lowest = vaes.loc[vaes["recon_mae"].idxmin()]
    measured = (
        f"AE {ae['recon_mae'].iloc[0]:.3g}, best VAE {lowest['recon_mae']:.3g} ({lowest['model']})"
    )
    return measured, lowest["recon_mae"] - ae["recon_mae"].iloc[0], ("ae", lowest["model"])


def decorr_above_beta_vae(trained: pd.DataFrame) -> Reading | str:
    """The best beta-Decorr VAE's mean correlation less the best beta-VAE's."""
    decorrelated = best(trained, "beta-Decorr VAE", "mean_corr")
    plain = best(trained, "beta-VAE", "mean_corr")
    if decorrelated is None or plain is None:
        return "no completed beta-VAE or beta-Decorr VAE"
    measured = (
        f"{decorrelated['mean_corr']:.3f} ({decorrelated['model']}) against "
        f"{plain['mean_corr']:.3f} ({plain['model']})"
    )
    margin = decorrelated["mean_corr"] - plain["mean_corr"]
    return measured, margin, (decorrelated["model"], plain["model"])


def best_near_paper(metric: str) -> Measure:
    """``ABOUT`` less the distance of the best ``metric`` of any trained model to the paper's
    best mean correlation."""

    def measure(trained: pd.DataFrame) -> Reading | str:
        if not (len(trained) and trained[metric].notna().any()):
            return "no completed run"
        top = trained.loc[trained[metric].idxmax()]
        margin = ABOUT - abs(top[metric] - BEST_MEAN_CORR)
        return f"{top[metric]:.3f} ({top['model']})", margin, (top["model"],)

    return measure


CLAIMS = (
    Claim(
        "a: KL falls with beta",
        "latent KL falls as beta grows (beta-VAE)",
        "kl_latent",
        along_beta("kl_latent", falls=True),
    ),
    Claim(
        "a: MAE rises with beta",
        "reconstruction MAE rises as beta grows (beta-VAE)",
        "recon_mae",
        along_beta("recon_mae", falls=False),
    ),
    Claim(
        "b: gamma barely moves MAE",
        f"at beta 1, no gamma moves the MAE by {BARELY:.0%} of its gamma-0 value or more",
        "recon_mae",
        gamma_barely_moves_mae,
    ),
    Claim(
        "c: AE lowest MAE",
        "the AE has the lowest reconstruction MAE",
        "recon_mae",
        ae_lowest_mae,
    ),
    Claim(
        "d: beta-Decorr above beta-VAE",
        "the best beta-Decorr VAE has a higher mean correlation than the best beta-VAE",
        "mean_corr",
        decorr_above_beta_vae,
    ),
    *(
        Claim(
            f"e: best mean corr about 0.64 ({reading})",
            f"the best mean correlation ({reading}) is within {ABOUT} of {BEST_MEAN_CORR}",
            metric,
            best_near_paper(metric),
        )
        for metric, reading in (("mean_corr", "matched"), ("probe_corr", "probe"))
    ),
)


def seed_spread(summary: pd.DataFrame, metric: str, compared: tuple[str, ...] = ()) -> float:
    """The yardstick of a margin: the largest standard deviation over seeds of ``metric`` among
    the ``compared`` configurations run with several seeds, or where none of them was (or none
    is named: the grid's yardstick), among all that were (NaN if none was). A margin is judged by
    the noise of what it compares, not by that of the noisiest configuration of the grid."""
    seeded = summary[(summary["seeds"] > 1) & summary[f"{metric}_std"].notna()]
    own = seeded[seeded["model"].isin(compared)]
    spreads = (own if len(own) else seeded)[f"{metric}_std"]
    return float(spreads.max()) if len(spreads) else np.nan


VERDICTS = ("holds", "fails", "not resolved", "not evaluable")  # a claim's, in this order


def verdict(margin: float, spread: float) -> str:
    """ "holds" where the margin exceeds RESOLVE seed standard deviations, "fails" where it falls
    short by as much, else "not resolved" (always, without a measured spread); "not evaluable"
    where the run has no margin (a configuration it did not train)."""
    holds, fails, unresolved, unevaluable = VERDICTS
    if np.isnan(margin):
        return unevaluable
    if np.isnan(spread) or abs(margin) <= RESOLVE * spread:
        return unresolved
    return holds if margin > 0 else fails


def judge(claim: Claim, trained: pd.DataFrame) -> dict:
    """A claim's row: what was measured (or why it could not be), its margin, the seed spread it
    is judged against, and the verdict; beside them the grid's yardstick (the largest spread of
    any configuration) and the verdict by it, which says where the verdict rests on the choice."""
    result = claim.measure(trained)
    measured, margin, compared = (result, np.nan, ()) if isinstance(result, str) else result
    spread, grid = seed_spread(trained, claim.metric, compared), seed_spread(trained, claim.metric)
    return {
        "claim": claim.id,
        "statement": claim.statement,
        "measured": measured,
        "margin": margin,
        "spread": spread,
        "verdict": verdict(margin, spread),
        "grid_spread": grid,
        "grid_verdict": verdict(margin, grid),
    }


def verdict_text(row: pd.Series) -> str:
    """The verdict, and where the grid's yardstick reads otherwise, what it reads (fragile)."""
    if row["verdict"] == row["grid_verdict"]:
        return str(row["verdict"])
    return f"{row['verdict']} (fragile: {row['grid_verdict']} by the grid's largest spread)"


def claims(runs: pd.DataFrame, variant: str) -> pd.DataFrame:
    """Every claim of ``CLAIMS`` judged on the variant's configurations of the paper's families
    (a claim on "the best VAE" is on the paper's VAEs, not the field's beta-TCVAE)."""
    summary = by_configuration(runs[runs["variant"] == variant])
    return pd.DataFrame([judge(claim, of_the_paper(summary)) for claim in CLAIMS])


def formatted_claims(table: pd.DataFrame, latex: bool = False) -> pd.DataFrame:
    """The claims as strings (LaTeX-safe where ``latex``)."""
    text = tex if latex else str
    return pd.DataFrame(
        {
            "Claim": table["claim"].map(text),
            "Statement": table["statement"].map(text),
            "Measured": table["measured"].map(text),
            "Margin": [cell(m, np.nan, False, latex, ".3g") for m in table["margin"]],
            "Seed spread": [cell(s, np.nan, False, latex, ".3g") for s in table["spread"]],
            "Verdict": [text(verdict_text(row)) for _, row in table.iterrows()],
        }
    )


def write_claims(runs: pd.DataFrame, variant: str, stem: Path | str) -> pd.DataFrame:
    """The claims judged on one variant as ``stem``.csv, .md, .tex and .html, the config's name
    in each; returns them."""
    table = claims(runs, variant)
    config_name = stamp_config(table, runs)
    caption = (
        f"The paper's findings on this run ({variant} variant, config {config_name}): a claim "
        f"holds or fails where its margin exceeds {RESOLVE:g} seed standard deviations of the "
        "configurations it compares, else it is not resolved; fragile where the largest spread "
        "of any configuration reads otherwise."
    )
    latex = latex_table(formatted_claims(table, latex=True), tex(caption))
    write_table(stem, table, formatted_claims(table), caption, latex)
    return table
