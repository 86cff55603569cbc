"""Every run of a study in one browsable table: its identity, its hyper-parameters and every
metric of the catalogue (MIG, SAP and DCI among them), sortable and filterable in the report
(an itables DataTable, its scripts inside the file: the report opens offline) and as a CSV.
"""

from pathlib import Path

import itables
import pandas as pd
from itables.shiny import init_itables

from ..evaluate.catalogue import LABELS, METRICS
from ..evaluate.metrics_table import FIELD_HYPER, REFERENCE_FAMILY
from .render import write_texts

WHO = ("variant", "families", "model", "beta", "gamma", *FIELD_HYPER, "seed", "setting", "status")
DIGITS = 4  # significant digits shown; the CSV keeps every digit
# DataTables shows a missing number as "NaN": an empty cell instead, sorted as the number it is
EMPTY_NAN = itables.JavascriptFunction(
    "function (data, type) { return type === 'display' && Number.isNaN(data) ? '' : data; }"
)


def all_runs(runs: pd.DataFrame) -> pd.DataFrame:
    """One row per run and setting, its final model's metrics of the catalogue (a run that did
    not complete has its status and no metrics), by variant and hyper-parameters; the reference
    encoders last in each variant, as a yardstick."""
    final = runs[runs["final"].astype(bool)]
    who = [c for c in WHO if c in final.columns]
    metrics = [m.name for m in METRICS if m.name in final.columns]
    table = final[[*who, *metrics]].assign(_reference=final["families"] == REFERENCE_FAMILY)
    order = ["variant", "_reference", *(c for c in who if c in ("beta", "gamma", *FIELD_HYPER))]
    table = table.sort_values([*order, "model", "seed"], kind="stable", na_position="first")
    return table.drop(columns="_reference").reset_index(drop=True)


def shown(table: pd.DataFrame) -> pd.DataFrame:
    """The table as a reader browses it: metrics by their labels, to DIGITS significant digits,
    the families of a shared run as one comma-separated cell, an empty cell where there is no
    value (the AE's beta, a metric of a run that did not complete: EMPTY_NAN)."""
    out = table.assign(families=table["families"].str.replace(";", ", "))
    for column in out.select_dtypes("float").columns:
        out[column] = out[column].map(lambda v: float(f"{v:.{DIGITS}g}"), na_action="ignore")
    return out.rename(columns=LABELS)


def browsable_html(table: pd.DataFrame, caption: str) -> str:
    """A page of its own: the table as a DataTable (sort by any column, search, pages of 25),
    itables' scripts embedded, so that it works without a network."""
    body = itables.to_html_datatable(
        shown(table),
        caption=caption,
        connected=False,
        display_logo_when_loading=False,
        pageLength=25,
        maxBytes=0,  # every row: a study's table is small
        showIndex=False,
        columnDefs=[{"targets": "_all", "render": EMPTY_NAN}],
    )
    head = init_itables(connected=False)  # DataTables itself, inside the page
    return (
        f'<!DOCTYPE html>\n<html><head><meta charset="utf-8">\n{head}\n</head>'
        f"<body>\n{body}\n</body></html>\n"
    )


def write_all_runs(stem: Path | str, runs: pd.DataFrame, caption: str) -> pd.DataFrame:
    """``stem``.csv (every digit) and ``stem``.html (browsable) of the study's runs."""
    table = all_runs(runs)
    write_texts(stem, {".csv": table.to_csv(index=False), ".html": browsable_html(table, caption)})
    return table
