"""The paper's families beside the field's (docs/method.md §7): per family its best configuration
by each of Table 1's criteria, and its configuration nearest the VAE's latent KL (where families
that trade reconstruction for independence compare at one price), each with both readings of the
mean correlation, MIG and DCI's disentanglement, as mean ± sd over seeds.
"""

import math
from pathlib import Path

import pandas as pd

from ..families import FAMILIES, family, grid_points
from .render import LABELS, cell, stamp_config, write_table
from .summary import CRITERIA, best, by_configuration, family_names, members
from .table1 import SELECTIONS

COMPARED = ("recon_mae", "kl_latent", "mean_corr", "probe_corr", "mig", "dci_disentanglement")
MATCHED = "nearest the VAE's KL"  # the selection of a family's configuration at matched KL
REFERENCE = "VAE"  # whose latent KL the families are matched at


def nearest_kl(summary: pd.DataFrame, name: str, target: float) -> pd.Series | None:
    """The family's configuration whose mean latent KL is nearest ``target`` in ratio."""
    if "kl_latent" not in summary.columns or not target > 0:  # no run completed: no metric
        return None
    rows = members(summary, name).dropna(subset=["kl_latent"])
    rows = rows[rows["kl_latent"] > 0]
    if rows.empty:
        return None
    distance = (rows["kl_latent"] / target).map(lambda r: abs(math.log(r)))
    return rows.loc[distance.idxmin()]


def configuration(name: str, row: pd.Series) -> str:
    """A configuration's hyper-parameters in words, ``beta 5, gamma 0.1``."""
    loss = family(name).objective
    return loss.named([row[h.name] for h in loss.hyper]) or "–"


def picks(summary: pd.DataFrame, name: str, target: float) -> dict[str, pd.Series | None]:
    """The family's selections -> its configuration: one entry per configuration, whose key
    names every selection that picked it ("best mean corr., best recon. MAE")."""
    chosen = [(SELECTIONS[c], best(summary, name, c)) for c in CRITERIA]
    chosen.append((MATCHED, nearest_kl(summary, name, target)))
    by_model: dict[object, tuple[list[str], pd.Series | None]] = {}
    for selection, row in chosen:
        by_model.setdefault(None if row is None else row["model"], ([], row))[0].append(selection)
    return {", ".join(selections): row for selections, row in by_model.values()}


def families_table(table: pd.DataFrame, variant: str) -> pd.DataFrame:
    """One variant's families (the AE aside, which has no selection to make): a row per family
    and configuration it selects, with each compared metric's mean and sd."""
    summary = by_configuration(table[table["variant"] == variant])
    reference = best(summary, REFERENCE, "kl_latent")
    target = math.nan if reference is None else float(reference["kl_latent"])
    rows = []
    for name in (f for f in family_names(table) if f != "AE"):
        for selection, row in picks(summary, name, target).items():
            entry: dict[str, object] = {
                "family": name,
                "origin": "paper" if family(name).paper else "field",
                "selection": selection,
            }
            if row is not None:
                entry |= {"configuration": configuration(name, row), "seeds": int(row["seeds"])}
                for m in COMPARED:
                    entry |= {m: row.get(m), f"{m}_std": row.get(f"{m}_std")}
            rows.append(entry)
    columns = ["family", "origin", "selection", "configuration"]
    columns += [f"{m}{s}" for m in COMPARED for s in ("", "_std")] + ["seeds"]
    return pd.DataFrame(rows).reindex(columns=columns)


def formatted(families: pd.DataFrame) -> pd.DataFrame:
    """The table as strings, mean ± sd over seeds."""
    out = families[["family", "origin", "selection", "configuration"]].fillna("–")
    out.columns = ["Family", "Origin", "Selection", "Configuration"]
    for m in COMPARED:
        out[LABELS[m]] = [
            cell(v, s, False, False, ".3g")
            for v, s in zip(families[m], families[f"{m}_std"], strict=True)
        ]
    out["Seeds"] = families["seeds"].map(lambda n: "–" if pd.isna(n) else f"{n:.0f}")
    return out


def write_families(runs: pd.DataFrame, variant: str, stem: Path | str) -> pd.DataFrame:
    """The families table of one variant as ``stem``.csv, .md and .html; returns it."""
    table = families_table(runs, variant)
    config_name = stamp_config(table, runs)
    caption = (
        f"The paper's families beside the field's ({variant} variant, config {config_name}): "
        "per family its best configuration by each criterion, and the one whose latent KL is "
        "nearest the VAE's; mean ± sd over seeds (none where one seed). MIG and DCI read the "
        "codes as docs/method.md §6 says."
    )
    write_table(stem, table, formatted(table.drop(columns="config")), caption)
    return table


def catalogue_table(grids: dict[str, dict[str, list[float]]]) -> str:
    """docs/method.md §5's table of the catalogue's families (where each comes from) with the
    grid a config trains of each: the AE, always trained, first."""
    lines = [
        "| family | from | hyper-parameters | configurations |",
        "|---|---|---|---|",
        f"| AE | {FAMILIES[0].reference} | – (reconstruction only) | 1 |",
    ]
    for name, grid in grids.items():
        loss = family(name).objective
        values = "; ".join(
            f"{h.name} {', '.join(f'{v:g}' for v in grid[h.name])}" for h in loss.hyper
        )
        lines.append(
            f"| {name} | {family(name).reference} | {values} | {len(grid_points(loss, grid))} |"
        )
    return "\n".join(lines) + "\n"
