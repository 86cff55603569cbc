"""Numbers in prose, filled in from the archives (docs/results/<study>/) the way the tables are, so
that no number a finding states is typed: ``<!-- fact KIND ARGS... -->0.063<!-- /fact -->`` holds
what ``fact(KIND, ARGS)`` says, rewritten by ``python -m armvae results-page``.

The kinds (arguments split as a shell splits them, so that a claim's name can be quoted):

- ``budget STUDY VARIANT MODEL METRIC FIELD``: the budget table of an archive
  (armvae.report.budget); FIELD ``largest`` (the value at the largest budget, mean over
  seeds), ``budget`` (that budget), ``seeds``, ``trend`` and ``trend_all`` (the value at the
  paper's budget with its interval, on the five largest budgets and on every budget),
  ``verdict``;
- ``paper STUDY VARIANT MODEL METRIC FIELD``: the paper's Table 1 beside an archived study's final
  models (armvae.report.paper); FIELD ``run`` (mean ± sd over seeds), ``ratio``, ``paper``,
  ``seeds``;
- ``ratio STUDY VARIANT MODEL MODEL METRIC``: the first model's metric over the second's, in an
  archived study's final models (mean over seeds), or in the paper's Table 1 (STUDY ``paper``);
- ``claim STUDY VARIANT CLAIM FIELD``: a claim judged on an archived study (armvae.report.claims);
  FIELD ``verdict``, ``margin``, ``spread``, ``measured``;
- ``families STUDY VARIANT FAMILY SELECTION FIELD``: the families table of an archived study
  (armvae.report.families), the row of FAMILY its SELECTION picked (``best mean corr.``,
  ``nearest the VAE's KL``); FIELD a compared metric (mean ± sd over seeds), ``configuration``,
  ``seeds``, or ``against-VAE:METRIC``: whether the row's METRIC lies within RESOLVE times the
  larger seed standard deviation of the two of the VAE's (its row nearest its own KL), or above
  or below, marked fragile where the grid's largest spread reads otherwise (as a claim is);
- ``model STUDY VARIANT MODEL METRIC``: a final model's METRIC in an archived study, a reference
  encoder's among them (``pca``, ``ica_joints``, ...), mean ± sd over its completed seeds;
- ``matched STUDY VARIANT BETA FIELD``: the paper's beta-VAE point at beta BETA matched in latent
  KL on an archived study (armvae.report.kl_matched); FIELD a column of that table
  (``beta_ratio``, ``recon_mae_run``, ``probe_corr_run``, ...);
- ``distance STUDY VARIANT METRIC``: how far an archived study's METRIC lies from the paper's over
  the paper's Table 1 configurations it trained, each once: the mean of ``|ln(run / paper)|``;
- ``prediction MODEL METRIC FIELD``: the committed prediction judged (armvae.report.prediction);
  FIELD ``predicted`` (with its hit interval), ``measured``, ``outcome``; ``prediction hits`` says
  how many of the predictions hit ("not yet run" before the study that tests them).
"""

import shlex
from collections.abc import Callable
from functools import cache, partial
from pathlib import Path

import numpy as np
import pandas as pd

from . import archived, prediction
from .claims import RESOLVE, claims, seed_spread, verdict_text
from .families import COMPARED as FAMILY_METRICS
from .families import families_table
from .kl_matched import kl_matched
from .paper import COMPARED, comparison, paper_table1
from .render import cell, interval_text
from .summary import by_configuration
from .trends import budget_text


def number(value: float) -> str:
    """Three significant digits, as the tables print them."""
    return cell(value, np.nan, False, False, ".3g")


class Facts:
    """Every fact a page can name, computed from the archives under ``root`` (each table once)."""

    def __init__(self, root: Path | str) -> None:
        self.root = Path(root)
        self.archives = archived.archives_in(self.root)

    def folder(self, study: str) -> Path:
        folder = self.root / study
        if folder not in self.archives:
            raise FileNotFoundError(f"a fact names the study {study}, which no archive holds")
        return folder

    @cache  # noqa: B019 -- one Facts per page fill
    def budget(self, study: str, variant: str) -> pd.DataFrame:
        table = archived.budget_of(self.folder(study), self.archives, variant)[1]
        return table.set_index(["model", "metric"])

    @cache  # noqa: B019
    def runs(self, study: str) -> pd.DataFrame:
        return archived.study_runs(self.folder(study), self.archives)

    def row(self, table: pd.DataFrame, key: tuple | str | float, what: str) -> pd.Series:
        if key not in table.index:
            raise ValueError(f"a fact names {what} {key}, which its table does not hold")
        return table.loc[key]

    def fact_budget(self, study: str, variant: str, model: str, metric: str, field: str) -> str:
        row = self.row(self.budget(study, variant), (model, metric), "the budget row")
        fields: dict[str, Callable[[], str]] = {
            "largest": lambda: number(row["largest"]),
            "budget": lambda: budget_text(row["largest_budget"]),
            "seeds": lambda: str(int(row["seeds"])),
            "trend": lambda: interval_text(row["at_paper_budget"], row["low"], row["high"]),
            "trend_all": lambda: interval_text(
                row["all_at_paper_budget"], row["all_low"], row["all_high"]
            ),
            "verdict": lambda: str(row["verdict"]),
        }
        return pick(fields, field)

    @cache  # noqa: B019
    def paper(self, study: str, variant: str) -> pd.DataFrame:
        """The paper's Table 1 beside the study, one row per configuration it names."""
        table = comparison(self.runs(study), variant)
        return table.assign(run_model=paper_table1()["run_model"]).drop_duplicates("run_model")

    def fact_paper(self, study: str, variant: str, model: str, metric: str, field: str) -> str:
        table = self.paper(study, variant)
        row = self.row(table.set_index("run_model"), model, "the paper's row")
        fields: dict[str, Callable[[], str]] = {
            "run": lambda: plus_minus(row[f"{metric}_run"], row[f"{metric}_run_std"]),
            "ratio": lambda: f"{row[f'{metric}_ratio']:.2f}",
            "paper": lambda: number(row[f"{metric}_paper"]),
            "seeds": lambda: str(int(row["seeds"])),
        }
        return pick(fields, field)

    def fact_ratio(self, study: str, variant: str, first: str, second: str, metric: str) -> str:
        if study == "paper":
            paper = paper_table1().drop_duplicates("run_model").set_index("run_model")
            values = paper[COMPARED[metric]]
        else:
            runs = self.runs(study)
            values = runs[runs["variant"] == variant].groupby("model")[metric].mean()
        for model in (first, second):
            if model not in values.index:
                raise ValueError(f"a fact names the model {model}, which {study} lacks")
        return f"{values[first] / values[second]:.2f}"

    def fact_claim(self, study: str, variant: str, claim: str, field: str) -> str:
        table = claims(self.runs(study), variant).set_index("claim")
        row = self.row(table, claim, "the claim")
        fields: dict[str, Callable[[], str]] = {
            "verdict": lambda: verdict_text(row),
            "margin": lambda: number(row["margin"]),
            "spread": lambda: number(row["spread"]),
            "measured": lambda: str(row["measured"]),
        }
        return pick(fields, field)

    @cache  # noqa: B019
    def families(self, study: str, variant: str) -> pd.DataFrame:
        return families_table(self.runs(study), variant)

    def families_row(self, study: str, variant: str, name: str, selection: str) -> pd.Series:
        table = self.families(study, variant)
        chosen = table["selection"].str.split(", ").map(lambda picked: selection in picked)
        rows = table[(table["family"] == name) & chosen]
        if rows.empty:
            raise ValueError(f"a fact names {name}'s {selection!r}, which the table lacks")
        return rows.iloc[0]

    def fact_families(self, study: str, variant: str, name: str, selection: str, field: str) -> str:
        row = self.families_row(study, variant, name, selection)
        fields: dict[str, Callable[[], str]] = {
            m: partial(plus_minus, row[m], row[f"{m}_std"]) for m in FAMILY_METRICS
        }
        fields |= {"configuration": lambda: str(row["configuration"])}
        fields |= {"seeds": lambda: f"{row['seeds']:.0f}"}
        vae = self.families_row(study, variant, "VAE", "nearest the VAE's KL")
        summary = self.summary(study, variant)
        fields |= {
            f"against-VAE:{m}": partial(against, row, vae, m, seed_spread(summary, m))
            for m in FAMILY_METRICS
        }
        return pick(fields, field)

    @cache  # noqa: B019
    def summary(self, study: str, variant: str) -> pd.DataFrame:
        """The variant's completed final models summarised over seeds, as the tables are."""
        runs = self.runs(study)
        return by_configuration(runs[runs["variant"] == variant])

    def fact_model(self, study: str, variant: str, model: str, metric: str) -> str:
        summary = self.summary(study, variant)
        rows = summary[summary["model"] == model]
        if rows.empty or metric not in rows.columns:
            raise ValueError(f"a fact names {model}'s {metric} on {variant}, which {study} lacks")
        return plus_minus(rows[metric].iloc[0], rows[f"{metric}_std"].iloc[0])

    def fact_matched(self, study: str, variant: str, beta: str, field: str) -> str:
        table = kl_matched(self.runs(study), variant).set_index("beta_paper")
        row = self.row(table, float(beta), "the paper's beta-VAE point at beta")
        columns = [c for c in table.columns if c != "extrapolated"]
        return pick({c: partial(number, row[c]) for c in columns}, field)

    def fact_distance(self, study: str, variant: str, metric: str) -> str:
        table = self.paper(study, variant)
        if f"{metric}_ratio" not in table.columns:
            raise ValueError(f"a fact names the metric {metric}, which the paper's table lacks")
        ratios = table[f"{metric}_ratio"].to_numpy(float)
        ratios = ratios[np.isfinite(ratios) & (ratios > 0)]
        return f"{np.abs(np.log(ratios)).mean():.2f}"

    @cache  # noqa: B019
    def judged(self) -> pd.DataFrame:
        return prediction.judged(self.root)

    def fact_prediction(self, *args: str) -> str:
        table = self.judged()
        if args == ("hits",):
            judged = table[table["outcome"].isin(["hit", "miss"])]
            if judged.empty:
                return "not yet run"
            return f"{(judged['outcome'] == 'hit').sum()} of {len(judged)} predictions hit"
        model, metric, field = args
        row = self.row(table.set_index(["model", "metric"]), (model, metric), "the prediction")
        fields: dict[str, Callable[[], str]] = {
            "predicted": lambda: interval_text(row["predicted"], row["low"], row["high"]),
            "measured": lambda: number(row["measured"]),
            "outcome": lambda: str(row["outcome"]),
        }
        return pick(fields, field)

    def __call__(self, key: str) -> str:
        kind, *args = shlex.split(key)
        method = getattr(self, f"fact_{kind}", None)
        if method is None:
            raise ValueError(f"a fact of kind {kind!r}: expected one of {', '.join(KINDS)}")
        try:
            return method(*args)
        except TypeError as err:
            raise ValueError(f"the fact {key!r} has the wrong number of arguments") from err


KINDS = (
    "budget",
    "paper",
    "ratio",
    "claim",
    "families",
    "model",
    "matched",
    "distance",
    "prediction",
)


def pick(fields: dict[str, Callable[[], str]], field: str) -> str:
    if field not in fields:
        raise ValueError(f"a fact's field {field!r}: expected one of {', '.join(fields)}")
    return fields[field]()


def against(row: pd.Series, reference: pd.Series, metric: str, grid: float = np.nan) -> str:
    """``row``'s ``metric`` beside ``reference``'s, judged as the claims are (RESOLVE standard
    deviations) by the larger seed spread of the two (the reference's where the row has one
    seed): within it, above or below; unresolved without a spread. Where the ``grid``'s
    yardstick (the largest spread of any configuration) reads otherwise, it says so (fragile)."""
    spread = np.fmax(reference[f"{metric}_std"], row.get(f"{metric}_std", np.nan))
    margin = row[metric] - reference[metric]
    judged = beside_vae(margin, spread)
    if pd.isna(spread) or pd.isna(grid):  # no yardstick to set beside it
        return judged
    by_grid = beside_vae(margin, max(grid, spread))
    return (
        judged
        if by_grid == judged
        else f"{judged} (fragile: {by_grid} by the grid's largest spread)"
    )


def beside_vae(margin: float, spread: float) -> str:
    if pd.isna(spread):
        return "not resolved (no seed spread)"
    if abs(margin) <= RESOLVE * spread:
        return f"within {RESOLVE:g} seed sds of the VAE's"
    return f"{'above' if margin > 0 else 'below'} the VAE's by more than {RESOLVE:g} seed sds"


def plus_minus(value: float, spread: float) -> str:
    """Mean ± sd over seeds (the mean alone with one seed), as the tables print it."""
    return "not run" if pd.isna(value) else cell(value, spread, False, False, ".3g")
