"""The budget curves and the archives they read, on planted studies."""

import json
import subprocess

import numpy as np
import pandas as pd
import pytest
from matplotlib.collections import PathCollection
from PIL import Image
from scipy import stats

from armvae.records.archive import (
    Machine,
    Study,
    commit_of,
    compact_png,
    join_seeds,
    load_study,
    write_archive,
)
from armvae.report import budget, trends
from armvae.report.figures import budget as budget_figure
from armvae.report.figures import style
from armvae.study import model_name, training_choices

BUDGETS = (1, 2, 3, 5, 7, 10)  # epochs of the planted study
N_TRAIN = 700_000
WOBBLE = np.array([1.01, 0.99, 1.01, 0.99, 1.01, 0.99])  # a planted scatter about each trend


def planted_metrics(epochs=BUDGETS) -> pd.DataFrame:
    """An AE whose MAE follows a power law that reaches the paper's 0.022 at its budget, and a
    VAE (1, 0) whose mean correlation stays at 0.3 whatever the budget (the paper: 0.39)."""
    seen = np.array(epochs, dtype=float) * N_TRAIN
    mae = 0.022 * (seen / trends.PAPER_BUDGET) ** -0.3 * WOBBLE[: len(epochs)]
    rows = []
    for e, m, w in zip(epochs, mae, WOBBLE, strict=False):
        base = {
            "config": "planted",
            "variant": "2d",
            "seed": 0,
            "setting": "baseline",
            "status": "completed",
            "epoch": e,
            "final": e == epochs[-1],
        }
        rows.append(
            base
            | {
                "model": "ae",
                "families": "AE",
                "beta": None,
                "gamma": None,
                "recon_mae": m,
                "mean_corr": 0.5,
            }
        )
        rows.append(
            base
            | {
                "model": model_name(1.0, 0.0),
                "families": "VAE",
                "beta": 1.0,
                "gamma": 0.0,
                "recon_mae": 0.2,
                "kl_latent": 24.0 * w,
                "mean_corr": 0.3 * w,
                "probe_corr": 0.45 * w,
            }
        )
    rows.append(rows[-1] | {"model": "pca", "families": "references", "mean_corr": 0.9})
    return pd.DataFrame(rows)


def table_of(metrics) -> pd.DataFrame:
    curve = budget.points(metrics, "planted", N_TRAIN)
    return budget.budget_table(curve, "2d").set_index(["model", "metric"])


def test_points_are_the_papers_configurations_at_their_trajectories_seen():
    curve = budget.points(planted_metrics(), "planted", N_TRAIN)
    assert set(curve["model"]) == {"ae", "vae_beta1_gamma0"}  # no reference encoder
    ae = curve[curve["model"] == "ae"]
    assert list(ae["seen"]) == [e * N_TRAIN for e in BUDGETS]
    assert (curve["study"] == "planted").all()


def test_a_power_law_that_reaches_the_paper_closes_and_a_flat_metric_does_not():
    table = table_of(planted_metrics())
    mae = table.loc[("ae", "recon_mae")]
    assert mae["at_paper_budget"] == pytest.approx(0.022, rel=0.03)
    assert mae["low"] < 0.022 < mae["high"] and mae["fit_points"] == trends.FIT_POINTS
    assert mae["all_fit_points"] == len(BUDGETS) and mae["seeds"] == 1
    assert mae["verdict"] == "closes by 7e7"
    corr = table.loc[("vae_beta1_gamma0", "mean_corr")]
    assert corr["at_paper_budget"] == pytest.approx(0.3, abs=0.02)
    assert corr["verdict"] == "does not close by 7e7"  # the paper's 0.39, far outside
    # the probe reading is compared with the paper's one mean correlation too
    assert table.loc[("vae_beta1_gamma0", "probe_corr"), "paper"] == 0.39
    # a metric the paper does not report, and one a configuration lacks
    assert table.loc[("ae", "mean_corr"), "paper"] == 0.64
    assert ("ae", "kl_latent") not in table.index


def test_with_too_few_budgets_there_is_no_trend_and_no_verdict():
    table = table_of(planted_metrics(epochs=(1, 2)))
    assert table["at_paper_budget"].isna().all()
    assert set(table["verdict"]) == {"not resolved"}
    assert "–" in budget.formatted(table.reset_index()).to_string()


def test_the_trend_verdict_rule():
    fitted = trends.Trend(slope=-1.0, at_paper=1.0, low=0.5, high=1.5, points=5, seeds=1)
    assert trends.trend_verdict(1.2, 3.0, fitted) == "closes by 7e7"
    assert trends.trend_verdict(2.0, 3.0, fitted) == "does not close by 7e7"
    assert trends.trend_verdict(1.2, 1.4, fitted) == "not resolved"  # measured already inside
    assert trends.trend_verdict(1.2, 3.0, None) == "not resolved"


SEEN = np.array([7e5, 1.4e6, 2.1e6, 3.5e6, 4.9e6, 7e6])


def test_a_value_already_past_the_papers_in_the_budgets_direction_has_passed():
    """A VAE's MAE below the paper's at every budget and falling: more budget takes it further,
    so no trend can "close" or "not close" it."""
    mae = 0.09 * (SEEN / SEEN[0]) ** -0.1
    said = trends.verdict(0.097, SEEN, mae, "recon_mae", np.nan, {w: None for w in trends.WINDOWS})
    assert said == "passed at 7e5"
    # one that crosses the paper's on the way passes where it stays beyond
    crossing = 0.12 * (SEEN / SEEN[0]) ** -0.2
    assert trends.measured_verdict(0.097, SEEN, crossing, "recon_mae", np.nan) == "passed at 2.1e6"
    # still on the paper's far side, moving towards it: not passed
    assert trends.measured_verdict(0.05, SEEN, crossing, "recon_mae", np.nan) is None


def test_a_flat_metric_has_no_direction_and_noise_passes_nothing():
    flat = 0.41 * np.array([1.01, 0.99, 1.0, 1.01, 0.99, 1.002])
    assert trends.direction(SEEN, flat, "probe_corr") == 0
    assert trends.measured_verdict(0.49, SEEN, flat, "probe_corr", np.nan) is None


def test_a_value_within_two_seed_spreads_of_the_papers_is_matched():
    kl = 28.5 * np.ones(len(SEEN))
    spread = 0.035  # of the log KL
    assert trends.measured_verdict(30.09, SEEN, kl, "kl_latent", spread) == "matched at 7e6"
    assert trends.measured_verdict(30.09, SEEN, kl, "kl_latent", spread / 2) is None


def test_two_windows_that_disagree_make_a_verdict_fragile():
    """The five largest budgets carry the MAE to the paper's; every budget, with a first point
    far below the others' law, does not."""
    mae = 0.022 * (SEEN / trends.PAPER_BUDGET) ** -0.3 * np.array([1, 1.01, 0.99, 1.01, 0.99, 1.0])
    mae[0] = 0.03
    group = pd.DataFrame({"seed": 0, "seen": SEEN, "recon_mae": mae})
    fitted = {w: trends.seed_trend(group, "recon_mae", w, np.nan) for w in trends.WINDOWS}
    said = trends.verdict(0.022, SEEN, mae, "recon_mae", np.nan, fitted)
    assert said == ("fragile: closes by 7e7 (5 largest budgets), not resolved (every budget)")


def test_a_correlation_trend_stays_below_one():
    """A correlation rising fast in log budget: a line on its own scale would pass 1 at the
    paper's budget, one on Fisher's z does not."""
    corr = np.array([0.80, 0.86, 0.89, 0.92, 0.935, 0.95])
    straight = np.polyval(np.polyfit(np.log10(SEEN), corr, 1), np.log10(trends.PAPER_BUDGET))
    assert straight > 1
    fitted = trends.combine([trends.fit(SEEN, corr, "probe_corr", "all")], "probe_corr")
    assert 0.95 < fitted.at_paper < 1 and fitted.high < 1
    assert trends.fit(SEEN, np.full(6, 3.0), "active_units", "all") is None  # a count: no trend


def test_seeds_widen_the_interval_and_one_seed_is_held_to_the_seed_spread():
    one = trends.Fit(centre=0.0, half=0.01, slope=-0.3, points=5)
    alone = trends.combine([one], "recon_mae", floor=0.05)
    assert np.log(alone.high) == pytest.approx(2 * 0.05) and alone.seeds == 1
    assert np.log(trends.combine([one], "recon_mae").high) == pytest.approx(0.01)
    seeds = [trends.Fit(c, 0.01, -0.3, 5) for c in (-0.1, 0.0, 0.1)]
    three = trends.combine(seeds, "recon_mae", floor=0.05)
    between = stats.t.ppf(0.975, 2) * 0.1
    assert np.log(three.high) == pytest.approx(np.sqrt(0.01**2 + between**2))
    assert three.at_paper == pytest.approx(1.0) and three.seeds == 3


def test_a_run_two_studies_trained_alike_is_one_point():
    """The same config and seed give the same numbers: a study that trains the AE again beside
    new configurations adds no second AE point to the trend."""
    first = budget.points(planted_metrics(), "first", N_TRAIN)
    again = first[first["epoch"] == BUDGETS[-1]].assign(study="again")
    curve = budget.join_points([first, again])
    assert len(curve) == len(first) and set(curve["study"]) == {"first"}
    other = again.assign(recon_mae=again["recon_mae"] * 1.5)  # another run at that budget
    assert len(budget.join_points([first, other])) == len(first) + len(other)


def test_studies_at_one_budget_keep_a_column_each():
    long = budget.points(planted_metrics(), "long", N_TRAIN)
    short = budget.points(planted_metrics(epochs=(1, 20)), "short", N_TRAIN // 20)
    short["recon_mae"] *= 3
    table = budget.budget_table(pd.concat([long, short]), "2d").set_index(["model", "metric"])
    ae = table.loc[("ae", "recon_mae")]
    assert ae["7e5 (long)"] == pytest.approx(planted_metrics()["recon_mae"].iloc[0])
    short_ae = planted_metrics(epochs=(1, 20)).query("model == 'ae' and epoch == 20")
    assert ae["7e5 (short)"] == pytest.approx(3 * short_ae["recon_mae"].iloc[0])
    assert "7e5" not in table.columns and "7e6" in table.columns


def test_points_far_below_the_papers_budget_give_no_trend():
    """Two decades at most (``REACH``): the largest budget here is 1e-3 of the paper's."""
    curve = budget.points(planted_metrics(), "planted", N_TRAIN // 1000)
    table = budget.budget_table(curve, "2d")
    assert table["at_paper_budget"].isna().all() and (table["fit_points"] == 0).all()
    assert set(table["verdict"]) == {"not resolved"}


def test_the_budget_figure_leaves_out_the_configurations_without_a_trend():
    near = budget.points(planted_metrics(), "planted", N_TRAIN)
    far = budget.points(planted_metrics(), "small", N_TRAIN // 1000)
    far = far[far["model"] == "ae"].assign(model=model_name(5.0, 0.0))
    curve = pd.concat([near, far], ignore_index=True)
    table = budget.budget_table(curve, "2d")
    assert "beta-VAE (5, 0)" in set(table["label"])  # in the table
    fig = budget_figure.draw(curve, table, trends.PAPER_BUDGET)
    names = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "AE" in names and "VAE (1, 0)" in names and "beta-VAE (5, 0)" not in names
    styles = [line.get_linestyle() for line in fig.axes[0].get_lines()]
    assert styles.count("-") == 2  # not in the figure
    assert fig.get_suptitle() == "studies planted"  # the study of its points alone


def test_a_budget_figure_without_a_trend_says_so_and_names_no_study():
    """The 3d variant has only the default study's points: no trend, no empty frame."""
    curve = budget.points(planted_metrics(), "small", N_TRAIN // 1000)
    fig = budget_figure.draw(curve, budget.budget_table(curve, "2d"), trends.PAPER_BUDGET, "3d")
    (ax,) = fig.axes
    (text,) = ax.texts
    assert not ax.axison and text.get_text().startswith("3d\nno configuration was trained")
    assert "small" not in text.get_text()


def test_the_studies_named_are_those_with_points_of_the_variant():
    curve = pd.concat(
        [
            budget.points(planted_metrics(), "both", N_TRAIN),
            budget.points(planted_metrics(), "only2d", N_TRAIN),
            budget.points(planted_metrics().assign(variant="3d"), "both", N_TRAIN),
        ]
    )
    assert budget.studies_of(curve, "2d") == "both, only2d"
    assert budget.studies_of(curve, "3d") == "both"


def test_the_table_has_a_column_per_budget_and_is_written_whole(tmp_path):
    table = table_of(planted_metrics()).reset_index()
    budget.write_budget_table(table, tmp_path / "budget_2d", "caption")
    text = budget.formatted(table)
    assert [c for c in text.columns if c[0].isdigit()] == [
        trends.budget_text(e * N_TRAIN) for e in BUDGETS
    ]
    markdown = (tmp_path / "budget_2d.md").read_text()
    assert markdown.startswith("caption") and "| closes by 7e7 |" in markdown
    assert len(pd.read_csv(tmp_path / "budget_2d.csv")) == len(table)


CHOICES = {"normalisation": "standardise", "reconstruction": "sum", "decov_on": "z"}


def archive(folder, name="planted", epochs=BUDGETS, **choices) -> Study:
    config = {
        "name": name,
        "variants": ["2d"],
        "training": {"epochs": epochs[-1], **CHOICES, **choices},
        "dataset": {"n_trajectories": 1_000_000, "train_fraction": 0.7},
    }
    study = Study(name, config, "abc", "2026-12-17T00:00:00+00:00", Machine("cpu", (), 2))
    metrics = folder.parent / "results" / "metrics.csv"
    metrics.parent.mkdir(exist_ok=True)
    planted_metrics(epochs).to_csv(metrics, index=False)
    write_archive(folder, study, [], [], [metrics])
    return study


def test_an_archive_keeps_the_study_and_is_replaced_whole(tmp_path):
    folder = tmp_path / "archives" / "planted"
    folder.mkdir(parents=True)
    (folder / "stale.md").write_text("from an earlier archive")
    study = archive(folder)
    assert not (folder / "stale.md").exists()
    assert not list(tmp_path.glob("archives/.*"))  # nothing left beside it
    assert load_study(folder) == study and load_study(folder).n_train == N_TRAIN
    record = json.loads((folder / "study.json").read_text())
    assert record["machine"] == {"cpu": "cpu", "flags": [], "cores": 2}
    curve = budget.archive_points([folder])
    assert list(curve[curve["model"] == "ae"]["seen"]) == [e * N_TRAIN for e in BUDGETS]
    with pytest.raises(FileNotFoundError, match="is not a study archive"):
        load_study(tmp_path)


def test_a_curve_joins_only_the_studies_that_trained_alike(tmp_path):
    """A study that weighs the reconstruction twice is not a point on the curve of one that does
    not; an archive older than the weight trained at 1."""
    weighted = archive(tmp_path / "weighted", reconstruction_weight=2)
    archive(tmp_path / "predates")  # no reconstruction_weight in its config
    plain = training_choices({"training": {**CHOICES, "reconstruction_weight": 1}})
    assert budget.trained_alike(tmp_path / "predates", plain)
    assert not budget.trained_alike(tmp_path / "weighted", plain)
    assert budget.trained_alike(tmp_path / "weighted", training_choices(weighted.config))
    assert budget.training_text(plain) == (
        "normalisation standardise, reconstruction sum, decov_on z, reconstruction_weight 1"
    )


def test_a_studys_archives_at_other_seeds_join_under_its_name(tmp_path):
    base = archive(tmp_path / "weighted", name="weighted", seeds=[0])
    other = tmp_path / "weighted-seed1"
    config = base.config | {"name": "weighted-seed1", "results": "elsewhere"}
    config["training"] = base.config["training"] | {"seeds": [1]}
    seed1 = Study("weighted-seed1", config, "abc", base.date, base.machine)
    metrics = planted_metrics().assign(seed=1)
    metrics["recon_mae"] *= 1.1
    (tmp_path / "results" / "metrics.csv").write_text(metrics.to_csv(index=False))
    write_archive(other, seed1, [], [], [tmp_path / "results" / "metrics.csv"])
    apart = archive(tmp_path / "apart", name="apart", seeds=[0], reconstruction_weight=2)
    joined = join_seeds([other, tmp_path / "weighted", tmp_path / "apart"])
    assert joined == {"apart": [tmp_path / "apart"], "weighted": [tmp_path / "weighted", other]}
    assert apart.name == "apart"
    curve = budget.archive_points([tmp_path / "weighted", other])
    assert set(curve["study"]) == {"weighted"} and set(curve["seed"]) == {0, 1}
    table = budget.budget_table(curve, "2d").set_index(["model", "metric"])
    assert table.loc[("ae", "recon_mae"), "seeds"] == 2
    assert table.loc[("ae", "recon_mae"), "7e6"] == pytest.approx(
        curve[(curve["model"] == "ae") & (curve["epoch"] == 10)]["recon_mae"].mean()
    )
    twice = Study(
        "weighted-again", config | {"name": "weighted-again"}, "abc", base.date, base.machine
    )
    write_archive(
        tmp_path / "weighted-again", twice, [], [], [tmp_path / "results" / "metrics.csv"]
    )
    with pytest.raises(ValueError, match="share a seed"):
        join_seeds([other, tmp_path / "weighted-again"])


def test_an_archived_figure_keeps_its_size_in_fewer_bytes(tmp_path):
    fig = budget_figure.draw(*curve_and_table(), trends.PAPER_BUDGET)
    (png,) = style.save_figure(fig, tmp_path / "budget", formats=("png",))
    compact_png(png, tmp_path / "kept.png")
    with Image.open(png) as full, Image.open(tmp_path / "kept.png") as kept:
        assert kept.size == full.size and kept.mode == "P"
    assert (tmp_path / "kept.png").stat().st_size < png.stat().st_size / 2


def test_the_commit_of_a_folder_outside_git_is_unknown(tmp_path):
    assert commit_of(tmp_path) == "unknown"


def test_a_study_archived_anew_is_not_dirty_for_its_own_old_archive(tmp_path):
    """Snakemake deletes the archive before the job that writes it anew: that is no change to
    the checkout that made the study, any other change to a tracked file is."""

    def git(*args):
        subprocess.run(["git", "-C", str(tmp_path), *args], check=True, capture_output=True)

    archived = tmp_path / "docs" / "results" / "default"
    archived.mkdir(parents=True)
    (archived / "metrics.csv").write_text("old\n")
    (tmp_path / "code.py").write_text("x = 1\n")
    git("init", "-q")
    git("add", ".")
    git("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "planted")
    (archived / "metrics.csv").unlink()
    assert commit_of(tmp_path).endswith("-dirty")
    clean = commit_of(tmp_path, ignoring=archived)
    assert len(clean) == 40 and not clean.endswith("-dirty")
    assert commit_of(tmp_path, ignoring=tmp_path.parent / "elsewhere") == f"{clean}-dirty"
    assert commit_of(archived.parent, ignoring=archived) == clean  # from a folder inside it
    (tmp_path / "code.py").write_text("x = 2\n")
    assert commit_of(tmp_path, ignoring=archived) == f"{clean}-dirty"
    assert commit_of(archived.parent, ignoring=archived) == f"{clean}-dirty"


def curve_and_table():
    curve = budget.points(planted_metrics(), "planted", N_TRAIN)
    return curve, budget.budget_table(curve, "2d")


def test_the_budget_figure_draws_each_configuration_and_the_paper(tmp_path):
    curve, table = curve_and_table()
    fig = budget_figure.draw(curve, table, trends.PAPER_BUDGET, title="planted")
    panels = [ax for ax in fig.axes if ax.get_visible()]
    drawn = [m for m in budget.CURVE_METRICS if m in set(table["metric"])]
    assert [ax.get_ylabel() for ax in panels] == [style.AXIS_LABELS[m] for m in drawn]
    mae = panels[0]
    assert mae.get_xscale() == "log" and mae.get_yscale() == "log"
    # each configuration's curve and its paper value (dashed), the paper's budget (dotted)
    styles = [line.get_linestyle() for line in mae.get_lines()]
    assert styles.count("-") == styles.count("--") == 2 and styles.count(":") == 1
    drawn = [c for c in mae.collections if isinstance(c, PathCollection)]
    assert sum(len(c.get_offsets()) for c in drawn) == 2 * len(BUDGETS)  # every point
    assert len(mae.collections) - len(drawn) == 2  # an interval per configuration
    names = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "study planted" in names and "AE" in names and "VAE (1, 0)" in names
    assert panels[-1].get_xlabel() == "trajectories seen in training"
