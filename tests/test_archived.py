"""Every archived table is what today's code renders from its archive's own data."""

import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from armvae.report import archived

ARCHIVES = Path(__file__).parents[1] / "docs" / "results"


def test_every_archived_table_is_what_its_data_renders():
    stale = archived.render_archives(ARCHIVES, check=True)
    assert not stale, "run: python -m armvae render-archives"


def test_a_stale_table_is_named_and_rendered_anew(tmp_path):
    root = tmp_path / "archives"
    for study in ARCHIVES.glob("default*"):  # the default study at every seed archived
        shutil.copytree(study, root / study.name)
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


def test_a_run_two_archives_of_a_study_hold_counts_once_and_only_alike(tmp_path):
    """The default study's extra seeds hold the AE at seed 1, and so does its archive at seed 1."""

    def run(model, seed, mae):
        return {"variant": "2d", "model": model, "seed": seed, "setting": "baseline"} | {
            "epoch": 8.0,
            "final": True,
            "recon_mae": mae,
        }

    def folder(name, rows):
        (tmp_path / name).mkdir()
        pd.DataFrame(rows).assign(config=name).to_csv(tmp_path / name / "metrics.csv", index=False)
        return tmp_path / name

    default = folder("default", [run("ae", 0, 0.19), run("ae", 1, 0.21)])
    seed1 = folder("default-seed1", [run("ae", 1, 0.21), run("vae", 1, 0.3)])
    joined = archived.joined_metrics([default, seed1], "default")
    pairs = sorted(zip(joined["model"], joined["seed"], strict=True))
    assert pairs == [("ae", 0), ("ae", 1), ("vae", 1)]
    assert set(joined["config"]) == {"default (seeds 0, 1)"}
    unlike = folder("default-again", [run("ae", 1, 0.22)])
    with pytest.raises(ValueError, match="different numbers for the runs 2d/ae/seed1"):
        archived.joined_metrics([default, unlike], "default")
