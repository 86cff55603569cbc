"""The report's landing page: the description with the study's findings (armvae.report.landing)."""

from types import SimpleNamespace

import jinja2
import pandas as pd
import pytest
from docutils.core import publish_parts
from helpers import ROOT

from armvae.config import load_config
from armvae.report.landing import FINDINGS, landing, rst_text, tally

CLAIMS = pd.DataFrame(
    {
        "claim": ["a: KL falls with beta", "e: best mean corr about 0.64 (probe)", "c: AE"],
        "measured": ["25 -> 0.525 (beta 1 -> 100)", "0.546 (vae_beta1_gamma0.1)", "0.19"],
        "verdict": ["holds", "fails", "holds"],
    }
)


def page() -> str:
    description = (ROOT / "workflow" / "report" / "workflow.rst").read_text()
    findings = {"2d": CLAIMS, "3d_x": CLAIMS.iloc[:1]}
    return landing(description, findings, "default", "abc1234", "2026-12-17", "T")


def test_the_findings_are_one_paragraph_where_the_description_marks_them():
    text = page()
    assert FINDINGS not in text
    assert text.index("**Disentangling VAEs") < text.index("**Found**") < text.index("Where to")
    (found,) = [p for p in text.split("\n\n") if p.startswith("**Found**")]
    assert found == (
        "**Found**: of the paper's claims, judged against the seed spread, on 2d 2 hold, "
        "1 fails of 3; on 3d\\_x 1 holds of 1 (*T*, first in the menu). Made from config "
        "default at commit abc1234 on 2026-12-17."
    )


def test_a_tally_counts_each_verdict_in_the_claims_order_and_refuses_others():
    verdicts = ["not resolved", "fails", "holds", "not resolved", "not evaluable"]
    assert tally(pd.DataFrame({"verdict": verdicts})) == (
        "1 holds, 1 fails, 2 not resolved, 1 not evaluable"
    )
    with pytest.raises(ValueError, match=r"verdicts \['passed'\]: expected one of"):
        tally(pd.DataFrame({"verdict": ["holds", "passed"]}))


def test_the_page_is_valid_restructured_text():
    """As Snakemake renders it: its Jinja parts filled in from the config, then docutils."""
    text = jinja2.Template(page()).render(snakemake=SimpleNamespace(config=load_config()))
    assert "config ``default``, variants ``2d, 3d``, 20000 trajectories" in " ".join(text.split())
    html = publish_parts(text, writer="html", settings_overrides={"report_level": 2})
    assert "Found" in html["html_body"] and "System Message" not in html["whole"]


def test_a_description_without_the_marker_is_refused():
    with pytest.raises(ValueError, match=".. findings"):
        landing("no marker here\n", {}, "default", "abc", "2026-12-17", "T")


def test_rst_text_escapes_what_restructured_text_would_read_as_markup():
    assert rst_text("|r| of z_1 *and* `x`") == "\\|r\\| of z\\_1 \\*and\\* \\`x\\`"
