"""Evaluation of trained runs, and the table that gathers them."""

import json
from types import SimpleNamespace

import numpy as np
import pandas as pd
from helpers import EVALUATION_SETTINGS

from armvae.data.dataset import Normalisation
from armvae.evaluate.metrics_table import aggregate, scalar_table
from armvae.evaluate.scoring import evaluate, score, traversal_paths, traversal_trajectories
from armvae.files import write_json
from armvae.model.checkpoint import load_trained


def final(rows: list[dict]) -> dict:
    """The final model's row of a run's metrics."""
    assert [row["final"] for row in rows] == [False] * (len(rows) - 1) + [True]
    return rows[-1]


def test_completed_run_gets_every_metric(trained_2d):
    data, paths = trained_2d
    result = final(evaluate(paths["vae"], data, EVALUATION_SETTINGS, ["VAE", "beta-VAE"]))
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
        "mean_corr_active",
        "mean_corr_max",
        "probe_corr",
        "probe_corr_trees",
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
    probes = np.array(result["probe_corr_factors"])
    assert probes.shape == (15,) and result["probe_corr"] == probes.mean()
    assert len(result["probe_corr_trees_factors"]) == 15
    assert 0 <= result["mean_corr"] <= result["mean_corr_max"] <= 1
    assert 0 <= result["mean_corr_active"] <= result["mean_corr"]
    assert result["active_units"] == len(result["active_latents"]) <= 15
    json.dumps(result, allow_nan=False)  # strict JSON: no NaN or infinity


def test_probe_matching_makes_mean_corr_the_probe_reading(trained_2d):
    """``evaluation.matching: probe`` scores mean_corr as probe_corr; every other metric as
    the default reading scores it."""
    data, paths = trained_2d
    default = final(evaluate(paths["vae"], data, EVALUATION_SETTINGS, ["VAE"]))
    probe = final(
        evaluate(paths["vae"], data, EVALUATION_SETTINGS | {"matching": "probe"}, ["VAE"])
    )
    assert probe["mean_corr"] == probe["probe_corr"] == default["probe_corr"]
    assert probe["mean_corr_active"] <= probe["mean_corr"] + 1e-12
    changed = {k for k in default if default[k] != probe[k]}
    assert changed <= {"mean_corr", "mean_corr_active"}


def test_evaluation_is_reproducible(trained_2d):
    data, paths = trained_2d
    assert evaluate(paths["vae"], data, EVALUATION_SETTINGS, ["VAE"]) == evaluate(
        paths["vae"], data, EVALUATION_SETTINGS, ["VAE"]
    )


def test_ae_has_no_latent_kl_but_an_aggregate_kl(trained_2d):
    data, paths = trained_2d
    result = final(evaluate(paths["ae"], data, EVALUATION_SETTINGS, ["AE"]))
    assert result["kl_latent"] is None and result["kl_aggregate"] > 0


def test_a_kept_snapshot_is_scored_as_its_own_row_before_the_final_one(trained_2d):
    """The VAE kept its first epoch's weights: a row of epoch 1 with every metric, computed
    from those weights (not the final ones); the AE kept none."""
    data, paths = trained_2d
    snapshot, last = evaluate(paths["vae"], data, EVALUATION_SETTINGS, ["VAE"])
    assert (snapshot["epoch"], snapshot["final"], last["epoch"], last["final"]) == (
        1,
        False,
        2,
        True,
    )
    assert snapshot.keys() == last.keys()
    assert snapshot["recon_mae"] != last["recon_mae"]
    trained = load_trained(paths["vae"])
    by_hand = score(trained.at(1), data, EVALUATION_SETTINGS)
    assert {k: snapshot[k] for k in by_hand} == by_hand
    assert [r["epoch"] for r in evaluate(paths["ae"], data, EVALUATION_SETTINGS, ["AE"])] == [2]


def test_aggregate_has_one_row_per_run_and_snapshot(trained_2d, tmp_path):
    data, paths = trained_2d
    files = []
    for name, families in (("vae", ["VAE", "beta-VAE"]), ("ae", ["AE"]), ("diverged", ["VAE"])):
        files.append(tmp_path / f"{name}.json")
        write_json(evaluate(paths[name], data, EVALUATION_SETTINGS, families), files[-1])
    results = aggregate(files)
    assert [(r["model"], r["epoch"]) for r in results] == [
        ("vae_beta1_gamma0", 1),
        ("vae_beta1_gamma0", 2),
        ("ae", 2),
        ("vae_beta1_gamma0", 0),
    ]
    table = scalar_table(results)
    table.to_csv(tmp_path / "metrics.csv", index=False)
    read = pd.read_csv(tmp_path / "metrics.csv")
    assert read["final"].tolist() == [False, True, True, True]
    read = read[read["final"]].reset_index(drop=True)
    assert len(read) == 3 and list(read.columns[:9]) == [
        "config",
        "variant",
        "model",
        "families",
        "beta",
        "gamma",
        "seed",
        "setting",
        "status",
    ]
    assert (read["setting"] == "baseline").all()
    assert read.loc[0, "families"] == "VAE;beta-VAE"
    assert read["status"].tolist() == ["completed", "completed", "diverged"]
    assert np.isnan(read.loc[2, "mean_corr"]) and np.isnan(read.loc[1, "kl_latent"])
    assert "corr_matrix" not in read.columns


def test_metrics_read_a_sample_z_only_where_asked_and_only_for_a_vae(trained_2d):
    data, paths = trained_2d
    sampled = {**EVALUATION_SETTINGS, "code": "z", "reconstruct_from": "z"}
    vae_mu = final(evaluate(paths["vae"], data, EVALUATION_SETTINGS, ["VAE"]))
    vae_z = final(evaluate(paths["vae"], data, sampled, ["VAE"]))
    assert vae_z["corr_matrix"] != vae_mu["corr_matrix"]
    assert vae_z["recon_mae"] > vae_mu["recon_mae"]  # decoding a noisy sample reconstructs worse
    assert vae_z["kl_latent"] == vae_mu["kl_latent"]  # the posterior itself is unchanged
    ae = [evaluate(paths["ae"], data, s, ["AE"]) for s in (EVALUATION_SETTINGS, sampled)]
    assert ae[0] == ae[1]  # the AE has no posterior to sample: its z is mu


class PlantedDecoder:
    """Decodes a code to its first latent in every channel and time step, scaled by 2 on the way
    back to metres and radians."""

    latent_dim = 2
    normalisation = Normalisation(np.zeros(5, dtype=np.float32), np.full(5, 2, dtype=np.float32))

    def decode_flat(self, z: np.ndarray) -> np.ndarray:
        return np.repeat(z[:, :1], 4 * 5, axis=1)


def test_a_traversal_decodes_whole_trajectories_and_its_paths_are_their_end_effector():
    data = SimpleNamespace(meta={"timesteps": 4, "channels": ["x", "y", "q1", "q2", "q3"]})
    values = np.array([-1.0, 0.5])
    swept = traversal_trajectories(PlantedDecoder(), data, 0, values)
    np.testing.assert_array_equal(swept, np.broadcast_to(2 * values[:, None, None], (2, 4, 5)))
    np.testing.assert_array_equal(
        traversal_paths(PlantedDecoder(), data, 0, values), swept[..., :2]
    )
    assert not traversal_trajectories(PlantedDecoder(), data, 1, values).any()  # z[0] stays 0
