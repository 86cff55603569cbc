"""The sweep sorted by any metric: ``python -m armvae leaderboard results/metrics.csv --by mig``.

Every configuration's completed final models, summarised over seeds as in Table 1 (mean ± sd),
a ranking per variant (a 2d and a 3d model do not compete: their data differ), best first: the
lowest first for errors and divergences, the highest for every score. The reference encoders are
a yardstick, not contenders: ranked, and marked, only when asked.
"""

from pathlib import Path
from typing import NamedTuple

import pandas as pd

from ..evaluate.catalogue import metric
from ..evaluate.metrics_table import CONFIGURATION, REFERENCE_FAMILY, metric_columns
from ..files import nearest_existing
from .render import cell
from .summary import by_configuration
from .table1 import DIGITS, TABLE_METRICS

SHOWN = (*TABLE_METRICS, "active_units")  # beside the metric ranked by
WHO = ("variant", "model", "reference", "setting", "seeds")  # a row's identity, as shown
# What a metrics table has besides its metrics: who each row is, and whether it is ranked
NEEDED = (*CONFIGURATION, "seed", "setting", "status", "final")
EXPECTED = "expected a study's metrics.csv, e.g. results/metrics.csv"


class Leaderboard(NamedTuple):
    """The ranked configurations, and how many were left out of the ranking."""

    rows: pd.DataFrame  # best first: who, each metric's mean and <metric>_std over its seeds
    unranked: int  # configurations without a value of the metric ranked by
    references: int  # reference encoders, left out unless asked for


def lower_is_better(name: str) -> bool:
    """Errors, divergences and the codes' correlation with each other (a per-channel part of one
    alike: armvae.evaluate.catalogue); the rest are scores."""
    return not metric(name).higher_is_better


def read_table(path: Path | str) -> pd.DataFrame:
    """A study's metrics.csv; a folder, a file of another kind or one that is missing is refused
    naming it and what is expected."""
    path = Path(path)
    if path.is_dir():
        inside = path / "metrics.csv"
        raise ValueError(
            f"{path} is a folder: {EXPECTED if not inside.is_file() else f'expected {inside}'}"
        )
    try:
        table = pd.read_csv(path)
    except FileNotFoundError:
        raise FileNotFoundError(
            f"{path} does not exist (nearest folder that does: {nearest_existing(path)}); "
            "run the study first: `snakemake --cores 2`"
        ) from None
    except (OSError, ValueError) as err:  # unreadable, empty, not CSV, not text (a model.pt)
        raise ValueError(
            f"{path} cannot be read as a metrics table ({type(err).__name__}): {EXPECTED}"
        ) from None
    missing = [c for c in NEEDED if c not in table.columns]
    if missing:
        raise ValueError(
            f"{path} is not a metrics table (its header lacks {', '.join(missing)}): {EXPECTED}"
        )
    return table


def leaderboard(
    table: pd.DataFrame,
    by: str,
    variant: str | None = None,
    top: int | None = None,
    references: bool = False,
) -> Leaderboard:
    """The configurations of ``table`` (metrics.csv) with a value of ``by``, best first by its
    mean over seeds; the reference encoders among them only if ``references``."""
    metrics = metric_columns(table)
    if by not in metrics:
        raise ValueError(f"no metric {by!r} in the table: expected one of {', '.join(metrics)}")
    rows = table[table["final"].astype(bool) & (table["status"] == "completed")]
    if variant is not None:
        if variant not in set(rows["variant"]):
            raise ValueError(
                f"no variant {variant!r}: the table has {sorted(set(rows['variant']))}"
            )
        rows = rows[rows["variant"] == variant]
    reference = rows["families"] == REFERENCE_FAMILY
    left_out = 0 if references else int(reference.sum())
    summary = by_configuration(
        rows if references else rows[~reference], (*CONFIGURATION, "setting")
    )
    summary["reference"] = summary["families"] == REFERENCE_FAMILY
    ranked = summary.dropna(subset=[by])
    if ranked.empty:
        held = [m for m in metrics if summary[m].notna().any()]
        of = "" if variant is None else f" of variant {variant}"
        raise ValueError(
            f"no completed model{of} has a value of {by!r}: expected one of "
            f"{', '.join(held) or 'the metrics of a completed model (none completed)'}"
        )
    ranked = ranked.sort_values(by, ascending=lower_is_better(by), kind="stable")
    return Leaderboard(
        ranked.head(top).reset_index(drop=True), len(summary) - len(ranked), left_out
    )


def per_variant(
    table: pd.DataFrame,
    by: str,
    variant: str | None = None,
    top: int | None = None,
    references: bool = False,
) -> dict[str, Leaderboard]:
    """A leaderboard of each variant (only ``variant``'s where one is given), those without a
    value of ``by`` left out; refused, as ``leaderboard`` refuses, where none has one."""
    if variant is not None:
        return {variant: leaderboard(table, by, variant, top, references)}
    boards, refusals = {}, []
    for name in sorted(set(table["variant"])):
        try:
            boards[name] = leaderboard(table, by, name, top, references)
        except ValueError as err:
            refusals.append(err)
    if not boards:
        raise refusals[0] if refusals else ValueError(f"the table has no rows: {EXPECTED}")
    return boards


def formatted(rows: pd.DataFrame, by: str) -> pd.DataFrame:
    """A leaderboard's rows as strings, ranked from 1: who, then ``by`` and Table 1's metrics as
    mean ± sd over seeds (in Table 1's digits); the reference column only where one is ranked,
    the variant and the setting only where they differ between rows (one variant's ranking, a
    study of one setting: its heading says which)."""
    varies = {"reference": rows["reference"].any(), "variant": rows["variant"].nunique() > 1}
    varies["setting"] = rows["setting"].nunique() > 1
    who = [c for c in WHO if varies.get(c, True)]
    out = rows[who].copy()
    for name in dict.fromkeys((by, *(m for m in SHOWN if m in rows.columns))):
        out[name] = [
            cell(v, s, False, False, DIGITS.get(name, ".3f"))
            for v, s in zip(rows[name], rows[f"{name}_std"], strict=True)
        ]
    out.index = pd.RangeIndex(1, len(out) + 1)
    return out


def counted(n: int, noun: str) -> str:
    return f"{n} {noun}" + ("" if n == 1 else "s")


def heading(variant: str, board: Leaderboard, by: str) -> str:
    """What a ranking is: its variant, its setting where the study has one, and the order."""
    settings = sorted(set(board.rows["setting"]))
    setting = f", setting {settings[0]}" if len(settings) == 1 else ""
    order = "lowest" if lower_is_better(by) else "highest"
    return f"variant {variant}{setting}, by {by} ({order} first):"


def notes(board: Leaderboard, by: str) -> list[str]:
    """What the ranking left out, and how to see it."""
    lines = []
    if board.unranked:
        lines.append(f"left out: {counted(board.unranked, 'configuration')} without {by}")
    if board.references:
        encoders = counted(board.references, "reference encoder")
        lines.append(f"left out: {encoders} (--references ranks them)")
    return lines
