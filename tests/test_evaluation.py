"""Evaluation of trained runs, and the table that gathers them."""

import json

import numpy as np
import pandas as pd
import pytest
import yaml
from helpers import ROOT

from armvae.dataset import DatasetSpec, generate, load
from armvae.evaluation import aggregate, evaluate, scalar_table
from armvae.files import write_json
from armvae.layout import RunFiles
from armvae.training import train

SETTINGS = {
    **yaml.safe_load((ROOT / "config.yaml").read_text())["evaluation"],
    "metric_samples": 300,
    "dci_trees": 5,
    "prior_samples": 50,
}


@pytest.fixture(scope="module")
def runs(tmp_path_factory, make_run):
    root = tmp_path_factory.mktemp("eval")
    generate(root / "data", DatasetSpec("2d", 1000, 0.7, 100, (0.5, 0.5), 0), config_name="test")
    data = load(root / "data")
    vae = make_run(variant="2d", beta=1.0, gamma=0.0, seed=0)
    paths = {}
    for name, run in (
        ("vae", vae),
        ("ae", make_run(variant="2d", beta=None, gamma=None, seed=0)),
        ("diverged", make_run(variant="2d", gamma=0.0, seed=0, learning_rate=1e12, epochs=4)),
    ):
        files = RunFiles.in_folder(root / name)
        files.model.parent.mkdir()
        train(run, data, files, config_name="test", progress=False)
        paths[name] = files.model
    return data, paths


def test_completed_run_gets_every_metric(runs):
    data, paths = runs
    result = evaluate(paths["vae"], data, SETTINGS, ["VAE", "beta-VAE"])
    assert result["status"] == "completed" and result["families"] == ["VAE", "beta-VAE"]
    assert (result["variant"], result["beta"], result["gamma"], result["seed"]) == (
        "2d",
        1.0,
        0.0,
        0,
    )
    for key in (
        "recon_mae",
        "kl_latent",
        "kl_aggregate",
        "decorrelation",
        "mean_corr",
        "mean_corr_max",
        "mig",
        "sap",
        "dci_disentanglement",
        "dci_completeness",
        "dci_informativeness",
        "kinematic_error_recon",
        "kinematic_error_prior",
    ):
        assert np.isfinite(result[key]), key
    assert {f"recon_mae_{c}" for c in ("x", "y", "q1", "q2", "q3")} <= result.keys()
    assert "recon_mae_z" not in result
    assert np.array(result["corr_matrix"]).shape == (15, 15)
    assert len(result["traversal_scores"]) == 15
    assert 0 <= result["mean_corr"] <= result["mean_corr_max"] <= 1
    json.dumps(result, allow_nan=False)  # strict JSON: no NaN or infinity


def test_evaluation_is_reproducible(runs):
    data, paths = runs
    assert evaluate(paths["vae"], data, SETTINGS, ["VAE"]) == evaluate(
        paths["vae"], data, SETTINGS, ["VAE"]
    )


def test_ae_has_no_latent_kl_but_an_aggregate_kl(runs):
    data, paths = runs
    result = evaluate(paths["ae"], data, SETTINGS, ["AE"])
    assert result["kl_latent"] is None and result["kl_aggregate"] > 0


def test_diverged_run_gets_a_file_that_says_so(runs):
    data, paths = runs
    result = evaluate(paths["diverged"], data, SETTINGS, ["VAE"])
    assert result["status"] == "diverged" and result["diverged_epoch"] >= 1
    assert "mean_corr" not in result


def test_aggregate_has_one_row_per_run(runs, tmp_path):
    data, paths = runs
    files = []
    for name, families in (("vae", ["VAE", "beta-VAE"]), ("ae", ["AE"]), ("diverged", ["VAE"])):
        files.append(tmp_path / f"{name}.json")
        write_json(evaluate(paths[name], data, SETTINGS, families), files[-1])
    results = aggregate(files)
    assert [r["model"] for r in results] == ["vae_beta1_gamma0", "ae", "vae_beta1_gamma0"]
    table = scalar_table(results)
    table.to_csv(tmp_path / "metrics.csv", index=False)
    read = pd.read_csv(tmp_path / "metrics.csv")
    assert len(read) == 3 and list(read.columns[:8]) == [
        "config",
        "variant",
        "model",
        "families",
        "beta",
        "gamma",
        "seed",
        "status",
    ]
    assert read.loc[0, "families"] == "VAE;beta-VAE"
    assert read["status"].tolist() == ["completed", "completed", "diverged"]
    assert np.isnan(read.loc[2, "mean_corr"]) and np.isnan(read.loc[1, "kl_latent"])
    assert "corr_matrix" not in read.columns


def test_corrupt_checkpoint_is_named(runs, tmp_path):
    data, paths = runs
    broken = tmp_path / "model.pt"
    broken.write_bytes(paths["vae"].read_bytes()[:1000])
    with pytest.raises(ValueError, match="model.pt is not a readable model checkpoint"):
        evaluate(broken, data, SETTINGS, ["VAE"])
