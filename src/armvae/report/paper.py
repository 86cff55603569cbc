"""The published study side by side with a run (docs/method.md §7): its Table 1 as shipped, and
each of its rows beside the same configuration in the run (the table ``paper_<variant>``).

The paper's values are on its 2D data; they are compared with every variant of the run.
"""

from pathlib import Path

import numpy as np
import pandas as pd

from ..evaluate.catalogue import METRICS
from ..study import model_name
from .render import LABELS, cell, latex_table, number, stamp_config, tex, write_table
from .summary import by_configuration

PAPER_TABLE = Path(__file__).with_name("paper_table1.csv")
# The run's metrics compared with a column of the paper's Table 1 (armvae.evaluate.catalogue):
# the mean correlation in both readings (the matched latents', the linear probe's) against the
# paper's one "Mean corr."
COMPARED = {m.name: m.paper for m in METRICS if m.paper}


def paper_table1() -> pd.DataFrame:
    """The published Table 1 (2D data), with the model name of each row's configuration."""
    table = pd.read_csv(PAPER_TABLE, comment="#")
    table["run_model"] = [
        "ae" if family == "AE" else model_name(beta, gamma)
        for family, beta, gamma in zip(table["model"], table["beta"], table["gamma"], strict=True)
    ]
    return table


def paper_configurations() -> pd.DataFrame:
    """The paper's configurations, each once, by model name, with a label for the figures
    (``beta-VAE (5, 0)``)."""
    paper = paper_table1().drop_duplicates("run_model").set_index("run_model")
    rows = zip(paper["model"], paper["beta"], paper["gamma"], strict=True)
    return paper.assign(label=[m if m == "AE" else f"{m} ({b:g}, {g:g})" for m, b, g in rows])


def comparison(runs: pd.DataFrame, variant: str) -> pd.DataFrame:
    """Each row of the paper's Table 1 beside the same configuration in the run (mean and
    standard deviation over its completed seeds) and the ratio run / paper of each metric."""
    summary = by_configuration(runs[runs["variant"] == variant]).set_index("model")
    rows = []
    for paper in paper_table1().itertuples(index=False):
        row = {
            "selection": paper.selection,
            "model": paper.model,
            "beta": paper.beta,
            "gamma": paper.gamma,
        }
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


def formatted_comparison(table: pd.DataFrame, latex: bool = False) -> pd.DataFrame:
    """The comparison as strings: per metric the paper's value, the run's (mean ± std over
    seeds, "not run" where the run lacks the configuration) and the ratio run / paper."""
    out = pd.DataFrame(
        {
            "Selection": table["selection"],
            "Model": table["model"],
            "beta": [number(b, latex) for b in table["beta"]],
            "gamma": [number(g, latex) for g in table["gamma"]],
        }
    )
    for metric in COMPARED:
        label = LABELS[metric]
        runs = zip(table[f"{metric}_run"], table[f"{metric}_run_std"], table["seeds"], strict=True)
        out[f"{label}, paper"] = [number(v, latex) for v in table[f"{metric}_paper"]]
        out[f"{label}, run"] = [
            "not run" if seeds == 0 else cell(v, s, False, latex) for v, s, seeds in runs
        ]
        out[f"{label}, ratio"] = [
            cell(r, np.nan, False, latex, ".2f") for r in table[f"{metric}_ratio"]
        ]
    return out


def write_paper_table(runs: pd.DataFrame, variant: str, stem: Path | str) -> pd.DataFrame:
    """The comparison of one variant with the paper as ``stem``.csv, .md, .tex and .html, the
    config's name in each; returns it."""
    table = comparison(runs, variant)
    config_name = stamp_config(table, runs)
    caption = (
        f"The paper's Table 1 (its 2D data) beside this run ({variant} variant, config "
        f"{config_name}): mean ± std over seeds, and the ratio run / paper."
    )
    latex = latex_table(formatted_comparison(table, latex=True), tex(caption))
    write_table(stem, table, formatted_comparison(table), caption, latex)
    return table
