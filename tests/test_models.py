import itertools

import pytest
import torch
from torch.distributions import Normal, kl_divergence

from armvae.families import VAE
from armvae.families.base import decov, kl_standard_normal
from armvae.model.autoencoder import Loss, TrajectoryAutoencoder, loss_terms

torch.manual_seed(0)


def vae(beta: float, gamma: float, **choices) -> Loss:
    """The paper's loss at (beta, gamma)."""
    return Loss(VAE, (beta, gamma), **choices)


def test_kl_matches_torch_distributions():
    mu, logvar = torch.randn(64, 15), torch.randn(64, 15)
    expected = kl_divergence(Normal(mu, torch.exp(0.5 * logvar)), Normal(0.0, 1.0)).sum(-1)
    torch.testing.assert_close(kl_standard_normal(mu, logvar), expected)


def test_kl_is_zero_for_the_standard_normal():
    assert kl_standard_normal(torch.zeros(3, 15), torch.zeros(3, 15)).abs().max() == 0


def test_decov_matches_an_explicit_double_loop_over_latent_pairs():
    z = torch.randn(200, 6, dtype=torch.float64) @ torch.randn(6, 6, dtype=torch.float64)
    n, d = z.shape
    mean = [sum(z[k, i] for k in range(n)) / n for i in range(d)]
    cov = [
        [sum((z[k, i] - mean[i]) * (z[k, j] - mean[j]) for k in range(n)) / n for j in range(d)]
        for i in range(d)
    ]
    expected = 0.5 * sum(cov[i][j] ** 2 for i, j in itertools.product(range(d), repeat=2) if i != j)
    torch.testing.assert_close(decov(z), torch.as_tensor(expected, dtype=torch.float64))


def test_decov_is_zero_for_uncorrelated_latents():
    z = torch.tensor([[1.0, 1.0], [1.0, -1.0], [-1.0, 1.0], [-1.0, -1.0]])
    assert decov(z) == 0


@pytest.mark.parametrize("input_dim", [500, 600])  # the 2d and 3d variants, T = 100
def test_shapes_for_both_variants(input_dim):
    x = torch.randn(32, input_dim)
    for variational in (True, False):
        out = TrajectoryAutoencoder(input_dim, variational=variational)(x)
        assert out.reconstruction.shape == (32, input_dim)
        assert out.mu.shape == out.z.shape == (32, 15)
        assert (out.logvar is None) != variational


def test_architecture_matches_the_study():
    model = TrajectoryAutoencoder(600)
    linears = [m for m in model.modules() if isinstance(m, torch.nn.Linear)]
    sizes = [(m.in_features, m.out_features) for m in linears]
    assert sizes == [
        (600, 512),
        (512, 256),
        (256, 128),
        (128, 128),
        (128, 30),
        (15, 128),
        (128, 128),
        (128, 256),
        (256, 512),
        (512, 600),
    ]
    norms = [m.num_features for m in model.modules() if isinstance(m, torch.nn.BatchNorm1d)]
    assert norms == [512, 256, 128, 128, 128, 128, 256, 512]


def test_ae_has_no_sampling_and_no_kl():
    model = TrajectoryAutoencoder(600, variational=False).eval()
    x = torch.randn(16, 600)
    first, second = model(x), model(x)
    assert first.logvar is None and torch.equal(first.z, first.mu)
    torch.testing.assert_close(first.reconstruction, second.reconstruction, rtol=0, atol=0)
    terms = loss_terms(x, first, vae(1.0, 0.0))
    assert terms["kl"] == 0 and terms["total"] == terms["recon"]


def test_vae_samples_z_from_n_mu_sigma():
    """z = mu + sigma * eps: over many draws of the same inputs, z's mean is mu and its standard
    deviation is sigma = exp(logvar / 2), latent by latent."""
    model = TrajectoryAutoencoder(600).eval()  # eval: BatchNorm fixed, the same mu for each copy
    with torch.no_grad():  # log-variances far from 0, so that sigma = 1 or exp(logvar) would fail
        model.latent.bias[15:] = torch.linspace(-3.0, 2.0, 15)
    draws = 4000
    out = model(torch.randn(8, 600).repeat(draws, 1))
    z = out.z.reshape(draws, 8, 15).double()
    mu, sigma = out.mu[:8].double(), torch.exp(0.5 * out.logvar[:8]).double()
    # 5 standard errors of the mean, and of the standard deviation (sigma / sqrt(2 n))
    assert ((z.mean(0) - mu).abs() < 5 * sigma / draws**0.5).all()
    assert ((z.std(0) - sigma).abs() < 5 * sigma / (2 * draws) ** 0.5).all()
    assert not torch.equal(z[0], z[1])  # each copy gets its own noise


def test_loss_is_summed_over_elements_and_averaged_over_the_batch():
    x = torch.zeros(4, 10)
    out = TrajectoryAutoencoder(10, latent_dim=2, hidden=(8,), variational=False)(x)
    out = out._replace(reconstruction=torch.ones(4, 10))
    terms = loss_terms(x, out, vae(0.0, 2.0))
    assert terms["recon"] == 10.0
    torch.testing.assert_close(terms["total"], 10.0 + 2.0 * terms["decov"])


def test_a_mean_reconstruction_divides_the_sum_by_the_values_per_trajectory_and_nothing_else():
    torch.manual_seed(0)
    x = torch.randn(32, 10)
    out = TrajectoryAutoencoder(10, latent_dim=2, hidden=(8,))(x)
    summed, mean = (loss_terms(x, out, vae(1.0, 3.0, reconstruction=r)) for r in ("sum", "mean"))
    torch.testing.assert_close(mean["recon"], summed["recon"] / 10)
    assert mean["kl"] == summed["kl"] and mean["decov"] == summed["decov"]
    torch.testing.assert_close(mean["total"], mean["recon"] + mean["kl"] + 3.0 * mean["decov"])


def test_decov_on_mu_is_the_covariance_penalty_of_the_means_not_of_the_samples():
    torch.manual_seed(0)
    x = torch.randn(256, 10)
    out = TrajectoryAutoencoder(10, latent_dim=4, hidden=(8,))(x)
    on_z, on_mu = (loss_terms(x, out, vae(1.0, 1.0, decov_on=c)) for c in ("z", "mu"))
    assert on_z["decov"] == decov(out.z) and on_mu["decov"] == decov(out.mu)
    assert on_mu["decov"] != on_z["decov"]
    assert on_mu["recon"] == on_z["recon"] and on_mu["kl"] == on_z["kl"]


def test_the_reconstruction_weight_scales_the_reconstruction_term_alone():
    torch.manual_seed(0)
    x = torch.randn(32, 10)
    out = TrajectoryAutoencoder(10, latent_dim=4, hidden=(8,))(x)
    one, two = (loss_terms(x, out, vae(5.0, 3.0, reconstruction_weight=w)) for w in (1, 2))
    assert one["recon"] == two["recon"] and one["kl"] == two["kl"]  # reported unweighted
    torch.testing.assert_close(two["total"] - one["total"], one["recon"])


def test_a_loss_refuses_a_choice_it_does_not_know():
    with pytest.raises(ValueError, match="reconstruction 'max'"):
        Loss(reconstruction="max")
    with pytest.raises(ValueError, match="decov_on 'sigma'"):
        Loss(decov_on="sigma")
    with pytest.raises(ValueError, match="reconstruction_weight 0"):
        Loss(reconstruction_weight=0)
    with pytest.raises(ValueError, match="expected 2 values"):
        Loss(VAE, (1.0,))
