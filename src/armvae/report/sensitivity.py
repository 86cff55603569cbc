"""The sensitivity study (docs/method.md §9): how each choice the paper leaves open moves this
run's Table 1 metrics relative to the paper's, one choice varied at a time.

Its rows are the final models of ``results/sensitivity/metrics.json``: every baseline run in every
setting (armvae.study.Setting). A metric's ratio is run / paper at the same configuration; its
distance to the paper, |log(ratio)|, is 0 where the run matches and the same for a factor of two
either way.
"""

from pathlib import Path

import numpy as np
import pandas as pd

from ..study import BASELINE, model_name
from .paper import paper_configurations
from .render import LABELS, table_texts, write_texts
from .table1 import TABLE_METRICS


def choice_of(setting: str) -> str:
    """The choice a setting varies (``normalisation`` of ``normalisation-minmax``)."""
    return setting if setting == BASELINE else setting.split("-", 1)[0]


def configuration(beta: float | None, gamma: float | None) -> str:
    """The configuration's model name, whatever setting trained it."""
    if beta is None or (isinstance(beta, float) and np.isnan(beta)):
        return model_name(None, None)
    return model_name(float(beta), gamma)


def paper_values() -> pd.DataFrame:
    """The paper's Table 1 metrics and label per configuration (each once), by model name."""
    return paper_configurations()[[*TABLE_METRICS, "label"]]


def sensitivity(rows: pd.DataFrame, variant: str) -> pd.DataFrame:
    """One row per setting, paper configuration and metric: the run's value (mean over seeds),
    the paper's, their ratio and the distance |log ratio|; settings in the order of ``rows``."""
    runs = rows[(rows["variant"] == variant) & rows["final"] & (rows["status"] == "completed")]
    runs = runs.assign(
        configuration=[
            configuration(b, g) for b, g in zip(runs["beta"], runs["gamma"], strict=True)
        ]
    )
    means = runs.groupby(["setting", "configuration"], sort=False)[list(TABLE_METRICS)].mean()
    paper = paper_values()
    out = []
    for (setting, name), values in means.iterrows():
        if name not in paper.index:
            continue
        for metric in TABLE_METRICS:
            published, value = paper.loc[name, metric], values[metric]
            ratio = value / published if pd.notna(published) and pd.notna(value) else np.nan
            out.append(
                {
                    "setting": setting,
                    "choice": choice_of(setting),
                    "model": name,
                    "label": paper.loc[name, "label"],
                    "metric": metric,
                    "run": value,
                    "paper": published,
                    "ratio": ratio,
                    "distance": abs(np.log(ratio)) if ratio > 0 else np.nan,
                }
            )
    return pd.DataFrame(out)


def summary(long: pd.DataFrame) -> pd.DataFrame:
    """Per setting and metric over the paper's configurations: the geometric mean of the ratio
    run / paper, and the mean distance |log ratio| (lower is closer to the paper)."""
    grouped = long.groupby(["setting", "metric"], sort=False)
    table = pd.DataFrame(
        {
            "ratio": grouped["ratio"].apply(lambda r: float(np.exp(np.log(r.dropna()).mean()))),
            "distance": grouped["distance"].mean(),
            "configurations": grouped["ratio"].count(),
        }
    ).reset_index()
    return table


def summary_text(table: pd.DataFrame) -> pd.DataFrame:
    """Settings as rows; per metric the geometric-mean ratio run / paper and the mean distance,
    as strings."""
    wide = table.pivot(index="setting", columns="metric", values=["ratio", "distance"])
    settings = list(dict.fromkeys(table["setting"]))
    text = pd.DataFrame({"Setting": settings})
    for metric in TABLE_METRICS:
        for part, what in (("ratio", "× paper"), ("distance", "distance")):
            text[f"{LABELS[metric]}, {what}"] = [
                f"{wide.loc[s, (part, metric)]:.2f}"
                if pd.notna(wide.loc[s, (part, metric)])
                else "–"
                for s in settings
            ]
    return text


def caption(variant: str, config_name: str) -> str:
    """The sensitivity table's caption."""
    return (
        f"Sensitivity of Table 1 to the paper's unstated choices ({variant} variant, config "
        f"{config_name}): per setting, the geometric mean over the paper's configurations of "
        "run / paper, and the mean distance |log(run / paper)|."
    )


def write_sensitivity(long: pd.DataFrame, stem: Path | str, caption: str) -> pd.DataFrame:
    """The long table as ``stem.csv`` and its summary as ``stem.md`` and ``stem.html`` (shown in
    the report); returns the summary."""
    table = summary(long)
    texts = table_texts(long, summary_text(table), caption)
    texts[".md"] += "\n"  # this table's Markdown has always ended with a blank line
    write_texts(stem, texts)
    return table
