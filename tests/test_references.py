"""Reference encoders on a dataset whose truth is known: its joint angles are a linear mix of
uniform factors, so FastICA of the joint channels recovers the factors; random codes recover
nothing; every encoder is scored with the same metrics as a trained run."""

import pytest
import yaml
from helpers import EVALUATION_SETTINGS, SCHEMA

from armvae.data.dataset import load
from armvae.evaluate import references
from armvae.evaluate.metrics_table import REFERENCES
from armvae.evaluate.scoring import score


@pytest.fixture(scope="module")
def scores(data_dir) -> dict:
    data = load(data_dir)
    fitted = {name: references.fit(name, data, 15, 5000, 0, "standardise") for name in REFERENCES}
    return {name: score(coder, data, EVALUATION_SETTINGS) for name, coder in fitted.items()}


def test_ica_of_the_joint_angles_recovers_the_factors(scores):
    assert scores["ica_joints"]["mean_corr"] > 0.99
    assert scores["ica_joints"]["dci_disentanglement"] > 0.9


def test_random_codes_recover_nothing(scores):
    assert scores["random"]["mean_corr"] < 0.1
    assert scores["random"]["active_units"] == 15  # unit-variance noise: active, yet useless


def test_linear_codes_of_every_channel_reconstruct_and_random_codes_do_not(scores):
    for name in ("pca", "ica"):
        assert scores[name]["recon_mae"] < 0.5 * scores["random"]["recon_mae"]
    # the same subspace: PCA and FastICA of every channel reconstruct alike
    assert scores["pca"]["recon_mae"] == pytest.approx(scores["ica"]["recon_mae"], rel=1e-3)
    assert scores["pca"]["kl_latent"] is None  # no posterior to compare with the prior


def test_a_reference_is_reproducible(data_dir):
    data = load(data_dir)
    fitted = [references.fit("ica", data, 15, 2000, 3, "standardise") for _ in range(2)]
    twice = [score(coder, data, EVALUATION_SETTINGS) for coder in fitted]
    assert twice[0] == twice[1]


def test_every_reference_has_a_method_a_label_and_a_schema_name():
    schema = yaml.safe_load(SCHEMA.read_text())
    names = schema["properties"]["references"]["properties"]["encoders"]["items"]["enum"]
    assert list(references.METHODS) == list(REFERENCES) == names


def test_an_unknown_reference_is_refused_by_name(data_dir):
    with pytest.raises(ValueError, match="unknown reference encoder 'lda'"):
        references.fit("lda", load(data_dir), 15, 100, 0, "standardise")
