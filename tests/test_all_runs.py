"""Every run in one browsable table (armvae.report.all_runs): what it holds, and that the page
works without a network."""

import re

import numpy as np
import pandas as pd
import pytest

from armvae.evaluate.catalogue import LABELS
from armvae.report.all_runs import all_runs, browsable_html, shown, write_all_runs


def run(model, variant="2d", families="beta-VAE", beta=5.0, seed=0, final=True, **metrics):
    return {
        "config": "t",
        "variant": variant,
        "model": model,
        "families": families,
        "beta": beta,
        "gamma": 0.0 if beta == beta else np.nan,
        "seed": seed,
        "setting": "baseline",
        "status": "completed",
        "final": final,
        "epoch": 2,
        "recon_mae": 0.123456789,
        "mig": 0.05,
        "sap": 0.01,
        "dci_disentanglement": 0.2,
        "recon_mae_x": 0.1,  # a channel's part of a metric, not a metric of the catalogue
        **metrics,
    }


RUNS = pd.DataFrame(
    [
        run("pca", families="references", beta=np.nan),
        run("vae_beta5_gamma0", seed=1),
        run("vae_beta5_gamma0", seed=0),
        run("vae_beta5_gamma0", seed=0, final=False),  # a snapshot
        run("ae", families="AE", beta=np.nan),
        run("vae_beta1_gamma0", families="VAE;beta-VAE;Decorr VAE", beta=1.0),
        run("ae", variant="3d", families="AE", beta=np.nan),
    ]
)


def test_a_row_per_final_model_with_every_metric_of_the_catalogue_references_last():
    table = all_runs(RUNS)
    assert list(zip(table["variant"], table["model"], table["seed"], strict=True)) == [
        ("2d", "ae", 0),
        ("2d", "vae_beta1_gamma0", 0),
        ("2d", "vae_beta5_gamma0", 0),
        ("2d", "vae_beta5_gamma0", 1),
        ("2d", "pca", 0),
        ("3d", "ae", 0),
    ]
    assert list(table.columns) == [
        "variant", "families", "model", "beta", "gamma", "seed", "setting", "status",
        "recon_mae", "mig", "sap", "dci_disentanglement",
    ]  # fmt: skip
    assert table["recon_mae"].iloc[0] == 0.123456789  # every digit, for the CSV


def test_the_shown_table_names_metrics_by_their_labels_rounded_and_families_listed():
    table = shown(all_runs(RUNS))
    assert LABELS["recon_mae"] in table.columns and "recon_mae" not in table.columns
    assert table[LABELS["recon_mae"]].iloc[0] == pytest.approx(0.1235, abs=0)
    assert table["families"].iloc[1] == "VAE, beta-VAE, Decorr VAE"


def test_the_page_holds_datatables_itself_and_every_run(tmp_path):
    page = browsable_html(all_runs(RUNS), "All runs of config t")
    assert not re.search(r"<script[^>]+src=|<link[^>]+href=\"?https?:", page)  # offline
    assert "All runs of config t" in page and "vae_beta1_gamma0" in page
    written = write_all_runs(tmp_path / "all_runs", RUNS, "All runs")
    assert len(pd.read_csv(tmp_path / "all_runs.csv")) == len(written) == 6
    assert (tmp_path / "all_runs.html").read_text().startswith("<!DOCTYPE html>")
