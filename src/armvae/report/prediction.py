"""A prediction written before its runs (docs/method.md §7): what the weight-2 reading says the
paper's configurations not yet trained at the budget scale will measure, the tolerance that counts
as a hit, and the judgement of those runs against it once they are archived.

The reading (the weighted budget study): with the reconstruction weighted twice, this project's
latent KL is the paper's at the paper's own betas. It predicts, for a configuration it was not
fitted on, the paper's latent KL; the other metrics stand to the paper's as they do at the anchors
the reading was found on (the geometric mean of their ratios run / paper at the largest budget).
A metric's tolerance, on the log scale, is ``RESOLVE`` times the root of the sum of squares of
(a) the seed spread: the largest standard deviation of the log metric over seeds among the
default study's configurations with several seeds, and (b) the anchors' scatter about the ratio:
the root mean square of their log ratios' deviations, with one degree of freedom less where the
ratio was fitted. A measured value within the tolerance of the prediction is a hit.

Every input is an archive (docs/results/<study>/); the prediction itself is data, committed before
its runs (``PREDICTION``), and a test checks it is what these functions compute from the archives.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..layout import SPREAD_STUDY
from ..records.archive import load_metrics
from ..study import model_name
from .budget import paper_values, seed_spread, trained
from .claims import RESOLVE
from .render import LABELS, cell, interval_text, markdown_table

PREDICTION = Path("docs/predictions/weight-2.csv")  # the committed prediction
ANCHORS = "budget-weighted"  # the study the reading was found on
PREDICTED_STUDY = "budget-weighted-predicted"  # the study that tests it
VARIANT = "2d"  # the paper's data; every budget-scale study trains it
PREDICTED = ("recon_mae", "kl_latent", "mean_corr", "probe_corr")
READING = {"kl_latent": 1.0}  # the reading's own claim: run / paper = 1
# The paper's configurations that no budget-scale study trained: (beta, gamma)
UNTRAINED = ((1.0, 0.1), (1.0, 100.0), (0.1, 5.0))


@dataclass(frozen=True)
class Basis:
    """What one metric's prediction rests on: the ratio run / paper it predicts and its log
    tolerance, with the two spreads the tolerance adds."""

    metric: str
    ratio: float
    seed_spread: float  # of the log metric
    scatter: float  # the anchors' log ratios about log ratio
    anchors: int

    @property
    def tolerance(self) -> float:
        return RESOLVE * float(np.hypot(self.seed_spread, self.scatter))


def final_rows(metrics: pd.DataFrame, variant: str = VARIANT) -> pd.DataFrame:
    """The completed final models of ``variant``'s trained configurations (baseline setting),
    the mean over seeds per model."""
    rows = trained(metrics, final=True)
    rows = rows[rows["variant"] == variant]
    return rows.groupby("model", sort=False)[list(PREDICTED)].mean()


def anchor_ratios(metrics: pd.DataFrame) -> pd.DataFrame:
    """Per VAE configuration of the paper's that the study trained, each metric's ratio run /
    paper at the study's largest budget (its final models)."""
    paper = paper_values()
    measured = final_rows(metrics)
    models = [m for m in measured.index if m in paper.index and m != "ae"]
    return measured.loc[models] / paper.loc[models, list(PREDICTED)]


def log_seed_spread(metrics: pd.DataFrame, metric: str) -> float:
    """The largest standard deviation over seeds of the log metric among the 2d configurations
    trained with several seeds; refused where none was."""
    spread = seed_spread(metrics, metric, np.log)
    if np.isnan(spread):
        raise ValueError(f"no configuration of {VARIANT} has several seeds of {metric}")
    return spread


def basis(ratios: pd.DataFrame, spread_metrics: pd.DataFrame, metric: str) -> Basis:
    """A metric's ratio (the reading's, else the anchors' geometric mean) and spreads."""
    logs = np.log(ratios[metric].dropna().to_numpy(float))
    fitted = metric not in READING
    centre = logs.mean() if fitted else np.log(READING[metric])
    scatter = np.sqrt(((logs - centre) ** 2).sum() / (len(logs) - fitted))
    return Basis(
        metric,
        float(np.exp(centre)),
        log_seed_spread(spread_metrics, metric),
        float(scatter),
        len(logs),
    )


def predict(anchor_metrics: pd.DataFrame, spread_metrics: pd.DataFrame) -> pd.DataFrame:
    """Per untrained configuration and metric: the paper's value, the predicted value and the
    interval that counts as a hit."""
    ratios = anchor_ratios(anchor_metrics)
    paper = paper_values()
    rows = []
    for metric in PREDICTED:
        rest = basis(ratios, spread_metrics, metric)
        for beta, gamma in UNTRAINED:
            model = model_name(beta, gamma)
            predicted = paper.loc[model, metric] * rest.ratio
            rows.append(
                {
                    "model": model,
                    "label": paper.loc[model, "label"],
                    "metric": metric,
                    "paper": paper.loc[model, metric],
                    "ratio": rest.ratio,
                    "seed_spread": rest.seed_spread,
                    "scatter": rest.scatter,
                    "anchors": rest.anchors,
                    "tolerance": rest.tolerance,
                    "predicted": predicted,
                    "low": predicted * np.exp(-rest.tolerance),
                    "high": predicted * np.exp(rest.tolerance),
                }
            )
    return pd.DataFrame(rows)


def judge(prediction: pd.DataFrame, measured: pd.DataFrame | None) -> pd.DataFrame:
    """The prediction beside the predicted study's final models (None: not yet run): the
    measured value and "hit" where it lies within the tolerance, else "miss"."""
    out = prediction.copy()
    if measured is None:
        out["measured"], out["outcome"] = np.nan, "not yet run"
        return out
    values = [
        measured.loc[m, metric] if m in measured.index and metric in measured else np.nan
        for m, metric in zip(out["model"], out["metric"], strict=True)
    ]
    out["measured"] = values
    off = np.abs(np.log(out["measured"] / out["predicted"]))
    out["outcome"] = np.where(
        out["measured"].isna(), "not run", np.where(off <= out["tolerance"], "hit", "miss")
    )
    return out


def formatted(table: pd.DataFrame) -> pd.DataFrame:
    """The judged prediction as strings."""

    def text(value: float) -> str:
        return cell(value, np.nan, False, False, ".3g")

    return pd.DataFrame(
        {
            "Configuration": table["label"],
            "Metric": [LABELS[m] for m in table["metric"]],
            "Paper": [text(v) for v in table["paper"]],
            "Ratio run / paper": [f"{r:.3g}" for r in table["ratio"]],
            "Predicted [hit interval]": [
                interval_text(p, lo, hi)
                for p, lo, hi in zip(table["predicted"], table["low"], table["high"], strict=True)
            ],
            "Measured": [text(v) for v in table["measured"]],
            "Outcome": table["outcome"],
        }
    )


HEADER = f"""\
# A prediction committed before its runs (armvae.report.prediction, docs/method.md section 7): the
# weight-2 reading's values for the paper's configurations no budget-scale study had trained, from
# the archives {ANCHORS} (the anchors: final models at the largest budget) and {SPREAD_STUDY} (the
# seed spread). A measured value v is a hit where |ln(v / predicted)| <= tolerance, that is
# where low <= v <= high.
# Tested by the study {PREDICTED_STUDY}; rewrite it only with python -m armvae predict.
"""


def prediction_csv(archives: Path | str) -> str:
    """The prediction as the committed file's text, computed from the archives."""
    archives = Path(archives)
    table = predict(load_metrics(archives / ANCHORS), load_metrics(archives / SPREAD_STUDY))
    return HEADER + table.to_csv(index=False, float_format="%.6g")


def read_prediction(path: Path | str) -> pd.DataFrame:
    """The committed prediction."""
    if not Path(path).exists():
        raise FileNotFoundError(f"{path}: no prediction there (python -m armvae predict)")
    return pd.read_csv(path, comment="#")


def judged(archives: Path | str, name: str = PREDICTION.stem) -> pd.DataFrame:
    """The prediction ``name``, committed in ``predictions/`` beside the archives, judged on the
    archive of the study that tests it where that exists."""
    archives = Path(archives)
    folder = archives / PREDICTED_STUDY
    measured = final_rows(load_metrics(folder)) if folder.exists() else None
    return judge(read_prediction(archives.parent / "predictions" / f"{name}.csv"), measured)


def prediction_text(archives: Path | str, name: str) -> str:
    """The results page's block: the judged prediction as a table."""
    return markdown_table(formatted(judged(archives, name)))
