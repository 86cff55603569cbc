"""Metrics on planted cases: codes that are the factors score high, noise scores low."""

from typing import NamedTuple

import numpy as np
import pandas as pd
import pytest
import torch
from helpers import ROOT

from armvae.data.dataset import DatasetSpec, trajectories
from armvae.evaluate import metrics
from armvae.evaluate.catalogue import METRICS, metric
from armvae.evaluate.metrics_table import metric_columns
from armvae.families.base import kl_standard_normal

N, K = 3000, 15


class Planted(NamedTuple):
    factors: np.ndarray
    permutation: np.ndarray
    identity: np.ndarray  # the factors permuted, scaled and sign-flipped: perfectly disentangled
    noise: np.ndarray  # independent of the factors


@pytest.fixture
def rng():
    """Each test's own generator: its data do not depend on which tests run before it (-k)."""
    return np.random.default_rng(0)


@pytest.fixture
def planted(rng) -> Planted:
    factors = rng.uniform(-np.pi, np.pi, size=(N, K))
    permutation = rng.permutation(K)
    identity = factors[:, permutation] * rng.uniform(0.5, 3.0, K) * rng.choice([-1.0, 1.0], K)
    return Planted(factors, permutation, identity, rng.standard_normal((N, K)))


def test_identity_codes_score_perfect_mean_corr(planted):
    corr = metrics.abs_correlation(planted.factors, planted.identity)
    assert corr.shape == (K, K)
    assert metrics.mean_corr(corr) == pytest.approx(1.0)
    assert metrics.mean_corr_max(corr) == pytest.approx(1.0)
    np.testing.assert_allclose(corr[planted.permutation, np.arange(K)], 1.0)


def test_matched_order_puts_the_assignment_on_the_diagonal(planted):
    corr = metrics.abs_correlation(planted.factors, planted.identity)
    order = metrics.matched_order(corr)
    np.testing.assert_allclose(np.diag(corr[:, order]), 1.0)  # latent order[i] is factor i's
    assert sorted(order) == list(range(K))
    # more latents than factors: the unmatched ones follow, in their own order
    wide = np.hstack([corr, np.full((K, 2), 0.01)])
    assert list(metrics.matched_order(wide)[K:]) == [K, K + 1]


def test_noise_codes_score_mean_corr_near_chance(planted):
    value = metrics.mean_corr(metrics.abs_correlation(planted.factors, planted.noise))
    # the best matching of 15 x 15 |r| of independent samples, n = 3000: a few hundredths
    assert value < 0.05


def test_mixed_codes_score_between(planted, rng):
    mixed = planted.identity @ rng.standard_normal((K, K))
    value = metrics.mean_corr(metrics.abs_correlation(planted.factors, mixed))
    assert 0.1 < value < 0.9


def test_active_units_count_the_latents_the_encoder_varies(planted, rng):
    """Five latents carry factors at full scale; five are the other factors shrunk a hundredfold
    (|r| = 1, yet nearly constant: collapsed); five are constant."""
    codes = np.concatenate(
        [planted.identity[:, :5], 0.01 * planted.identity[:, 5:10], np.ones((N, 5))], axis=1
    )
    active = metrics.active_latents(codes, threshold=0.01)
    assert active.tolist() == [True] * 5 + [False] * 10
    corr = metrics.abs_correlation(planted.factors, codes)
    # Pearson ignores scale: the shrunk latents score as well as the full ones
    assert metrics.mean_corr(corr) == pytest.approx(10 / 15)
    assert metrics.mean_corr_active(corr, active) == pytest.approx(5 / 15)


def test_every_latent_of_identity_codes_is_active_and_counts(planted):
    corr = metrics.abs_correlation(planted.factors, planted.identity)
    active = metrics.active_latents(planted.identity)
    assert active.all()
    assert metrics.mean_corr_active(corr, active) == pytest.approx(metrics.mean_corr(corr))


def test_channel_mae_holds_its_digits_over_many_trajectories():
    """A constant error of 0.04 on 100,000 trajectories: a float32 mean over the two strided axes
    reads 0.0383; accumulated in float64 it is 0.04."""
    truth = np.zeros((100_000, 100, 2), dtype=np.float32)
    error = metrics.channel_mae(truth + np.float32(0.04), truth)
    np.testing.assert_allclose(error, 0.04, rtol=1e-6)


def test_spearman_sees_through_a_monotone_distortion_that_pearson_penalises(planted):
    distorted = np.exp(planted.identity)  # each latent a monotone function of one factor
    pearson = metrics.mean_corr(metrics.abs_correlation(planted.factors, distorted))
    spearman = metrics.mean_corr(metrics.abs_correlation(planted.factors, distorted, "spearman"))
    assert spearman == pytest.approx(1.0) and pearson < 0.9


def test_best_matching_lets_one_latent_serve_two_factors(planted, rng):
    codes = rng.standard_normal((N, K))
    codes[:, 0] = planted.factors[:, 0] + planted.factors[:, 1]  # informs two factors, |r| 0.71
    corr = metrics.abs_correlation(planted.factors, codes)
    best, assigned = metrics.mean_corr(corr, "best"), metrics.mean_corr(corr, "assignment")
    assert best - assigned == pytest.approx(0.71 / K, abs=0.02)  # the second factor's share


def test_unknown_correlation_or_matching_is_refused_by_name(planted):
    with pytest.raises(ValueError, match="unknown correlation 'kendall'"):
        metrics.abs_correlation(planted.factors, planted.identity, "kendall")
    with pytest.raises(ValueError, match="unknown matching 'greedy'"):
        metrics.mean_corr(np.eye(K), "greedy")


def test_constant_latent_correlates_with_nothing(planted):
    codes = planted.identity.copy()
    codes[:, 0] = 1.0
    corr = metrics.abs_correlation(planted.factors, codes)
    assert np.all(corr[:, 0] == 0) and np.isfinite(corr).all()


def test_mig_high_for_identity_and_near_zero_for_noise(planted):
    assert metrics.mig(planted.factors, planted.identity) > 0.9
    assert metrics.mig(planted.factors, planted.noise) < 0.05


def test_fewer_latents_than_factors_average_over_every_factor(planted):
    """Five latents that are five of the fifteen factors: a third of the factors recovered."""
    corr = metrics.abs_correlation(planted.factors, planted.factors[:, :5])
    assert metrics.mean_corr(corr) == pytest.approx(5 / K)
    assert metrics.mean_corr_max(corr) >= metrics.mean_corr(corr)


def test_sap_high_for_identity_and_near_zero_for_noise(planted):
    assert metrics.sap(metrics.abs_correlation(planted.factors, planted.identity)) > 0.99
    assert metrics.sap(metrics.abs_correlation(planted.factors, planted.noise)) < 0.01
    assert metrics.sap(np.eye(K)[:, ::-1]) == 1.0  # each factor has one latent, exactly


def test_dci_disentanglement_high_for_identity_low_for_noise(planted):
    def dci(codes):  # regressors fitted on the first half, scored on the second
        half = N // 2
        f = planted.factors
        return metrics.dci(f[:half], codes[:half], f[half:], codes[half:], trees=10)

    good, bad = dci(planted.identity), dci(planted.noise)
    assert good["dci_disentanglement"] > 0.9 and good["dci_completeness"] > 0.9
    assert good["dci_informativeness"] > 0.95
    assert bad["dci_disentanglement"] < 0.2 and bad["dci_informativeness"] < 0.05


def test_dci_of_constant_codes_scores_nothing(planted):
    """Codes that inform no regressor: no importance anywhere, so neither disentangled nor
    complete (not a perfect 1, nor NaN)."""
    f, codes = planted.factors, np.zeros((N, K))
    scores = metrics.dci(f[: N // 2], codes[: N // 2], f[N // 2 :], codes[N // 2 :], trees=2)
    assert scores["dci_disentanglement"] == scores["dci_completeness"] == 0.0


def probe_split(codes, factors):
    """The linear probe fitted on the first half of planted codes, scored on the second."""
    half = len(codes) // 2
    return metrics.probe_corr(codes[:half], factors[:half], codes[half:], factors[half:])


def test_probe_corr_is_one_for_any_invertible_linear_map_of_the_factors(planted, rng):
    """Mixed codes that the one-to-one matching scores low hold every factor exactly: the probe
    reads them back (the "predicted against ground truth" reading)."""
    mixed = planted.factors @ rng.standard_normal((K, K))
    probes = probe_split(mixed, planted.factors)
    assert probes == pytest.approx(np.ones(K), abs=1e-9)
    assert metrics.mean_corr(metrics.abs_correlation(planted.factors, mixed)) < 0.6


def test_probe_corr_of_noise_is_near_zero(planted):
    probes = probe_split(planted.noise, planted.factors)
    assert probes.shape == (K,)
    assert probes.mean() < 0.05


def test_probe_corr_of_a_code_carrying_half_the_factors_is_one_half(rng):
    factors = rng.uniform(-np.pi, np.pi, size=(N, 14))
    codes = np.column_stack(
        [factors[:, :7] @ rng.standard_normal((7, 7)), rng.standard_normal((N, 7))]
    )
    probes = probe_split(codes, factors)
    assert probes[:7] == pytest.approx(np.ones(7), abs=1e-9)
    assert probes.mean() == pytest.approx(0.5, abs=0.03)


def test_probe_corr_of_constant_codes_is_zero(planted):
    assert probe_split(np.zeros((N, K)), planted.factors) == pytest.approx(np.zeros(K))


def test_tree_probe_predicts_identity_codes_and_not_noise(planted):
    """The DCI regressors' own predictions: a non-linear probe of the codes, fitted once."""
    half, f = N // 2, planted.factors

    def tree_corr(codes):
        probe = metrics.tree_probe(f[:half], codes[:half], codes[half:], trees=10)
        assert metrics.dci_scores(probe, f[half:]) == metrics.dci(
            f[:half], codes[:half], f[half:], codes[half:], trees=10
        )
        return metrics.prediction_corr(probe.predictions, f[half:])

    assert tree_corr(planted.identity).min() > 0.95
    assert tree_corr(planted.noise).mean() < 0.1


def test_kl_latent_is_zero_for_standard_normal_posteriors():
    mu, logvar = torch.zeros(100, K), torch.zeros(100, K)
    assert kl_standard_normal(mu, logvar).mean() == 0


def test_kl_aggregate_of_a_known_gaussian_equals_its_closed_form(rng):
    d = 4
    mean = np.array([0.5, -1.0, 0.0, 2.0])
    a = rng.standard_normal((d, d))
    cov = a @ a.T + d * np.eye(d)
    codes = rng.multivariate_normal(mean, cov, size=200_000)
    closed = 0.5 * (np.trace(cov) + mean @ mean - d - np.log(np.linalg.det(cov)))
    assert metrics.kl_aggregate(codes) == pytest.approx(closed, rel=0.01)
    assert metrics.gaussian_kl_to_standard(mean, cov) == pytest.approx(closed)
    assert metrics.kl_aggregate(rng.standard_normal((200_000, d))) == pytest.approx(0, abs=1e-3)


def test_kl_aggregate_of_a_collapsed_code_is_infinite(rng):
    codes = rng.standard_normal((100, 3))
    codes[:, 2] = 0
    assert metrics.kl_aggregate(codes) == float("inf")


@pytest.mark.parametrize("variant", ["2d", "3d"])
def test_kinematic_error_is_zero_on_real_data_and_grows_with_joint_noise(variant, planted, rng):
    spec = DatasetSpec(variant, 200, 0.7, 100, (0.5, 0.5), 0)
    channels = spec.channels
    x = trajectories(planted.factors[:200].astype(np.float32), spec).astype(np.float64)
    assert metrics.kinematic_error(x, channels, spec.link_lengths) < 1e-6
    errors = []
    for scale in (0.01, 0.1, 0.5):
        noisy = x.copy()
        noisy[..., -3:] += scale * rng.standard_normal(noisy[..., -3:].shape)
        errors.append(metrics.kinematic_error(noisy, channels, spec.link_lengths))
    assert 0 < errors[0] < errors[1] < errors[2]


def test_traversal_score_ranks_a_moving_latent_above_a_still_one():
    t = np.linspace(0, 1, 100)
    base = np.stack([np.cos(t), np.sin(t), t], axis=-1)
    still = np.repeat(base[None], 10, axis=0)
    moving = np.stack([base + [v, 0.0, 0.0] for v in np.linspace(-0.3, 0.3, 10)])
    assert metrics.traversal_score(still) == pytest.approx(0, abs=1e-12)
    assert metrics.traversal_score(moving) > 0.04


def test_the_catalogue_names_every_metric_an_archive_holds_once_with_its_function():
    metrics = pd.read_csv(ROOT / "docs/results/default/metrics.csv")
    for column in metric_columns(metrics):
        assert metric(column).name in column, column  # its own entry, or its part's
    assert metric("recon_mae_x") is metric("recon_mae") and not metric("recon_mae").higher_is_better
    assert all(callable(m.function()) for m in METRICS)
    assert len({m.name for m in METRICS}) == len(METRICS)
    with pytest.raises(KeyError, match="'beta' is not a metric"):
        metric("beta")


def test_the_method_lists_every_metric_of_the_catalogue():
    method = (ROOT / "docs/method.md").read_text()
    section = method[method.index("## 6. Metrics") : method.index("## 7.")]
    assert [m.name for m in METRICS if f"`{m.name}`" not in section] == []
