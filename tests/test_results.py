"""Table 1 on a planted table of runs: selection by the mean over seeds, diverged runs left out."""

import numpy as np
import pandas as pd
import pytest
from helpers import ROOT

from armvae.evaluate.catalogue import LABELS
from armvae.report import render, summary, table1
from armvae.study import model_name

FAMILIES = {
    (1.0, 0.0): "VAE;beta-VAE;Decorr VAE",
    (5.0, 0.0): "beta-VAE",
    (1.0, 5.0): "Decorr VAE",
    (5.0, 5.0): "beta-Decorr VAE",
    (9.0, 9.0): "beta-Decorr VAE",
}


def run(beta, gamma, seed, mean_corr, kl, mae, status="completed"):
    families = "AE" if beta is None else FAMILIES[(beta, gamma)]
    model = model_name(beta, gamma)
    row = {
        "config": "test",
        "variant": "3d",
        "model": model,
        "families": families,
        "beta": beta,
        "gamma": gamma,
        "seed": seed,
        "status": status,
        "epochs_completed": 3,
        "diverged_epoch": None,
    }
    if status == "completed":
        row.update(
            {
                "mean_corr": mean_corr,
                "probe_corr": mean_corr + 0.1,
                # a model that collapsed (beta 5 here) keeps 5 of its 15 latents
                "mean_corr_active": mean_corr / 3 if beta == 5.0 else mean_corr,
                "active_units": 5 if beta == 5.0 else 15,
                "kl_latent": kl,
                "recon_mae": mae,
                "mig": 0.1,
                "corr_matrix": np.full((15, 15), mean_corr).tolist(),
            }
        )
    return row


@pytest.fixture
def runs():
    rows = [
        run(None, None, 0, 0.30, None, 0.10),
        run(None, None, 1, 0.32, None, 0.12),
        run(1.0, 0.0, 0, 0.40, 20.0, 0.20),
        run(1.0, 0.0, 1, 0.42, 22.0, 0.22),
        # beta 5: a higher mean mean_corr (0.55) than beta 1 (0.41), with a large spread
        run(5.0, 0.0, 0, 0.90, 10.0, 0.30),
        run(5.0, 0.0, 1, 0.20, 12.0, 0.32),
        run(1.0, 5.0, 0, 0.50, 25.0, 0.25),
        run(1.0, 5.0, 1, 0.50, 27.0, 0.27),
        run(5.0, 5.0, 0, 0.60, 8.0, 0.35),
        run(5.0, 5.0, 1, 0.62, 9.0, 0.36),
        # the best mean_corr of all, had it not diverged in one seed: the other seed still counts
        run(9.0, 9.0, 0, 0.99, 1.0, 0.50),
        run(9.0, 9.0, 1, None, None, None, status="diverged"),
    ]
    return pd.DataFrame(rows)


def test_table1_rows_and_columns(runs):
    t1 = table1.table1(runs, "3d")
    assert list(t1["selection"]) == ["baseline"] * 2 + [
        table1.SELECTIONS[c] for c in summary.CRITERIA for _ in range(3)
    ]
    assert list(t1["model"][:5]) == ["AE", "VAE", "beta-VAE", "Decorr VAE", "beta-Decorr VAE"]
    assert {
        "beta",
        "gamma",
        "recon_mae",
        "recon_mae_std",
        "kl_latent",
        "mean_corr",
        "probe_corr",
        "mean_corr_active",
        "active_units",
        "seeds",
    } <= set(t1.columns)


def test_table1_shows_both_readings_of_the_mean_correlation(runs):
    t1 = table1.table1(runs, "3d").set_index(["selection", "model"])
    picked = t1.loc[("best mean corr.", "beta-VAE")]  # selected by the matched reading
    assert picked["probe_corr"] == pytest.approx(picked["mean_corr"] + 0.1)
    md = table1.to_markdown(t1.reset_index())
    assert "| Mean corr. (matched) | Mean corr. (probe) | Mean corr. (active) |" in md


def test_table1_shows_the_active_units_beside_the_mean_correlation(runs):
    t1 = table1.table1(runs, "3d").set_index(["selection", "model"])
    collapsed = t1.loc[("best mean corr.", "beta-VAE")]  # beta 5, two seeds
    assert collapsed["active_units"] == 5 and collapsed["mean_corr_active"] == pytest.approx(
        0.55 / 3
    )
    assert t1.loc[("baseline", "AE"), "active_units"] == 15
    md = table1.to_markdown(t1.reset_index())
    assert "| Mean corr. (active) | Active units |" in md and "| 5 ± 0 |" in md


def test_selection_uses_the_mean_over_seeds_and_skips_diverged_runs(runs):
    t1 = table1.table1(runs, "3d").set_index(["selection", "model"])
    best_corr = t1.loc["best mean corr."]
    assert best_corr.loc["beta-VAE", "beta"] == 5.0  # mean 0.55 beats 0.41
    assert best_corr.loc["beta-VAE", "mean_corr"] == pytest.approx(0.55)
    assert best_corr.loc["beta-VAE", "mean_corr_std"] == pytest.approx(np.std([0.9, 0.2], ddof=1))
    assert (
        best_corr.loc["beta-Decorr VAE", "beta"] == 9.0
        and best_corr.loc["beta-Decorr VAE", "seeds"] == 1
    )
    assert t1.loc[("best recon. MAE", "beta-Decorr VAE"), "beta"] == 5.0
    assert t1.loc[("best latent KL", "Decorr VAE"), "gamma"] == 0.0  # (1, 0) is in Decorr VAE too
    assert np.isnan(t1.loc[("baseline", "AE"), "kl_latent"])


def test_a_family_with_no_completed_run_is_listed_not_dropped(runs):
    runs.loc[runs["families"] == "beta-Decorr VAE", "status"] = "diverged"
    t1 = table1.table1(runs, "3d")
    rows = t1[t1["model"] == "beta-Decorr VAE"]
    assert (
        len(rows) == 3 and (rows["note"] == "no completed run").all() and rows["beta"].isna().all()
    )
    assert "–" in table1.to_markdown(t1)


def test_a_tied_best_value_is_bold_in_its_own_criterions_row(runs):
    """beta-Decorr VAE (9, 9) is the best by mean correlation and by latent KL: the bold KL
    belongs to the "best latent KL" row, not to the first row that shows the same value."""
    t1 = table1.table1(runs, "3d")
    cells = table1.best_cells(t1)
    assert (t1["kl_latent"] == 1.0).sum() == 2
    assert t1.loc[cells["kl_latent"], "selection"] == table1.SELECTIONS["kl_latent"]
    assert t1.loc[cells["mean_corr"], "selection"] == table1.SELECTIONS["mean_corr"]


def test_markdown_and_latex_mark_the_best_of_each_criterion(runs):
    t1 = table1.table1(runs, "3d")
    md = table1.to_markdown(t1)
    assert "**0.990**" in md and "**1.000**" in md and "**0.110 ± 0.014**" in md
    tex = table1.to_latex(t1, "caption")
    assert "\\toprule" in tex and "\\midrule" in tex and "\\bottomrule" in tex
    assert "\\textbf{0.990}" in tex and "_" not in tex.replace("\\label{tab:results}", "")
    assert "–" not in tex and "±" not in tex  # plain LaTeX, no unicode


def test_columns_that_share_a_label_are_grouped_under_it_in_the_html():
    """The paper side by side: each metric once over its paper, run and ratio columns."""
    text = pd.DataFrame(
        [["AE", "0.022", "0.19", "8.6", "0.6"]],
        columns=["Model", "MAE, paper", "MAE, run", "MAE, ratio", "Kinematic error, recon. (m)"],
    )
    grouped = render.grouped_columns(text)
    assert list(grouped.columns) == [
        ("Model", ""),
        ("MAE", "paper"),
        ("MAE", "run"),
        ("MAE", "ratio"),
        ("Kinematic error, recon. (m)", ""),
    ]
    assert '<th colspan="3" halign="left">MAE</th>' in render.html_table(text, "c")
    plain = pd.DataFrame([["1"]], columns=["Model"])
    assert render.grouped_columns(plain) is plain


def test_the_standard_scores_table_has_table_1_s_rows_with_the_field_s_scores(tmp_path):
    runs = pd.read_csv(ROOT / "docs" / "results" / "default" / "metrics.csv")
    runs = runs[runs["final"]]
    standard = table1.write_standard(runs, "2d", tmp_path / "standard_2d")
    rows = table1.table1(runs, "2d")
    assert list(standard["model"]) == list(rows["model"])  # Table 1's selections
    assert [c for c in standard.columns if c in LABELS] == list(table1.STANDARD)
    assert standard["mig_std"].notna().sum() > 0  # a spread where a configuration has seeds
    text = (tmp_path / "standard_2d.md").read_text()
    assert "| MIG | SAP |" in text
