"""docs/results.md: its tables are the archives' own, never typed."""

import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from test_budget import archive

from armvae.report.facts import Facts, against
from armvae.report.kl_matched import kl_matched
from armvae.report.paper import comparison, paper_table1
from armvae.report.results_page import FACT, fill, outside_facts

DOCS = Path(__file__).parents[1] / "docs"


def test_a_block_holds_the_archived_file_and_a_study_line_its_provenance(tmp_path):
    archive(tmp_path / "planted")
    (tmp_path / "planted" / "tables").mkdir(exist_ok=True)
    (tmp_path / "planted" / "tables" / "t.md").write_text("| a |\n|---|\n| 1 |\n")
    page = (
        "# Results\n<!-- archive: planted -->\nstale\n<!-- end -->\nprose stays\n"
        "<!-- archive: planted/tables/t.md -->\n| a |\n| 0 |\n<!-- end -->\n"
    )
    filled = fill(page, tmp_path)
    assert "| 1 |" in filled and "| 0 |" not in filled and "stale" not in filled
    assert "prose stays" in filled and "Study `planted`: N = 1,000,000" not in filled
    assert "N = 1,000,000, 10 epochs" in filled and "commit `abc`" in filled
    assert fill(filled, tmp_path) == filled  # filling a filled page changes nothing


def test_a_block_naming_a_file_no_archive_holds_is_refused_by_name(tmp_path):
    with pytest.raises(FileNotFoundError, match="names planted/tables/t.md"):
        fill("<!-- archive: planted/tables/t.md -->\n<!-- end -->\n", tmp_path)


def test_the_results_page_is_filled_from_the_archives_in_the_repository():
    page = (DOCS / "results.md").read_text()
    assert fill(page, DOCS / "results") == page, "run: python -m armvae results-page"


ROOT = Path(__file__).parents[1]
# A configuration's label holds numbers that are no measurement: (5, 0), (0.1, 5)
LABEL = re.compile(r"\(\d[\d.]*, \d[\d.]*\)")
MEASURED = re.compile(r"\d\.\d|\d ?%|\de\d")  # a decimal, a percentage, a budget


def typed_numbers(text: str) -> list[str]:
    """The numbers of ``text`` that no fact filled in."""
    return MEASURED.findall(LABEL.sub(" ", outside_facts(text)))


def section(page: str, start: str, end: str) -> str:
    return page[page.index(start) : page.index(end)]


def test_a_fact_is_filled_from_the_archives_and_refused_by_name_when_unknown():
    page = "AE <!-- fact budget default 2d ae recon_mae largest -->0.5<!-- /fact --> at 7e6\n"
    filled = fill(page, DOCS / "results")
    value = re.search(r"-->([^<]*)<!-- /fact", filled).group(1)
    assert value != "0.5" and float(value) == pytest.approx(0.0627, rel=0.01)
    with pytest.raises(FileNotFoundError, match="names the study nowhere"):
        fill("<!-- fact budget nowhere 2d ae recon_mae largest --><!-- /fact -->", DOCS / "results")
    with pytest.raises(ValueError, match="field 'median'"):
        fill("<!-- fact budget default 2d ae recon_mae median --><!-- /fact -->", DOCS / "results")
    with pytest.raises(ValueError, match="kind 'guess'"):
        fill("<!-- fact guess 1 --><!-- /fact -->", DOCS / "results")


def test_a_number_typed_by_hand_is_found():
    assert typed_numbers("VAE (1, 0) at <!-- fact x -->0.5<!-- /fact -->, beta 5") == []
    assert typed_numbers("VAE (1, 0) reaches 0.5 at 7e6, within 5 %") == ["0.5", "7e6", "5 %"]


def test_the_findings_hold_no_number_typed_by_hand():
    answer = section(
        (DOCS / "results.md").read_text(), "## The answer so far", "## The default study"
    )
    readme = section((ROOT / "README.md").read_text(), "What it found so far", "The whole study")
    assert typed_numbers(answer) == [] and typed_numbers(readme) == []
    assert fill(readme, DOCS / "results") == readme, "run: python -m armvae results-page"


def test_the_readme_shows_an_archived_figure_and_table_before_its_prose():
    """Above "What it found so far": a figure of an archive and five rows whose every cell is a
    fact, as the archives fill them in."""
    head = section((ROOT / "README.md").read_text(), "# Disentangling", "What it found so far")
    (image,) = re.findall(r"!\[[^]]+\]\((docs/results/[^)]+\.png)\)", head)
    assert (ROOT / image).is_file(), image
    rows = [line for line in head.splitlines() if line.startswith("| ")][1:]
    assert len(rows) == 5
    for row in rows:
        cells = [c.strip() for c in row.strip("|").split("|")][1:]
        assert all(FACT.fullmatch(c) for c in cells), row
    assert fill(head, DOCS / "results") == head, "run: python -m armvae results-page"


def test_a_families_fact_reads_the_row_a_selection_picked():
    page = (
        "<!-- fact families default 2d beta-VAE 'best mean corr.' configuration --><!-- /fact -->"
        ', <!-- fact families default 2d VAE "nearest the VAE\'s KL" seeds --><!-- /fact -->'
    )
    assert outside_facts(fill(page, DOCS / "results")) == " ,  "
    assert ">beta 100, gamma 0<" in fill(page, DOCS / "results")
    with pytest.raises(ValueError, match="which the table lacks"):
        fill(
            "<!-- fact families default 2d AE 'best mean corr.' mig --><!-- /fact -->",
            DOCS / "results",
        )


def test_a_row_is_judged_against_the_vae_by_the_larger_seed_spread():
    vae = pd.Series({"mig": 0.010, "mig_std": 0.002})
    assert against(pd.Series({"mig": 0.013}), vae, "mig") == "within 2 seed sds of the VAE's"
    assert against(pd.Series({"mig": 0.015}), vae, "mig") == (
        "above the VAE's by more than 2 seed sds"
    )
    assert against(pd.Series({"mig": 0.004}), vae, "mig").startswith("below")
    # the larger spread of the two: a row noisier than the VAE is judged by its own
    noisy = pd.Series({"mig": 0.015, "mig_std": 0.003})
    assert against(noisy, vae, "mig") == "within 2 seed sds of the VAE's"
    no_spread = pd.Series({"mig": 0.010, "mig_std": float("nan")})
    assert against(pd.Series({"mig": 0.5}), no_spread, "mig") == "not resolved (no seed spread)"
    # the grid's largest spread reads "within": the verdict says it rests on the yardstick
    assert against(pd.Series({"mig": 0.015}), vae, "mig", grid=0.004) == (
        "above the VAE's by more than 2 seed sds"
        " (fragile: within 2 seed sds of the VAE's by the grid's largest spread)"
    )
    assert against(pd.Series({"mig": 0.025}), vae, "mig", grid=0.004).startswith("above")
    assert "fragile" not in against(pd.Series({"mig": 0.025}), vae, "mig", grid=0.004)


def test_a_model_fact_reads_a_final_model_over_its_seeds_and_names_what_it_lacks():
    runs = Facts(DOCS / "results").runs("default")
    ae = runs[(runs["variant"] == "3d") & (runs["model"] == "ae")]["mean_corr"]
    assert len(ae) == 3  # the default study's three seeds, joined
    filled = fill("<!-- fact model default 3d ae mean_corr --><!-- /fact -->", DOCS / "results")
    assert f">{ae.mean():.3g} ± {ae.std():.3g}<" in filled
    pca = fill("<!-- fact model default 2d pca recon_mae --><!-- /fact -->", DOCS / "results")
    assert "±" not in pca  # a reference encoder is fitted once
    with pytest.raises(ValueError, match="which default lacks"):
        fill("<!-- fact model default 2d nosuch mean_corr --><!-- /fact -->", DOCS / "results")


def test_a_matched_fact_reads_the_kl_matched_table_and_a_distance_the_ratios():
    runs = Facts(DOCS / "results").runs("default")
    point = kl_matched(runs, "2d").set_index("beta_paper").loc[5.0]
    page = "<!-- fact matched default 2d 5 beta_ratio --><!-- /fact -->"
    assert float(outside_facts_value(fill(page, DOCS / "results"))) == pytest.approx(
        point["beta_ratio"], rel=5e-3
    )
    table = comparison(runs, "2d").assign(run_model=paper_table1()["run_model"])
    ratios = table.drop_duplicates("run_model")["probe_corr_ratio"].dropna()
    page = "<!-- fact distance default 2d probe_corr --><!-- /fact -->"
    assert outside_facts_value(fill(page, DOCS / "results")) == (
        f"{np.abs(np.log(ratios)).mean():.2f}"
    )
    with pytest.raises(ValueError, match="beta-VAE point at beta 7.0"):
        fill("<!-- fact matched default 2d 7 beta_ratio --><!-- /fact -->", DOCS / "results")


def outside_facts_value(filled: str) -> str:
    """The one fact's value in a filled page."""
    return FACT.fullmatch(filled)["body"]
