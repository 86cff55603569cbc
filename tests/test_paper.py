"""The paper side by side: its Table 1 as shipped, the comparison with a run, and the claims'
verdicts, which never say "holds" on a margin within the seed spread."""

import numpy as np
import pandas as pd
import pytest

from armvae.report import claims, paper, sensitivity
from armvae.report.summary import by_configuration
from armvae.study import model_name

FAMILIES = {
    (1.0, 0.0): "VAE;beta-VAE;Decorr VAE",
    (100.0, 0.0): "beta-VAE",
    (1.0, 5.0): "Decorr VAE",
    (5.0, 5.0): "beta-Decorr VAE",
}


def run(beta, gamma, seed, mae, kl, corr):
    return {
        "config": "test",
        "variant": "2d",
        "model": model_name(beta, gamma),
        "families": "AE" if beta is None else FAMILIES[(beta, gamma)],
        "beta": beta,
        "gamma": gamma,
        "seed": seed,
        "status": "completed",
        "epochs_completed": 1,
        "diverged_epoch": None,
        "recon_mae": mae,
        "kl_latent": kl,
        "mean_corr": corr,
        "probe_corr": corr + 0.3,
    }


def grid(ae_seeds) -> pd.DataFrame:
    """The AE (its MAE 0.10 plus a spread over ``ae_seeds``), a VAE at (1, 0) reconstructing at
    0.12, beta 100, DeCov at (1, 5) and a beta-Decorr VAE that correlates 0.01 above beta 100."""
    rows = [run(None, None, seed, mae, None, 0.30) for seed, mae in ae_seeds]
    rows += [
        run(1.0, 0.0, 0, 0.12, 25.0, 0.26),
        run(100.0, 0.0, 0, 0.70, 0.6, 0.32),
        run(1.0, 5.0, 0, 0.121, 25.5, 0.25),
        run(5.0, 5.0, 0, 0.30, 12.0, 0.33),
    ]
    return pd.DataFrame(rows)


def verdicts(runs) -> dict:
    return dict(zip(*claims.claims(runs, "2d")[["claim", "verdict"]].T.values, strict=True))


def test_the_shipped_table_is_the_papers():
    table = paper.paper_table1()
    assert len(table) == 11 and list(table["model"][:2]) == ["AE", "VAE"]
    ae, vae = table.iloc[0], table.iloc[1]
    assert (ae["recon_mae"], ae["mean_corr"]) == (0.022, 0.64) and np.isnan(ae["kl_latent"])
    assert (vae["recon_mae"], vae["kl_latent"], vae["mean_corr"]) == (0.097, 30.09, 0.39)
    assert list(table["run_model"][:3]) == ["ae", "vae_beta1_gamma0", "vae_beta5_gamma0"]


def test_the_comparison_puts_the_run_beside_the_paper():
    table = paper.comparison(grid([(0, 0.10)]), "2d").set_index(["selection", "model"])
    vae = table.loc[("baseline", "VAE")]
    assert vae["recon_mae_run"] == 0.12 and vae["recon_mae_ratio"] == pytest.approx(0.12 / 0.097)
    beta5 = table.loc[("best mean corr.", "beta-VAE")]  # (5, 0) is not in this grid
    assert beta5["seeds"] == 0 and np.isnan(beta5["recon_mae_run"])
    assert "not run" in paper.formatted_comparison(table.reset_index()).to_string()
    # the probe reading beside the matched one, both against the paper's one mean correlation
    assert (vae["mean_corr_paper"], vae["probe_corr_paper"]) == (0.39, 0.39)
    assert vae["probe_corr_ratio"] == pytest.approx(0.56 / 0.39)
    columns = paper.formatted_comparison(table.reset_index()).columns
    assert {"Mean corr. (matched), run", "Mean corr. (probe), run"} <= set(columns)


def test_with_one_seed_no_claim_holds_or_fails():
    assert set(verdicts(grid([(0, 0.10)])).values()) == {"not resolved"}


def test_a_margin_beyond_twice_the_seed_spread_holds_or_fails_and_within_it_is_not_resolved():
    # the AE's three seeds: spread of the MAE 0.001 (std), of the mean correlation 0
    judged = verdicts(grid([(0, 0.099), (1, 0.100), (2, 0.101)]))
    assert judged["c: AE lowest MAE"] == "holds"  # margin 0.02, 20 spreads
    assert judged["a: MAE rises with beta"] == "holds"
    assert judged["b: gamma barely moves MAE"] == "holds"  # 0.001 moved, 0.012 allowed
    # the mean correlation has a spread of 0 over the AE's seeds: any margin resolves
    assert judged["d: beta-Decorr above beta-VAE"] == "holds"
    assert judged["e: best mean corr about 0.64 (matched)"] == "fails"  # 0.33 is not about 0.64
    assert judged["e: best mean corr about 0.64 (probe)"] == "holds"  # 0.63 is
    noisy = verdicts(grid([(0, 0.08), (1, 0.10), (2, 0.12)]))  # spread 0.02: margin 0.02 is 1
    assert noisy["c: AE lowest MAE"] == "not resolved"


def test_a_margin_is_judged_by_the_spread_of_what_it_compares():
    """A beta-Decorr VAE whose MAE varies by 0.1 over its seeds says nothing of the AE's margin
    over the VAE (1, 0), measured on the AE's seeds; with no seeds of their own, the claims
    compare by the spread of any configuration with seeds."""
    runs = grid([(0, 0.099), (1, 0.100), (2, 0.101)])
    noisy = runs[runs["model"] == model_name(5.0, 5.0)].iloc[0]
    runs = pd.concat([runs, pd.DataFrame([noisy] * 2).assign(seed=[1, 2])], ignore_index=True)
    runs.loc[runs["model"] == model_name(5.0, 5.0), "recon_mae"] = [0.2, 0.3, 0.4]
    summary = by_configuration(runs)
    assert claims.seed_spread(summary, "recon_mae", ("ae", model_name(1.0, 0.0))) == pytest.approx(
        0.001
    )
    assert claims.seed_spread(summary, "recon_mae", (model_name(1.0, 5.0),)) == pytest.approx(0.1)
    judged = claims.claims(runs, "2d").set_index("claim").loc["c: AE lowest MAE"]
    assert (judged["verdict"], judged["grid_verdict"]) == ("holds", "not resolved")
    assert claims.verdict_text(judged) == (
        "holds (fragile: not resolved by the grid's largest spread)"
    )


def test_the_verdict_rule():
    assert claims.verdict(0.5, 0.1) == "holds" and claims.verdict(-0.5, 0.1) == "fails"
    assert (
        claims.verdict(0.15, 0.1) == "not resolved"
        and claims.verdict(5.0, np.nan) == "not resolved"
    )
    assert claims.verdict(np.nan, 0.1) == "not evaluable"


def test_a_claim_the_run_cannot_test_is_listed_as_not_evaluable():
    runs = grid([(0, 0.10)])
    judged = verdicts(runs[runs["families"] != "Decorr VAE"])  # no DeCov sweep at beta 1
    assert judged["b: gamma barely moves MAE"] == "not evaluable"
    assert len(judged) == 7  # every claim has its row


def test_the_sensitivity_table_divides_each_setting_by_the_paper_exactly():
    """Planted: the VAE (1, 0) at twice the paper's MAE in the baseline (two seeds, mean 0.194)
    and at the paper's in one setting; an AE whose run model name carries a setting's suffix."""
    rows = [run(1.0, 0.0, seed, mae, 30.09, 0.39) for seed, mae in ((0, 0.190), (1, 0.198))]
    mean = {"setting": "reconstruction-mean"}
    rows += [run(1.0, 0.0, 0, 0.097, 15.045, 0.78) | mean]
    rows += [run(None, None, 0, 0.022, None, 0.32) | mean | {"model": "ae_reconstruction-mean"}]
    frame = pd.DataFrame(rows).fillna({"setting": "baseline"}).assign(final=True)
    long = sensitivity.sensitivity(frame, "2d").set_index(["setting", "label", "metric"])
    assert long.loc[("baseline", "VAE (1, 0)", "recon_mae"), "ratio"] == pytest.approx(2.0)
    assert long.loc[("reconstruction-mean", "VAE (1, 0)", "kl_latent"), "ratio"] == 0.5
    assert long.loc[("reconstruction-mean", "AE", "mean_corr"), "ratio"] == 0.5
    assert np.isnan(long.loc[("reconstruction-mean", "AE", "kl_latent"), "ratio"])
    summary = sensitivity.summary(long.reset_index()).set_index(["setting", "metric"])
    assert summary.loc[("baseline", "recon_mae"), "distance"] == pytest.approx(np.log(2.0))
    # over the AE (0.5) and the VAE (2.0): a geometric mean of 1, a mean distance of log 2
    corr = summary.loc[("reconstruction-mean", "mean_corr")]
    assert corr["ratio"] == pytest.approx(1.0) and corr["distance"] == pytest.approx(np.log(2))
    assert summary.loc[("reconstruction-mean", "kl_latent"), "configurations"] == 1


def test_the_claims_are_judged_on_the_paper_s_families_alone():
    """The field's beta-TCVAE reconstructing below the AE does not make "the AE has the lowest
    MAE" fail: the claims are the paper's, on its families."""
    runs = grid([(0, 0.099), (1, 0.100), (2, 0.101)])
    field = {**run(1.0, 0.0, 0, 0.05, 25.0, 0.9), "model": "tcvae_beta1", "families": "beta-TCVAE"}
    judged = claims.claims(pd.concat([runs, pd.DataFrame([field])]), "2d").set_index("claim")
    assert judged.loc["c: AE lowest MAE", "verdict"] == "holds"
    assert "tcvae" not in " ".join(judged["measured"])
