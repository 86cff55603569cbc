"""The prediction committed before its runs: computed from the archives, judged on planted runs."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from armvae.report import prediction
from armvae.report.budget import paper_values
from armvae.report.claims import RESOLVE

ROOT = Path(__file__).parents[1]
ARCHIVES = ROOT / "docs" / "results"


def final(model: str, seed: int = 0, **metrics: float) -> dict:
    return {
        "variant": "2d",
        "model": model,
        "families": "VAE",
        "seed": seed,
        "setting": "baseline",
        "status": "completed",
        "final": True,
        **metrics,
    }


def planted_anchors(kl_ratios: dict[str, float], mae_ratio: float) -> pd.DataFrame:
    """Anchors whose KL stands to the paper's by ``kl_ratios`` and whose MAE by ``mae_ratio``
    (correlations at the paper's), one seed each, and an AE the reading leaves out."""
    paper = paper_values()
    rows = [final("ae", recon_mae=1.0, mean_corr=1.0, probe_corr=1.0) | {"families": "AE"}]
    for model, ratio in kl_ratios.items():
        values = {m: paper.loc[model, m] for m in prediction.PREDICTED}
        values |= {"kl_latent": values["kl_latent"] * ratio}
        values |= {"recon_mae": values["recon_mae"] * mae_ratio}
        rows.append(final(model, **values))
    return pd.DataFrame(rows)


def planted_spread(sd_log: float) -> pd.DataFrame:
    """Three seeds of one configuration whose log metrics are ``-sd, 0, +sd`` about 1 (a
    standard deviation over seeds of ``sd``), and one configuration of one seed."""
    rows = [
        final("vae_beta1_gamma0", seed, **dict.fromkeys(prediction.PREDICTED, np.exp(d * sd_log)))
        for seed, d in enumerate((-1, 0, 1))
    ]
    return pd.DataFrame(
        [*rows, final("vae_beta5_gamma0", **dict.fromkeys(prediction.PREDICTED, 9))]
    )


def test_the_kl_is_predicted_at_the_papers_value_with_the_tolerance_of_both_spreads():
    anchors = planted_anchors(
        {"vae_beta1_gamma0": np.exp(0.03), "vae_beta5_gamma0": np.exp(-0.04)}, 0.5
    )
    table = prediction.predict(anchors, planted_spread(0.05)).set_index(["model", "metric"])
    kl = table.loc[("vae_beta1_gamma100", "kl_latent")]
    assert kl["predicted"] == pytest.approx(36.82) and kl["ratio"] == 1
    # the anchors' scatter about the reading's ratio 1: their RMS log ratio over n
    assert kl["scatter"] == pytest.approx(np.sqrt((0.03**2 + 0.04**2) / 2))
    assert kl["seed_spread"] == pytest.approx(0.05)
    assert kl["tolerance"] == pytest.approx(RESOLVE * np.hypot(0.05, kl["scatter"]))
    assert kl["low"] == pytest.approx(36.82 * np.exp(-kl["tolerance"]))
    # the MAE stands to the paper's as at the anchors: their common ratio, no scatter about it
    mae = table.loc[("vae_beta0.1_gamma5", "recon_mae")]
    assert mae["predicted"] == pytest.approx(0.041 * 0.5) and mae["scatter"] == pytest.approx(0)
    assert set(table.index.get_level_values("model")) == {
        "vae_beta1_gamma0.1",
        "vae_beta1_gamma100",
        "vae_beta0.1_gamma5",
    }


def test_a_value_inside_the_tolerance_is_a_hit_and_one_outside_a_miss():
    anchors = planted_anchors({"vae_beta1_gamma0": 1.0, "vae_beta5_gamma0": 1.0}, 1.0)
    table = prediction.predict(anchors, planted_spread(0.05))
    kl = table[table["metric"] == "kl_latent"].set_index("model")
    tolerance = kl["tolerance"].iloc[0]
    measured = pd.DataFrame(
        {"kl_latent": [28.73 * np.exp(0.9 * tolerance), 36.82 * np.exp(-1.1 * tolerance)]},
        index=["vae_beta1_gamma0.1", "vae_beta1_gamma100"],
    )
    judged = prediction.judge(table, measured).set_index(["model", "metric"])["outcome"]
    assert judged[("vae_beta1_gamma0.1", "kl_latent")] == "hit"
    assert judged[("vae_beta1_gamma100", "kl_latent")] == "miss"
    assert judged[("vae_beta0.1_gamma5", "kl_latent")] == "not run"
    assert set(prediction.judge(table, None)["outcome"]) == {"not yet run"}


def test_a_spread_needs_a_configuration_with_several_seeds():
    one_seed = planted_spread(0.05).iloc[[3]]
    with pytest.raises(ValueError, match="no configuration of 2d has several seeds"):
        prediction.log_seed_spread(one_seed, "kl_latent")


def test_the_committed_prediction_is_what_the_archives_give():
    committed = (ROOT / prediction.PREDICTION).read_text()
    assert prediction.prediction_csv(ARCHIVES) == committed, "run: python -m armvae predict"


def test_the_predict_command_checks_its_file(tmp_path):
    out = tmp_path / "p.csv"
    command = [sys.executable, "-m", "armvae", "predict", "--archives", str(ARCHIVES)]
    stale = subprocess.run([*command, "--out", str(out), "--check"], capture_output=True, text=True)
    assert stale.returncode == 2 and "no such file" in stale.stderr.lower()
    subprocess.run([*command, "--out", str(out)], check=True, capture_output=True)
    assert out.read_text() == prediction.prediction_csv(ARCHIVES)
    fresh = subprocess.run([*command, "--out", str(out), "--check"], capture_output=True)
    assert fresh.returncode == 0
