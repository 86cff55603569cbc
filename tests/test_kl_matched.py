"""The paper's beta-VAE points at matched latent KL, on planted KL-versus-beta curves."""

import numpy as np
import pandas as pd
import pytest

from armvae.report import kl_matched
from armvae.study import model_name

PAPER = {1.0: 30.09, 5.0: 17.26, 100.0: 2.48}  # the paper's latent KL at gamma 0


def runs(points: dict[float, float]) -> pd.DataFrame:
    """A gamma-0 run per beta with the given KL; its MAE and correlations are functions of beta
    (linear in log beta), so that their interpolated values are exact; an AE and a gamma-5 run
    that must not enter the curve."""
    rows = [
        {
            "config": "test",
            "variant": "2d",
            "model": model_name(b, 0.0),
            "families": "beta-VAE",
            "beta": b,
            "gamma": 0.0,
            "seed": 0,
            "status": "completed",
            "kl_latent": kl,
            "recon_mae": 0.1 * (1 + np.log(b)),
            "mean_corr": 0.3,
            "probe_corr": 0.5,
        }
        for b, kl in points.items()
    ]
    rows += [
        rows[0] | {"model": "ae", "families": "AE", "beta": None, "gamma": None, "kl_latent": None},
        rows[0] | {"model": model_name(1.0, 5.0), "gamma": 5.0, "kl_latent": 99.0},
    ]
    return pd.DataFrame(rows)


def test_a_curve_at_half_the_papers_betas_matches_at_a_ratio_of_one_half():
    planted = runs({b / 2: kl for b, kl in PAPER.items()})  # the paper's KLs at half its betas
    table = kl_matched.kl_matched(planted, "2d")
    assert list(table["beta_paper"]) == [1.0, 5.0, 100.0]
    assert list(table["kl_latent_paper"]) == [30.09, 17.26, 2.48]
    assert table["beta_run"].to_numpy() == pytest.approx([0.5, 2.5, 50.0])
    assert table["beta_ratio"].to_numpy() == pytest.approx([0.5, 0.5, 0.5])
    assert not table["extrapolated"].any()
    # each metric at the matched beta: the run's own value at that beta
    expected = [0.1 * (1 + np.log(b)) for b in (0.5, 2.5, 50.0)]
    assert table["recon_mae_run"].to_numpy() == pytest.approx(expected)
    assert (table["probe_corr_run"] == 0.5).all() and (
        table["probe_corr_paper"] == [0.39, 0.58, 0.49]
    ).all()


def test_between_two_betas_the_match_is_linear_in_log_beta():
    table = kl_matched.kl_matched(runs({1.0: 30.0, 100.0: 10.0}), "2d").set_index("beta_paper")
    # KL 17.26 lies (30 - 17.26) / 20 of the way from beta 1 to beta 100 in log beta
    assert table.loc[5.0, "beta_run"] == pytest.approx(100 ** ((30 - 17.26) / 20))
    assert not table.loc[5.0, "extrapolated"]


def test_a_kl_beyond_the_grid_is_extrapolated_from_the_nearest_segment_and_flagged():
    table = kl_matched.kl_matched(runs({1.0: 24.0, 10.0: 12.0, 100.0: 4.0}), "2d")
    above, _, below = table.itertuples(index=False)
    assert above.extrapolated and below.extrapolated
    # 30.09 above the curve: from the segment (1, 24) - (10, 12), below beta 1
    assert above.beta_run == pytest.approx(10 ** ((30.09 - 24.0) / (12.0 - 24.0)))
    assert below.beta_run == pytest.approx(10 ** (1 + (2.48 - 12.0) / (4.0 - 12.0)))
    # the metrics are interpolated only: none at an extrapolated beta
    assert np.isnan([above.recon_mae_run, above.mean_corr_run, below.probe_corr_run]).all()


def test_a_kl_more_than_a_segment_beyond_the_grid_gets_no_beta():
    table = kl_matched.kl_matched(runs({1.0: 24.0, 10.0: 23.0}), "2d")  # a nearly flat curve
    assert table["beta_run"].isna().all() and not table["extrapolated"].any()


def test_without_two_betas_nothing_is_matched():
    table = kl_matched.kl_matched(runs({1.0: 24.0}), "2d")
    assert table["beta_run"].isna().all() and not table["extrapolated"].any()
    assert "–" in kl_matched.formatted(table).to_string()


def test_the_tables_are_written_whole_with_the_config(tmp_path):
    kl_matched.write_kl_matched(runs({1.0: 24.0, 10.0: 12.0}), "2d", tmp_path / "kl_matched_2d")
    assert pd.read_csv(tmp_path / "kl_matched_2d.csv")["config"].eq("test").all()
    markdown = (tmp_path / "kl_matched_2d.md").read_text()
    assert "config test" in markdown and "| beta, paper |" in markdown and "*" in markdown
    assert (tmp_path / "kl_matched_2d.html").read_text().startswith("<!DOCTYPE html>")
