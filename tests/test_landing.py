"""The report's landing page: the description with the study's findings (armvae.report.landing)."""

import pandas as pd
import pytest
from docutils.core import publish_parts
from helpers import ROOT

from armvae.report.landing import FINDINGS, landing, rst_text

CLAIMS = pd.DataFrame(
    {
        "claim": ["a: KL falls with beta", "e: best mean corr about 0.64 (probe)"],
        "measured": ["25 -> 0.525 (beta 1 -> 100)", "0.546 (vae_beta1_gamma0.1)"],
        "verdict": ["holds", "fails"],
    }
)
PAPER = pd.DataFrame(
    {
        "selection": ["baseline", "baseline", "best mean_corr"],
        "model": ["AE", "VAE", "beta-VAE"],
        "beta": [None, 1.0, 5.0],
        "gamma": [None, 0.0, 0.0],
        "recon_mae_run": [0.192, 0.235, 0.3],
        "recon_mae_paper": [0.022, 0.097, 0.1],
        "kl_latent_run": [None, 25.0, 10.0],
        "kl_latent_paper": [None, 30.09, 17.3],
    }
)


def page() -> str:
    description = (ROOT / "workflow" / "report" / "workflow.rst").read_text()
    return landing(description, {"2d": (CLAIMS, PAPER)}, "default", "abc1234", "2026-12-17", "T")


def test_the_findings_stand_where_the_description_marks_them():
    text = page()
    assert FINDINGS not in text
    assert text.index("What this study found") < text.index("How to read it")
    assert "- a: KL falls with beta: **holds**" in text
    assert "(0.546 (vae\\_beta1\\_gamma0.1))" in text  # no rst emphasis from the underscores
    assert "- AE: Recon. MAE (normalised) 0.192 (paper 0.022)" in text
    assert "- VAE (1, 0): " in text and "Latent KL (nats) 25 (paper 30.1)" in text
    findings = text.split("What this study found")[1].split("How to read it")[0]
    assert "beta-VAE" not in findings  # the baselines only
    assert "commit ``abc1234`` on 2026-12-17" in text


def test_the_page_is_valid_restructured_text():
    """As Snakemake renders it (docutils), once its Jinja parts are filled in."""
    text = page().replace("{{", "").replace("}}", "")
    html = publish_parts(text, writer="html", settings_overrides={"report_level": 2})
    assert "What this study found" in html["html_body"] and "System Message" not in html["whole"]


def test_a_description_without_the_marker_is_refused():
    with pytest.raises(ValueError, match=".. findings"):
        landing("no marker here\n", {}, "default", "abc", "2026-12-17", "T")


def test_text_cannot_open_a_substitution_or_emphasis():
    assert rst_text("|r| of *z*_1") == "\\|r\\| of \\*z\\*\\_1"
