"""The Snakemake DAG, run for real on the smoke config in a temporary working directory."""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT

SMOKE = ROOT / "configs" / "smoke.yaml"
PNG_MAGIC, PDF_MAGIC = b"\x89PNG\r\n\x1a\n", b"%PDF"


def snakemake(workdir: Path, *args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"),
           "--directory", str(workdir), *args]
    return subprocess.run(cmd, capture_output=True, text=True, env=env)


def planned_jobs(result: subprocess.CompletedProcess) -> dict:
    """Rule -> job count from a dry run's job-stats table."""
    assert result.returncode == 0, result.stderr
    return {m[1]: int(m[2]) for m in re.finditer(r"^(\w+)\s+(\d+)$", result.stdout, re.M)
            if m[1] != "total"}


def test_default_dry_run_shows_the_dag(tmp_path):
    jobs = planned_jobs(snakemake(tmp_path, "-n"))
    assert jobs["dataset"] == 2 and jobs["dataset_notebook"] == 2 and jobs["all"] == 1


@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory) -> Path:
    workdir = tmp_path_factory.mktemp("smoke")
    result = snakemake(workdir, "--cores", "2", "--configfile", str(SMOKE))
    assert result.returncode == 0, result.stdout + result.stderr
    return workdir / "results" / "smoke"


@pytest.mark.workflow
def test_smoke_run_builds_both_datasets(smoke_run):
    for variant, channels in (("2d", 5), ("3d", 6)):
        meta = json.loads((smoke_run / "data" / variant / "meta.json").read_text())
        assert meta["config"] == "smoke" and meta["n_train"] + meta["n_test"] == 400
        assert len(meta["channels"]) == channels
        assert (smoke_run / "logs" / "dataset" / f"{variant}.log").read_text().strip()
        assert (smoke_run / "benchmarks" / "dataset" / f"{variant}.tsv").is_file()


@pytest.mark.workflow
def test_smoke_run_draws_figures_1_and_2_as_real_images(smoke_run):
    for variant in ("2d", "3d"):
        for stem in (f"fig1_trajectories_{variant}", f"fig2_arm_{variant}"):
            png = (smoke_run / "figures" / f"{stem}.png").read_bytes()
            pdf = (smoke_run / "figures" / f"{stem}.pdf").read_bytes()
            assert png.startswith(PNG_MAGIC) and len(png) > 10_000
            assert pdf.startswith(PDF_MAGIC) and len(pdf) > 5_000


@pytest.mark.workflow
def test_smoke_run_keeps_executed_notebooks(smoke_run):
    for variant in ("2d", "3d"):
        notebook = json.loads((smoke_run / "notebooks" / f"dataset_{variant}.ipynb").read_text())
        code = [c for c in notebook["cells"] if c["cell_type"] == "code"]
        assert all(c["execution_count"] for c in code)
        assert not any(o.get("output_type") == "error" for c in code for o in c["outputs"])
        injected = [c for c in code if "injected-parameters" in c["metadata"].get("tags", [])]
        assert f"data/{variant}" in "".join(injected[0]["source"])


@pytest.mark.workflow
def test_completed_run_has_nothing_left_to_do(smoke_run):
    result = snakemake(smoke_run.parents[1], "-n", "--configfile", str(SMOKE))
    assert result.returncode == 0 and "Nothing to be done" in result.stdout + result.stderr
