"""Metrics on planted cases: codes that are the factors score high, noise scores low."""

import numpy as np
import pytest
import torch

from armvae import metrics
from armvae.dataset import DatasetSpec, trajectories
from armvae.models import kl_standard_normal

RNG = np.random.default_rng(0)
N, K = 3000, 15
FACTORS = RNG.uniform(-np.pi, np.pi, size=(N, K))
PERMUTATION = RNG.permutation(K)
# the factors permuted, scaled and sign-flipped: a perfectly disentangled code
IDENTITY = FACTORS[:, PERMUTATION] * RNG.uniform(0.5, 3.0, K) * RNG.choice([-1.0, 1.0], K)
NOISE = RNG.standard_normal((N, K))


def test_identity_codes_score_perfect_mean_corr():
    corr = metrics.abs_correlation(FACTORS, IDENTITY)
    assert corr.shape == (K, K)
    assert metrics.mean_corr(corr) == pytest.approx(1.0)
    assert metrics.mean_corr_max(corr) == pytest.approx(1.0)
    np.testing.assert_allclose(corr[PERMUTATION, np.arange(K)], 1.0)


def test_noise_codes_score_mean_corr_near_chance():
    value = metrics.mean_corr(metrics.abs_correlation(FACTORS, NOISE))
    # the best matching of 15 x 15 |r| of independent samples, n = 3000: a few hundredths
    assert value < 0.05


def test_mixed_codes_score_between():
    mixed = IDENTITY @ RNG.standard_normal((K, K))
    value = metrics.mean_corr(metrics.abs_correlation(FACTORS, mixed))
    assert 0.1 < value < 0.9


def test_constant_latent_correlates_with_nothing():
    codes = IDENTITY.copy()
    codes[:, 0] = 1.0
    corr = metrics.abs_correlation(FACTORS, codes)
    assert np.all(corr[:, 0] == 0) and np.isfinite(corr).all()


def test_mig_high_for_identity_and_near_zero_for_noise():
    assert metrics.mig(FACTORS, IDENTITY) > 0.9
    assert metrics.mig(FACTORS, NOISE) < 0.05


def test_sap_high_for_identity_and_near_zero_for_noise():
    assert metrics.sap(FACTORS, IDENTITY) > 0.99
    assert metrics.sap(FACTORS, NOISE) < 0.01


def test_dci_disentanglement_high_for_identity_low_for_noise():
    half = N // 2
    good = metrics.dci(FACTORS[:half], IDENTITY[:half], FACTORS[half:], IDENTITY[half:], trees=10)
    bad = metrics.dci(FACTORS[:half], NOISE[:half], FACTORS[half:], NOISE[half:], trees=10)
    assert good["dci_disentanglement"] > 0.9 and good["dci_completeness"] > 0.9
    assert good["dci_informativeness"] > 0.95
    assert bad["dci_disentanglement"] < 0.2 and bad["dci_informativeness"] < 0.05


def test_kl_latent_is_zero_for_standard_normal_posteriors():
    mu, logvar = torch.zeros(100, K), torch.zeros(100, K)
    assert kl_standard_normal(mu, logvar).mean() == 0


def test_kl_aggregate_of_a_known_gaussian_equals_its_closed_form():
    d = 4
    mean = np.array([0.5, -1.0, 0.0, 2.0])
    a = RNG.standard_normal((d, d))
    cov = a @ a.T + d * np.eye(d)
    codes = RNG.multivariate_normal(mean, cov, size=200_000)
    closed = 0.5 * (np.trace(cov) + mean @ mean - d - np.log(np.linalg.det(cov)))
    assert metrics.kl_aggregate(codes) == pytest.approx(closed, rel=0.01)
    assert metrics.gaussian_kl_to_standard(mean, cov) == pytest.approx(closed)
    assert metrics.kl_aggregate(RNG.standard_normal((200_000, d))) == pytest.approx(0, abs=1e-3)


def test_kl_aggregate_of_a_collapsed_code_is_infinite():
    codes = RNG.standard_normal((100, 3))
    codes[:, 2] = 0
    assert metrics.kl_aggregate(codes) == float("inf")


@pytest.mark.parametrize("variant", ["2d", "3d"])
def test_kinematic_error_is_zero_on_real_data_and_grows_with_joint_noise(variant):
    spec = DatasetSpec(variant, 200, 0.7, 100, (0.5, 0.5), 0)
    channels = spec.channels
    x = trajectories(FACTORS[:200].astype(np.float32), spec).astype(np.float64)
    assert metrics.kinematic_error(x, channels, spec.link_lengths) < 1e-6
    errors = []
    for scale in (0.01, 0.1, 0.5):
        noisy = x.copy()
        noisy[..., -3:] += scale * RNG.standard_normal(noisy[..., -3:].shape)
        errors.append(metrics.kinematic_error(noisy, channels, spec.link_lengths))
    assert 0 < errors[0] < errors[1] < errors[2]


def test_traversal_score_ranks_a_moving_latent_above_a_still_one():
    t = np.linspace(0, 1, 100)
    base = np.stack([np.cos(t), np.sin(t), t], axis=-1)
    still = np.repeat(base[None], 10, axis=0)
    moving = np.stack([base + [v, 0.0, 0.0] for v in np.linspace(-0.3, 0.3, 10)])
    assert metrics.traversal_score(still) == pytest.approx(0, abs=1e-12)
    assert metrics.traversal_score(moving) > 0.04
