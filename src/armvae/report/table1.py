"""Table 1 (docs/method.md §7): per variant the baselines, each family's best configuration
under each criterion, and the reference encoders, from the runs summarised over seeds.
"""

from pathlib import Path

import pandas as pd

from ..evaluate.metrics_table import REFERENCE_FAMILY, REFERENCES
from .render import LABELS, cell, latex_table, markdown_table, number, write_table
from .summary import BASELINES, CRITERIA, best, by_configuration, members, paper_families

TABLE_METRICS = ("recon_mae", "kl_latent", "mean_corr")  # the criteria's columns
# Shown beside them, never a criterion: the mean correlation's other reading (each factor's |r|
# with its linear prediction from all latents), the one that counts unused latents as 0, and how
# many latents the model uses
SHOWN = ("probe_corr", "mean_corr_active", "active_units")
DIGITS = {"active_units": ".3g"}  # a count: "5", or "5.33 ± 0.577" over seeds
# The field's standard scores (disentanglement_lib's) of Table 1's rows: a table of their own
STANDARD = ("mig", "sap", "dci_disentanglement", "dci_completeness", "dci_informativeness")
REFERENCE_SELECTION = "reference"  # the selection column of the reference encoders' rows
SELECTIONS = {
    "mean_corr": "best mean corr.",
    "kl_latent": "best latent KL",
    "recon_mae": "best recon. MAE",
}


def reference_picks(summary: pd.DataFrame) -> list[tuple[str, str, pd.Series | None]]:
    """Table 1's rows of the reference encoders in the summary, in REFERENCES' order."""
    rows = members(summary, REFERENCE_FAMILY)
    if rows.empty:
        return []
    by_name = rows.set_index("model")
    return [
        (REFERENCE_SELECTION, label, by_name.loc[name])
        for name, label in REFERENCES.items()
        if name in by_name.index
    ]


def table1(
    table: pd.DataFrame, variant: str, metrics: tuple[str, ...] = (*TABLE_METRICS, *SHOWN)
) -> pd.DataFrame:
    """Table 1 of one variant: the baselines, then each family's best under each criterion,
    with ``metrics`` (Table 1's own, or STANDARD's) as mean and sd over seeds."""
    summary = by_configuration(table[table["variant"] == variant])
    families = paper_families(table)
    picks = [("baseline", f, best(summary, f, "mean_corr")) for f in BASELINES]
    picks += [
        (SELECTIONS[criterion], f, best(summary, f, criterion))
        for criterion in CRITERIA
        for f in families
    ]
    picks += reference_picks(summary)
    rows = []
    for selection, family, row in picks:
        entry: dict[str, object] = {"selection": selection, "model": family}
        if row is None:
            rows.append({**entry, "note": "no completed run"})
            continue
        entry.update({"beta": row["beta"], "gamma": row["gamma"], "seeds": int(row["seeds"])})
        for metric in metrics:
            entry[metric], entry[f"{metric}_std"] = row.get(metric), row.get(f"{metric}_std")
        rows.append(entry)
    columns = [
        "selection",
        "model",
        "beta",
        "gamma",
        *[f"{m}{s}" for m in metrics for s in ("", "_std")],
        "seeds",
        "note",
    ]
    return pd.DataFrame(rows).reindex(columns=columns)


def best_cells(t1: pd.DataFrame) -> dict[str, int]:
    """Row index of the best value of each criterion column among the study's models (the cells
    to highlight; the reference encoders are a yardstick, not contenders). Where rows tie (one
    configuration selected under several criteria) the row of that criterion's own selection is
    bold, else the first."""
    models = t1[t1["selection"] != REFERENCE_SELECTION]
    cells = {}
    for m in TABLE_METRICS:
        if m in models and models[m].notna().any():
            best = models[m].max() if CRITERIA[m] == "max" else models[m].min()
            tied = models[models[m] == best]
            own = tied[tied["selection"] == SELECTIONS[m]]
            cells[m] = (own if len(own) else tied).index[0]
    return cells


def formatted(t1: pd.DataFrame, latex: bool = False) -> pd.DataFrame:
    """Table 1 as strings: mean ± std over seeds, the best value of each criterion in bold, a
    row's note ("no completed run") beside its model."""
    highlight = best_cells(t1)
    notes = [f" ({n})" if isinstance(n, str) else "" for n in t1["note"]]
    out = pd.DataFrame(
        {
            "Selection": t1["selection"],
            "Model": [f"{m}{n}" for m, n in zip(t1["model"], notes, strict=True)],
            "beta": [number(b, latex) for b in t1["beta"]],
            "gamma": [number(g, latex) for g in t1["gamma"]],
        }
    )
    for metric in (c for c in t1.columns if c in LABELS):
        out[LABELS[metric]] = [
            cell(v, s, highlight.get(metric) == i, latex, DIGITS.get(metric, ".3f"))
            for i, v, s in zip(t1.index, t1[metric], t1[f"{metric}_std"], strict=True)
        ]
    return out


def to_markdown(t1: pd.DataFrame) -> str:
    return markdown_table(formatted(t1))


def to_latex(t1: pd.DataFrame, caption: str) -> str:
    """Table 1 in LaTeX, beta and gamma as their letters."""
    text = formatted(t1, latex=True).rename(columns={"beta": "$\\beta$", "gamma": "$\\gamma$"})
    column_format = "ll" + "r" * (len(text.columns) - 2)
    return latex_table(text, caption, column_format=column_format, label="tab:results")


def write_table1(runs: pd.DataFrame, variant: str, stem: Path | str) -> pd.DataFrame:
    """Table 1 of one variant as ``stem``.csv, .md, .tex and .html (each written whole, the
    config's name in each); returns it."""
    table = table1(runs, variant)
    config_name = runs["config"].iloc[0]
    table.insert(0, "config", config_name)
    caption = (
        f"Table 1 ({variant} variant, config {config_name}): "
        "baselines, the best configuration of each family per criterion, and reference encoders. "
        "Mean corr. (matched): each factor's matched latent's |r| (evaluation.matching); (probe): "
        "each factor's |r| with its linear prediction from all latents."
    )
    write_table(stem, table, formatted(table), caption, to_latex(table, caption))
    return table


def write_standard(runs: pd.DataFrame, variant: str, stem: Path | str) -> pd.DataFrame:
    """Table 1's rows with the field's standard scores (STANDARD: MIG, SAP, DCI's three), as
    ``stem``.csv, .md and .html; returns it."""
    table = table1(runs, variant, STANDARD)
    config_name = runs["config"].iloc[0]
    table.insert(0, "config", config_name)
    caption = (
        f"Table 1's rows with the field's standard scores ({variant} variant, config "
        f"{config_name}): MIG, SAP and DCI's disentanglement, completeness and informativeness "
        "(docs/method.md section 6); mean ± sd over seeds where a configuration has several."
    )
    write_table(stem, table, formatted(table), caption)
    return table
