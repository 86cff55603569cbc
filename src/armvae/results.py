"""Table 1 and the selections behind figures 3 to 5 (docs/method.md §7), from all runs' metrics.

Runs are first summarised over seeds (mean and standard deviation of each metric per
configuration); selections use the mean. Diverged runs never enter a selection.
"""

import html
import re
from pathlib import Path

import pandas as pd

from .files import read_json, replacing
from .table import (
    CONFIGURATION,
    REFERENCE_FAMILY,
    REFERENCES,
    decode_families,
    metric_columns,
    runs_frame,
)

BASELINES = ("AE", "VAE")
# Table 1's selection criteria: metric -> which end is best
CRITERIA = {"mean_corr": "max", "kl_latent": "min", "recon_mae": "min"}
TABLE_METRICS = ("recon_mae", "kl_latent", "mean_corr")
# Shown beside them, never a criterion: the mean correlation's other reading (each factor's |r|
# with its linear prediction from all latents), the one that counts unused latents as 0, and how
# many latents the model uses
SHOWN = ("probe_corr", "mean_corr_active", "active_units")
LABELS = {"recon_mae": "Recon. MAE", "kl_latent": "Latent KL", "mean_corr": "Mean corr. (matched)",
          "probe_corr": "Mean corr. (probe)", "mean_corr_active": "Mean corr. (active)",
          "active_units": "Active units"}  # fmt: skip
DIGITS = {"active_units": ".3g"}  # a count: "5", or "5.33 ± 0.577" over seeds
REFERENCE_SELECTION = "reference"  # the selection column of the reference encoders' rows
SELECTIONS = {
    "mean_corr": "best mean corr.",
    "kl_latent": "best latent KL",
    "recon_mae": "best recon. MAE",
}


def load_runs(path) -> pd.DataFrame:
    """The final model of every run, and every reference encoder, with all their metrics
    (``results/metrics.json``) as one frame (armvae.table): what Table 1 and the figures read."""
    return runs_frame([row for row in read_json(path) if row["final"]])


def load_curves(path) -> pd.DataFrame:
    """Every row of ``results/metrics.json`` or of a run's own metrics.json, the snapshots of
    earlier epochs included: the metrics along training."""
    return runs_frame(read_json(path))


def final_row(path) -> dict:
    """The final model's row of one run's metrics.json."""
    (row,) = [row for row in read_json(path) if row["final"]]
    return row


def completed(table: pd.DataFrame) -> pd.DataFrame:
    return table[table["status"] == "completed"]


def by_configuration(table: pd.DataFrame) -> pd.DataFrame:
    """Completed runs summarised over seeds: ``<metric>`` (mean), ``<metric>_std``, ``seeds``."""
    runs = completed(table)
    metrics = metric_columns(runs)
    grouped = runs.groupby(list(CONFIGURATION), dropna=False, sort=False)
    summary = grouped[metrics].mean()
    spread = grouped[metrics].std(ddof=1).add_suffix("_std")
    return pd.concat([summary, spread, grouped.size().rename("seeds")], axis=1).reset_index()


def family_names(table: pd.DataFrame) -> list[str]:
    """Every family of trained models in the table, in order of first appearance (the reference
    encoders' rows are not a family of the study)."""
    names = (f for cell in table["families"] for f in decode_families(cell))
    return [f for f in dict.fromkeys(names) if f != REFERENCE_FAMILY]


def members(summary: pd.DataFrame, family: str) -> pd.DataFrame:
    """The configurations that belong to ``family``."""
    return summary[summary["families"].map(lambda cell: family in decode_families(cell))]


def best(summary: pd.DataFrame, family: str, criterion: str) -> pd.Series | None:
    """The family's best configuration by the criterion's mean, or None if it has none completed."""
    rows = members(summary, family)
    if criterion not in rows.columns:  # no run completed: no metric at all
        return None
    rows = rows.dropna(subset=[criterion])
    if rows.empty:
        return None
    pick = rows[criterion].idxmax() if CRITERIA[criterion] == "max" else rows[criterion].idxmin()
    return rows.loc[pick]


def reference_picks(summary: pd.DataFrame) -> list[tuple[str, str, pd.Series]]:
    """Table 1's rows of the reference encoders in the summary, in armvae.table's order."""
    rows = members(summary, REFERENCE_FAMILY)
    if rows.empty:
        return []
    by_name = rows.set_index("model")
    return [(REFERENCE_SELECTION, label, by_name.loc[name])
            for name, label in REFERENCES.items() if name in by_name.index]  # fmt: skip


def table1(table: pd.DataFrame, variant: str) -> pd.DataFrame:
    """Table 1 of one variant: the baselines, then each family's best under each criterion."""
    summary = by_configuration(table[table["variant"] == variant])
    families = [f for f in family_names(table) if f not in BASELINES]
    picks = [("baseline", f, best(summary, f, "mean_corr")) for f in BASELINES]
    picks += [
        (SELECTIONS[criterion], f, best(summary, f, criterion))
        for criterion in CRITERIA
        for f in families
    ]
    picks += reference_picks(summary)
    rows = []
    for selection, family, row in picks:
        entry = {"selection": selection, "model": family}
        if row is None:
            rows.append({**entry, "note": "no completed run"})
            continue
        entry.update({"beta": row["beta"], "gamma": row["gamma"], "seeds": int(row["seeds"])})
        for metric in (*TABLE_METRICS, *SHOWN):
            entry[metric], entry[f"{metric}_std"] = row[metric], row[f"{metric}_std"]
        rows.append(entry)
    columns = [
        "selection",
        "model",
        "beta",
        "gamma",
        *[f"{m}{s}" for m in (*TABLE_METRICS, *SHOWN) for s in ("", "_std")],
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
        if models[m].notna().any():
            best = models[m].max() if CRITERIA[m] == "max" else models[m].min()
            tied = models[models[m] == best]
            own = tied[tied["selection"] == SELECTIONS[m]]
            cells[m] = (own if len(own) else tied).index[0]
    return cells


def tex(text: str) -> str:
    """Plain text made safe for LaTeX: its special characters escaped, ± and – spelled out."""
    for char in "\\_%&#":
        text = text.replace(char, "\\" + char if char != "\\" else "\\textbackslash{}")
    return text.replace("±", "$\\pm$").replace("–", "--")


def missing(latex: bool) -> str:
    return "--" if latex else "–"


def cell(value, spread, bold: bool, latex: bool, digits: str = ".3f") -> str:
    if pd.isna(value):
        return missing(latex)
    plus_minus = " $\\pm$ " if latex else " ± "
    text = f"{value:{digits}}" + ("" if pd.isna(spread) else f"{plus_minus}{spread:{digits}}")
    return (f"\\textbf{{{text}}}" if latex else f"**{text}**") if bold else text


def number(x, latex: bool) -> str:
    return missing(latex) if pd.isna(x) else f"{x:g}"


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
    for metric in (*TABLE_METRICS, *SHOWN):
        out[LABELS[metric]] = [
            cell(v, s, highlight.get(metric) == i, latex, DIGITS.get(metric, ".3f"))
            for i, v, s in zip(t1.index, t1[metric], t1[f"{metric}_std"], strict=True)
        ]
    return out


def markdown_table(text: pd.DataFrame) -> str:
    """A frame of strings as a Markdown table."""
    lines = ["| " + " | ".join(text.columns) + " |", "|" + "---|" * len(text.columns)]
    lines += ["| " + " | ".join(row) + " |" for row in text.astype(str).itertuples(index=False)]
    return "\n".join(lines) + "\n"


def to_markdown(t1: pd.DataFrame) -> str:
    return markdown_table(formatted(t1))


HTML_STYLE = ("body{font-family:sans-serif;font-size:13px} table{border-collapse:collapse}"
              " th,td{padding:3px 8px;text-align:right} th{border-bottom:1px solid #444}"
              " td:nth-child(-n+2),th:nth-child(-n+2){text-align:left}"
              " tr:nth-child(even){background:#f3f3f3}")  # fmt: skip


def html_table(text: pd.DataFrame, caption: str) -> str:
    """A frame of strings (bold as Markdown's ``**``) as a page of its own, which the report
    shows inline."""
    body = re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", text.to_html(index=False, border=0))
    return (f'<!DOCTYPE html>\n<html><head><meta charset="utf-8"><style>{HTML_STYLE}</style>'
            f"</head><body><p>{html.escape(caption)}</p>\n{body}\n</body></html>\n")  # fmt: skip


def to_latex(t1: pd.DataFrame, caption: str) -> str:
    """A booktabs table (``\\usepackage{booktabs}``)."""
    text = formatted(t1, latex=True).rename(columns={"beta": "$\\beta$", "gamma": "$\\gamma$"})
    return text.to_latex(
        index=False,
        escape=False,
        caption=caption,
        column_format="ll" + "r" * (len(text.columns) - 2),
        label="tab:results",
    )


def write_table1(runs: pd.DataFrame, variant: str, stem: Path) -> pd.DataFrame:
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
    write_formats(stem, table.to_csv(index=False), f"{caption}\n\n{to_markdown(table)}",
                  to_latex(table, caption), html_table(formatted(table), caption))  # fmt: skip
    return table


def write_formats(stem, csv: str, markdown: str, latex: str, page: str) -> None:
    """One table as ``stem``.csv, .md, .tex and .html."""
    write_texts(stem, {".csv": csv, ".md": markdown, ".tex": latex, ".html": page})


def write_texts(stem, texts: dict[str, str]) -> None:
    """Each text as ``stem`` + its suffix, each written whole then renamed."""
    for suffix, text in texts.items():
        with replacing(f"{stem}{suffix}") as tmp:
            tmp.write_text(text)


def first_seed(runs: pd.DataFrame, config: pd.Series) -> pd.Series:
    """The final row of a configuration's first completed seed: one model's correlation matrix
    and active latents (figure 3). Seeds are not averaged: latent j of one seed has nothing to do
    with latent j of another."""
    rows = completed(runs)
    rows = rows[(rows["variant"] == config["variant"]) & (rows["model"] == config["model"])]
    return rows.sort_values("seed").iloc[0]
