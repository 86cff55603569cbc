"""The published study side by side with a run (docs/method.md §7): its Table 1 at the paper's
configurations, and the paper's findings as claims, each judged against the run's seed spread.

The paper's values are on its 2D data; they are compared with every variant of the run.
"""

from pathlib import Path

import numpy as np
import pandas as pd

from .results import (
    LABELS,
    TABLE_METRICS,
    best,
    by_configuration,
    cell,
    html_table,
    markdown_table,
    members,
    number,
    tex,
    write_formats,
)
from .study import model_name
from .table import REFERENCE_FAMILY

PAPER_TABLE = Path(__file__).with_name("paper_table1.csv")
# The run's metrics compared with a column of the paper's Table 1: the mean correlation in both
# readings (the matched latents', the linear probe's) against the paper's one "Mean corr."
COMPARED = {**{m: m for m in TABLE_METRICS}, "probe_corr": "mean_corr"}
BEST_MEAN_CORR = 0.64  # the paper's best mean correlation (its beta-Decorr VAE and its AE)
ABOUT = 0.05  # "about 0.64": within this of it
BARELY = 0.10  # "barely moves": by less than this fraction
RESOLVE = 2.0  # a margin counts where it exceeds this many seed standard deviations


def paper_table1() -> pd.DataFrame:
    """The published Table 1 (2D data), with the model name of each row's configuration."""
    table = pd.read_csv(PAPER_TABLE, comment="#")
    table["run_model"] = [
        "ae" if family == "AE" else model_name(beta, gamma)
        for family, beta, gamma in zip(table["model"], table["beta"], table["gamma"], strict=True)
    ]
    return table


def comparison(runs: pd.DataFrame, variant: str) -> pd.DataFrame:
    """Each row of the paper's Table 1 beside the same configuration in the run (mean and
    standard deviation over its completed seeds) and the ratio run / paper of each metric."""
    summary = by_configuration(runs[runs["variant"] == variant]).set_index("model")
    rows = []
    for paper in paper_table1().itertuples(index=False):
        row = {"selection": paper.selection, "model": paper.model, "beta": paper.beta,
               "gamma": paper.gamma}  # fmt: skip
        ran = summary.loc[paper.run_model] if paper.run_model in summary.index else None
        row["seeds"] = 0 if ran is None else int(ran["seeds"])
        for metric, column in COMPARED.items():
            published = getattr(paper, column)
            value = np.nan if ran is None else ran[metric]
            row |= {
                f"{metric}_paper": published,
                f"{metric}_run": value,
                f"{metric}_run_std": np.nan if ran is None else ran[f"{metric}_std"],
                f"{metric}_ratio": value / published if published else np.nan,
            }
        rows.append(row)
    return pd.DataFrame(rows)


def seed_spread(summary: pd.DataFrame, metric: str) -> float:
    """The largest standard deviation over seeds of ``metric`` among the configurations run with
    several seeds (NaN if none was): the yardstick of a margin."""
    spreads = summary.loc[summary["seeds"] > 1, f"{metric}_std"].dropna()
    return float(spreads.max()) if len(spreads) else np.nan


def verdict(margin: float, spread: float) -> str:
    """ "holds" where the margin exceeds RESOLVE seed standard deviations, "fails" where it falls
    short by as much, else "not resolved" (always, without a measured spread)."""
    if np.isnan(margin):
        return "not evaluable"
    if np.isnan(spread) or abs(margin) <= RESOLVE * spread:
        return "not resolved"
    return "holds" if margin > 0 else "fails"


def claims(runs: pd.DataFrame, variant: str) -> pd.DataFrame:
    """The paper's findings (docs/method.md §7), each as a margin (positive where the run agrees),
    the seed spread it is judged against, and the verdict; a claim the run cannot test says why."""
    summary = by_configuration(runs[runs["variant"] == variant])
    trained = summary[summary["families"] != REFERENCE_FAMILY]
    rows = []

    def claim(key, statement, metric, measured=None, margin=np.nan, missing=""):
        yardstick = seed_spread(trained, metric)
        rows.append({"claim": key, "statement": statement, "measured": measured or missing,
                     "margin": margin, "spread": yardstick,
                     "verdict": verdict(margin, yardstick)})  # fmt: skip

    beta_vae = members(trained, "beta-VAE").sort_values("beta")
    a = ("a: KL falls with beta", "latent KL falls as beta grows (beta-VAE)", "kl_latent")
    a2 = ("a: MAE rises with beta", "reconstruction MAE rises as beta grows (beta-VAE)",
          "recon_mae")  # fmt: skip
    if len(beta_vae) > 1:
        low, high = beta_vae.iloc[0], beta_vae.iloc[-1]
        steps = f"beta {low['beta']:g} -> {high['beta']:g}"
        claim(*a, f"{low['kl_latent']:.3g} -> {high['kl_latent']:.3g} ({steps})",
              low["kl_latent"] - high["kl_latent"])  # fmt: skip
        claim(*a2, f"{low['recon_mae']:.3g} -> {high['recon_mae']:.3g} ({steps})",
              high["recon_mae"] - low["recon_mae"])  # fmt: skip
    else:
        claim(*a, missing="fewer than two beta-VAE configurations")
        claim(*a2, missing="fewer than two beta-VAE configurations")

    decorr = members(trained, "Decorr VAE")
    gamma0 = trained[trained["model"] == model_name(1.0, 0.0)]
    b = ("b: gamma barely moves MAE",
         f"at beta 1, no gamma moves the MAE by {BARELY:.0%} of its gamma-0 value or more",
         "recon_mae")  # fmt: skip
    if len(gamma0) and len(decorr) > 1:
        base = gamma0["recon_mae"].iloc[0]
        moved = (decorr["recon_mae"] - base).abs().max()
        claim(*b, f"largest change {moved:.3g} of {base:.3g}", BARELY * base - moved)
    else:
        claim(*b, missing="no Decorr VAE sweep at beta 1")

    ae, vaes = trained[trained["model"] == "ae"], trained[trained["model"] != "ae"]
    c = ("c: AE lowest MAE", "the AE has the lowest reconstruction MAE", "recon_mae")
    if len(ae) and len(vaes):
        lowest = vaes.loc[vaes["recon_mae"].idxmin()]
        claim(*c, f"AE {ae['recon_mae'].iloc[0]:.3g}, best VAE {lowest['recon_mae']:.3g} "
              f"({lowest['model']})", lowest["recon_mae"] - ae["recon_mae"].iloc[0])  # fmt: skip
    else:
        claim(*c, missing="no AE or no VAE completed")

    d = ("d: beta-Decorr above beta-VAE",
         "the best beta-Decorr VAE has a higher mean correlation than the best beta-VAE",
         "mean_corr")  # fmt: skip
    decorrelated = best(trained, "beta-Decorr VAE", "mean_corr")
    plain = best(trained, "beta-VAE", "mean_corr")
    if decorrelated is not None and plain is not None:
        claim(*d, f"{decorrelated['mean_corr']:.3f} ({decorrelated['model']}) against "
              f"{plain['mean_corr']:.3f} ({plain['model']})",
              decorrelated["mean_corr"] - plain["mean_corr"])  # fmt: skip
    else:
        claim(*d, missing="no completed beta-VAE or beta-Decorr VAE")

    for metric, reading in (("mean_corr", "matched"), ("probe_corr", "probe")):
        e = (
            f"e: best mean corr about 0.64 ({reading})",
            f"the best mean correlation ({reading}) is within {ABOUT} of {BEST_MEAN_CORR}",
            metric,
        )
        if len(trained) and trained[metric].notna().any():
            top = trained.loc[trained[metric].idxmax()]
            claim(*e, f"{top[metric]:.3f} ({top['model']})",
                  ABOUT - abs(top[metric] - BEST_MEAN_CORR))  # fmt: skip
        else:
            claim(*e, missing="no completed run")
    return pd.DataFrame(rows)


def formatted_comparison(table: pd.DataFrame, latex: bool = False) -> pd.DataFrame:
    """The comparison as strings: per metric the paper's value, the run's (mean ± std over
    seeds, "not run" where the run lacks the configuration) and the ratio run / paper."""
    out = pd.DataFrame({"Selection": table["selection"], "Model": table["model"],
                        "beta": [number(b, latex) for b in table["beta"]],
                        "gamma": [number(g, latex) for g in table["gamma"]]})  # fmt: skip
    for metric in COMPARED:
        label = LABELS[metric]
        out[f"{label}, paper"] = [number(v, latex) for v in table[f"{metric}_paper"]]
        out[f"{label}, run"] = [
            "not run" if seeds == 0 else cell(v, s, False, latex)
            for v, s, seeds in zip(table[f"{metric}_run"], table[f"{metric}_run_std"],
                                   table["seeds"], strict=True)
        ]  # fmt: skip
        out[f"{label}, ratio"] = [cell(r, np.nan, False, latex, ".2f")
                                  for r in table[f"{metric}_ratio"]]  # fmt: skip
    return out


def formatted_claims(table: pd.DataFrame, latex: bool = False) -> pd.DataFrame:
    """The claims as strings (LaTeX-safe where ``latex``)."""
    text = tex if latex else str
    return pd.DataFrame({
        "Claim": table["claim"].map(text),
        "Statement": table["statement"].map(text),
        "Measured": table["measured"].map(text),
        "Margin": [cell(m, np.nan, False, latex, ".3g") for m in table["margin"]],
        "Seed spread": [cell(s, np.nan, False, latex, ".3g") for s in table["spread"]],
        "Verdict": table["verdict"],
    })  # fmt: skip


def write_paper_tables(runs: pd.DataFrame, variant: str, comparison_stem, claims_stem) -> None:
    """The comparison with the paper and the claims table of one variant, each as .csv, .md,
    .tex and .html, the config's name in each."""
    config_name = runs["config"].iloc[0]
    where = f"{variant} variant, config {config_name}"
    for stem, table, text, caption in (
        (comparison_stem, comparison(runs, variant), formatted_comparison,
         f"The paper's Table 1 (its 2D data) beside this run ({where}): mean ± std over seeds, "
         "and the ratio run / paper."),
        (claims_stem, claims(runs, variant), formatted_claims,
         f"The paper's findings on this run ({where}): a claim holds or fails where its margin "
         f"exceeds {RESOLVE:g} seed standard deviations, else it is not resolved."),
    ):  # fmt: skip
        table.insert(0, "config", config_name)
        markdown = f"{caption}\n\n{markdown_table(text(table))}"
        latex = text(table, latex=True).to_latex(index=False, caption=tex(caption), escape=False)
        page = html_table(text(table), caption)
        write_formats(stem, table.to_csv(index=False), markdown, latex, page)
