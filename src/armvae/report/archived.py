"""An archived study's tables and budget figures rendered again from its own data, by today's code
(``python -m armvae render-archives``): an archive keeps its metrics (``metrics.csv``, the
sensitivity study's ``sensitivity_metrics.csv``) and ``study.json``, so that a table in it is
always what the code makes of that data, never a leftover of the code that trained it.

A study's archives at other seeds (armvae.records.archive.join_seeds) are one study: each of them
holds the tables of all its seeds, mean ± sd. The budget tables join every archive that trained
alike, as a study's own budget notebook does.
"""

import shutil
import tempfile
from pathlib import Path

import pandas as pd

from ..layout import ARCHIVED_METRICS, SPREAD_STUDY, STUDY_FILE
from ..records.archive import compact_png, join_seeds, load_metrics, load_study
from ..study import training_choices
from . import budget, sensitivity, trends
from .claims import write_claims
from .families import write_families
from .figures import budget as budget_figure
from .figures.style import save_figure
from .kl_matched import write_kl_matched
from .paper import write_paper_table
from .table1 import write_standard, write_table1

SENSITIVITY_METRICS = "sensitivity_metrics.csv"


def archives_in(root: Path | str) -> list[Path]:
    """Every study archive under ``root``, by name."""
    return sorted(p.parent for p in Path(root).glob(f"*/{STUDY_FILE}"))


def study_of(folder: Path, archives: list[Path]) -> tuple[str, list[Path]]:
    """The study an archive belongs to: its name and its archives at every seed."""
    for name, members in join_seeds(archives).items():
        if folder in members:
            return name, members
    raise ValueError(f"{folder} is not among the archives {', '.join(map(str, archives))}")


# What names one scored model of a study: a row each in its metrics table
RUN_KEYS = ["variant", "model", "seed", "setting", "epoch"]


def joined_metrics(members: list[Path], name: str, table: str = ARCHIVED_METRICS) -> pd.DataFrame:
    """A study's metrics over its archives at every seed, the config named ``name`` in every
    row, with its seeds where it joins several archives. A run two of them hold (one's extra
    seeds, another's seed) counts once, and only where both hold the same numbers for it: the
    same config and seed give the same numbers, so a difference is refused by name."""
    frames = [pd.read_csv(folder / table) for folder in members]
    metrics = pd.concat(frames, ignore_index=True)
    seeds = ", ".join(str(s) for s in sorted(metrics["seed"].unique()))
    metrics = metrics.assign(config=name if len(members) == 1 else f"{name} (seeds {seeds})")
    metrics = metrics[~metrics.duplicated()].reset_index(drop=True)
    differ = metrics[metrics.duplicated(subset=RUN_KEYS, keep=False)]
    if len(differ):
        runs = sorted({f"{r.variant}/{r.model}/seed{r.seed}" for r in differ.itertuples()})
        raise ValueError(
            f"the archives {', '.join(map(str, members))} of study {name} hold different "
            f"numbers for the runs {', '.join(runs)}: one config and seed must give one result"
        )
    return metrics


def render_tables(folder: Path, archives: list[Path], out: Path, figures: bool = True) -> None:
    """Every table of the archive in ``folder`` and (with ``figures``) its budget figures,
    written to ``out`` (``tables/``, ``figures/``) as the study's own rules write them."""
    name, members = study_of(folder, archives)
    config = load_study(folder).config
    runs = study_runs(folder, archives)
    tables = out / "tables"
    tables.mkdir(parents=True, exist_ok=True)
    (out / "figures").mkdir(exist_ok=True)
    for variant in config["variants"]:
        write_table1(runs, variant, tables / f"table1_{variant}")
        write_standard(runs, variant, tables / f"standard_{variant}")
        write_paper_table(runs, variant, tables / f"paper_{variant}")
        write_claims(runs, variant, tables / f"claims_{variant}")
        write_kl_matched(runs, variant, tables / f"kl_matched_{variant}")
        write_families(runs, variant, tables / f"families_{variant}")
        render_budget(folder, archives, variant, out, figures)
    if all((member / SENSITIVITY_METRICS).exists() for member in members):
        rows = joined_metrics(members, name, SENSITIVITY_METRICS)
        for variant in config["variants"]:
            long = sensitivity.sensitivity(rows, variant)
            sensitivity.write_sensitivity(
                long, tables / f"sensitivity_{variant}", sensitivity.caption(variant, name)
            )


def budget_of(
    folder: Path, archives: list[Path], variant: str
) -> tuple[pd.DataFrame, pd.DataFrame, str]:
    """The budget curve and table of one variant as the archive's study sees them (every
    archive that trained alike, joined), and the names of the studies joined."""
    training = training_choices(load_study(folder).config)
    alike = [a for a in archives if budget.trained_alike(a, training)]
    curve = budget.archive_points(alike)
    studies = budget.studies_of(curve, variant)
    spread = [a for a in archives if load_study(a).name == SPREAD_STUDY]
    spreads = budget.spreads_of(load_metrics(spread[0])) if spread else {}
    return curve, budget.budget_table(curve, variant, spreads), studies


def study_runs(folder: Path, archives: list[Path]) -> pd.DataFrame:
    """The final models of the archive's study, over its archives at every seed."""
    name, members = study_of(folder, archives)
    metrics = joined_metrics(members, name)
    return metrics[metrics["final"].astype(bool)].reset_index(drop=True)


def render_budget(
    folder: Path, archives: list[Path], variant: str, out: Path, figure: bool
) -> None:
    """The budget table and (with ``figure``) figure of one variant."""
    curve, table, studies = budget_of(folder, archives, variant)
    training = training_choices(load_study(folder).config)
    caption = budget.caption(variant, studies, training)
    budget.write_budget_table(table, out / "tables" / f"budget_{variant}", caption)
    if not figure:
        return
    name = study_of(folder, archives)[0]
    fig = budget_figure.draw(
        curve[curve["variant"] == variant],
        table,
        trends.PAPER_BUDGET,
        title=f"{variant}, config {name}",
    )
    save_figure(fig, out / "figures" / f"budget_{variant}", formats=("png",))


def render_archive(folder: Path | str, root: Path | str, check: bool = False) -> list[str]:
    """Render the archive's tables (its Markdown, as the archive keeps them) and budget figures
    again, a table today's code adds among them; with ``check``, write nothing. Returns the
    tables that were (or would be) changed or added."""
    folder, archives = Path(folder), archives_in(root)
    changed = []
    with tempfile.TemporaryDirectory() as scratch:
        out = Path(scratch)
        render_tables(folder, archives, out, figures=not check)
        rendered = {p.name for p in (out / "tables").glob("*.md")}
        for kept in sorted((folder / "tables").glob("*.md")):
            if kept.name not in rendered:
                raise FileNotFoundError(f"{kept}: today's code renders no such table")
        for name in sorted(rendered):
            new, kept = out / "tables" / name, folder / "tables" / name
            if not kept.exists() or new.read_text() != kept.read_text():
                changed.append(str(kept))
                if not check:
                    shutil.copyfile(new, kept)
        if not check:
            for figure in (out / "figures").glob("*.png"):
                compact_png(figure, folder / "figures" / figure.name)
    return changed


def render_archives(root: Path | str, check: bool = False) -> list[str]:
    """``render_archive`` for every archive under ``root``."""
    return [t for folder in archives_in(root) for t in render_archive(folder, root, check)]
