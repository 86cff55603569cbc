"""The catalogue of model families (armvae.families): one entry per family, the schema read from
it, and the field's estimators on planted codes whose answer is known in closed form."""

import math
import re

import pandas as pd
import pytest
import torch
import yaml
from helpers import ROOT, run_in_process

from armvae.config import load_config
from armvae.evaluate.metrics_table import runs_frame
from armvae.families import FAMILIES, OBJECTIVES, VAE, family
from armvae.families.base import Code, covariance
from armvae.families.dipvae import DIP_I, DIP_II, dip_penalties
from armvae.families.tcvae import TCVAE, total_correlation
from armvae.model.autoencoder import Loss, TrajectoryAutoencoder, loss_terms
from armvae.report.families import catalogue_table, families_table
from armvae.report.figures import families as families_figure
from armvae.report.figures.style import AXIS_LABELS
from armvae.report.summary import by_configuration
from armvae.study import MODEL_PATTERN, expand_runs

FIELD = {"beta-TCVAE": {"beta": [1, 5]}, "DIP-VAE-I": {"lambda_od": [1], "lambda_d_factor": [10]}}


def planted_codes(rho: float, n: int, sd: float) -> Code:
    """Posteriors N(mu, sd^2 I) whose means are drawn from N(0, [[1, rho], [rho, 1]])."""
    generator = torch.Generator().manual_seed(0)
    cov = torch.tensor([[1.0, rho], [rho, 1.0]], dtype=torch.float64)
    mu = torch.randn(n, 2, dtype=torch.float64, generator=generator)
    mu = mu @ torch.linalg.cholesky(cov).T
    noise = torch.randn(mu.shape, dtype=torch.float64, generator=generator)
    return Code(mu, torch.full_like(mu, math.log(sd**2)), mu + sd * noise)


def test_the_catalogue_names_each_family_and_objective_once():
    assert len({f.name for f in FAMILIES}) == len(FAMILIES)
    assert [f.name for f in FAMILIES if f.paper] == [
        "AE",
        "VAE",
        "beta-VAE",
        "Decorr VAE",
        "beta-Decorr VAE",
    ]
    assert set(OBJECTIVES) == {"ae", "vae", "tcvae", "dipvae1", "dipvae2"}
    names = {o.run_name([1.0] * len(o.hyper)) for o in OBJECTIVES.values()}
    for name in names:  # no objective's run names are another's
        matching = [o for o in OBJECTIVES.values() if re.fullmatch(o.pattern, name)]
        assert len(matching) == 1, name


def test_the_schema_lists_every_configurable_family_with_its_hyper_parameters():
    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    entries = schema["properties"]["families"]["patternProperties"]
    expected = {
        f"^{f.name}( \\(.+\\))?$": [h.name for h in f.objective.hyper]
        for f in FAMILIES
        if f.objective.hyper
    }
    assert {pattern: entry["required"] for pattern, entry in entries.items()} == expected
    assert all(set(entry["properties"]) == set(entry["required"]) for entry in entries.values())


def test_a_family_is_found_by_its_name_or_its_name_and_a_label():
    assert family("beta-Decorr VAE (beta 100)") is family("beta-Decorr VAE")
    with pytest.raises(ValueError, match="'beta-VAEs' is not in the catalogue"):
        family("beta-VAEs")


def test_the_total_correlation_of_independent_codes_is_near_zero():
    code = planted_codes(0.0, 2000, 0.3)
    assert abs(total_correlation(code.z, code.mu, code.logvar)) < 0.02


@pytest.mark.parametrize("rho", [0.5, 0.8])
def test_the_total_correlation_of_correlated_gaussians_is_near_its_closed_form(rho):
    """q(z) of these posteriors is about N(0, C), C = [[1, rho], [rho, 1]] + sd^2 I, whose total
    correlation is -log(1 - r^2) / 2 with r the correlation of C."""
    sd = 0.3
    code = planted_codes(rho, 4000, sd)
    r = rho / (1 + sd**2)
    estimate = float(total_correlation(code.z, code.mu, code.logvar))
    assert estimate == pytest.approx(-0.5 * math.log(1 - r**2), abs=0.03)


def test_the_dip_penalties_of_a_known_covariance():
    cov = torch.tensor([[2.0, 0.5, 0.0], [0.5, 1.0, -1.0], [0.0, -1.0, 0.5]])
    penalties = dip_penalties(cov)
    assert penalties["dip_od"] == 2 * (0.5**2 + 1.0**2)
    assert penalties["dip_d"] == 1.0**2 + 0.0**2 + 0.5**2


def test_dip_i_reads_the_means_covariance_and_dip_ii_adds_the_encoders_variance():
    code = planted_codes(0.5, 500, 0.3)
    cov = covariance(code.mu)
    torch.testing.assert_close(DIP_I.penalties(code)["dip_d"], (cov.diagonal() - 1).square().sum())
    sampled = cov + 0.09 * torch.eye(2, dtype=torch.float64)
    torch.testing.assert_close(DIP_II.penalties(code), dip_penalties(sampled))
    assert DIP_I.weights((10.0, 10.0)) == (("kl", 1.0), ("dip_od", 10.0), ("dip_d", 100.0))


def test_each_objective_sums_its_weighted_terms_after_the_reconstruction():
    torch.manual_seed(0)
    x = torch.randn(64, 10)
    out = TrajectoryAutoencoder(10, latent_dim=3, hidden=(8,))(x)
    tc = loss_terms(x, out, Loss(TCVAE, (6.0,)))
    torch.testing.assert_close(tc["total"], tc["recon"] + tc["kl"] + 5.0 * tc["tc"])
    plain = loss_terms(x, out, Loss(TCVAE, (1.0,)))  # beta 1 is the VAE
    torch.testing.assert_close(plain["total"], loss_terms(x, out, Loss(VAE, (1.0, 0.0)))["total"])
    dip = loss_terms(x, out, Loss(DIP_II, (2.0, 3.0)))
    expected = dip["recon"] + dip["kl"] + 2.0 * dip["dip_od"] + 6.0 * dip["dip_d"]
    torch.testing.assert_close(dip["total"], expected)


def test_the_fields_families_expand_into_runs_of_their_own(config):
    config["families"] = FIELD
    runs = expand_runs(config)
    names = sorted({run.model for run in runs})
    assert names == ["ae", "dipvae1_od1_df10", "tcvae_beta1", "tcvae_beta5"]
    assert all(re.fullmatch(MODEL_PATTERN, name) for name in names)
    dip = next(run for run in runs if run.objective == "dipvae1")
    assert runs[dip] == ("DIP-VAE-I",) and dip.decov_on == "z"
    assert dip.hyper_columns() == {
        "beta": None,
        "gamma": None,
        "lambda_od": 1.0,
        "lambda_d_factor": 10.0,
    }


def test_a_field_family_trains_and_reports_its_own_terms(data_dir, tmp_path, make_run):
    run = make_run(objective="tcvae", hyper=(5.0,), epochs=1)
    assert run_in_process(data_dir, tmp_path, run)["status"] == "completed"
    history = pd.read_csv(tmp_path / "history.csv")
    assert {"train_tc", "test_tc", "train_kl", "train_recon"} <= set(history.columns)


def test_the_metrics_table_puts_a_field_familys_hyper_parameters_after_the_identity():
    identity = {"config": "c", "variant": "2d", "families": ["AE"], "seed": 0, "setting": "b"}
    identity |= {"status": "completed", "epochs_completed": 1, "diverged_epoch": None}
    identity |= {"epoch": 1, "final": True}
    ae = identity | {"model": "ae", "beta": None, "gamma": None, "recon_mae": 0.1}
    dip = identity | {"model": "dipvae1_od1_df10", "beta": None, "gamma": None}
    dip |= {"lambda_od": 1.0, "lambda_d_factor": 10.0, "recon_mae": 0.2}
    assert list(runs_frame([ae]).columns)[-1] == "recon_mae"
    columns = list(runs_frame([ae, dip]).columns)
    assert columns[-3:] == ["lambda_od", "lambda_d_factor", "recon_mae"]


def runs_of(configurations: list[tuple[str, str, dict, float, float]]) -> pd.DataFrame:
    """A runs table of one seed per (family, model, hyper-parameters, latent KL, mean corr)."""
    rows = []
    for name, model, hyper, kl, corr in configurations:
        row = {"config": "c", "variant": "2d", "model": model, "families": [name], "seed": 0}
        row |= {"setting": "baseline", "status": "completed", "epochs_completed": 1}
        row |= {"diverged_epoch": None, "epoch": 1, "final": True, "beta": None, "gamma": None}
        row |= hyper | {"kl_latent": kl, "mean_corr": corr, "recon_mae": 1.0 / kl}
        rows.append(row)
    return runs_frame(rows)


def test_the_families_table_picks_each_familys_best_and_its_point_nearest_the_vaes_kl():
    runs = runs_of(
        [
            ("VAE", "vae_beta1_gamma0", {"beta": 1.0, "gamma": 0.0}, 10.0, 0.3),
            ("beta-TCVAE", "tcvae_beta1", {"beta": 1.0}, 30.0, 0.2),
            ("beta-TCVAE", "tcvae_beta5", {"beta": 5.0}, 9.0, 0.5),
            ("beta-TCVAE", "tcvae_beta10", {"beta": 10.0}, 5.0, 0.4),
        ]
    )
    table = families_table(runs, "2d").set_index(["family", "selection"])
    vae = table.loc[
        ("VAE", "best mean corr., best latent KL, best recon. MAE, nearest the VAE's KL")
    ]
    assert vae["configuration"] == "beta 1, gamma 0" and vae["seeds"] == 1
    tc = table.loc["beta-TCVAE"]
    assert tc.loc["best mean corr., nearest the VAE's KL", "configuration"] == "beta 5"
    assert tc.loc["best latent KL", "configuration"] == "beta 10"
    assert tc.loc["best recon. MAE", "kl_latent"] == 30.0
    assert set(table["origin"]) == {"paper", "field"}


def test_the_families_figure_draws_each_family_hollow_where_it_is_the_fields():
    runs = runs_of(
        [
            ("VAE", "vae_beta1_gamma0", {"beta": 1.0, "gamma": 0.0}, 10.0, 0.3),
            ("beta-TCVAE", "tcvae_beta5", {"beta": 5.0}, 9.0, 0.5),
        ]
    )
    fig = families_figure.draw(by_configuration(runs), ["AE", "VAE", "beta-TCVAE"], "2d")
    drawn = [ax for ax in fig.axes if ax.get_visible() and ax.collections]
    assert [ax.get_ylabel() for ax in drawn] == [AXIS_LABELS["mean_corr"]]
    assert [t.get_text() for t in fig.legends[0].get_texts()] == ["VAE", "beta-TCVAE (field)"]
    empty = families_figure.draw(by_configuration(runs.iloc[:0]), ["VAE"], "2d")
    assert "no family with a completed configuration" in empty.axes[0].texts[0].get_text()


def test_the_method_page_lists_the_catalogue_and_the_default_grid():
    """docs/method.md §5's table is the catalogue's families and config.yaml's grid, as
    catalogue_table renders them: a family added or a default changed shows there."""
    expected = catalogue_table(load_config()["families"])
    assert expected in (ROOT / "docs" / "method.md").read_text(), expected
