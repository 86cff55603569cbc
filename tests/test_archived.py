"""Every archived table is what today's code renders from its archive's own data."""

import shutil
import subprocess
import sys
from pathlib import Path

from armvae.report import archived

ARCHIVES = Path(__file__).parents[1] / "docs" / "results"


def test_every_archived_table_is_what_its_data_renders():
    stale = archived.render_archives(ARCHIVES, check=True)
    assert not stale, "run: python -m armvae render-archives"


def test_a_stale_table_is_named_and_rendered_anew(tmp_path):
    root = tmp_path / "archives"
    shutil.copytree(ARCHIVES / "default", root / "default")
    tables = root / "default" / "tables"
    kept = (tables / "table1_2d.md").read_text()
    (tables / "table1_2d.md").write_text("typed by hand\n")
    standard = (tables / "standard_2d.md").read_text()
    (tables / "standard_2d.md").unlink()  # a table today's code adds
    command = [sys.executable, "-m", "armvae", "render-archives", "--archives", str(root)]
    check = subprocess.run([*command, "--check"], capture_output=True, text=True)
    assert check.returncode == 1 and "default/tables/table1_2d.md: out of step" in check.stdout
    assert "default/tables/standard_2d.md: out of step" in check.stdout
    assert (tables / "table1_2d.md").read_text() == "typed by hand\n"  # a check writes nothing
    subprocess.run(command, check=True, capture_output=True)
    assert (tables / "table1_2d.md").read_text() == kept
    assert (tables / "standard_2d.md").read_text() == standard
