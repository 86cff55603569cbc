"""docs/results.md: its tables are the archives' own, never typed."""

from pathlib import Path

import pytest
from test_budget import archive

from armvae.report.results_page import fill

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
