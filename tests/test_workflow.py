"""The Snakemake DAG, run for real on the smoke config in a temporary working directory."""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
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
    assert jobs["train"] == jobs["evaluate"] == 2 * 48  # one job per unique run of both variants
    assert jobs["aggregate"] == 1


def test_one_run_is_trained_alone_when_targeted(tmp_path):
    jobs = planned_jobs(snakemake(tmp_path, "-n", "results/runs/3d/vae_beta5_gamma0/seed0/model.pt"))
    assert jobs == {"dataset": 1, "train": 1}


def test_a_run_outside_the_grid_is_refused_by_name(tmp_path):
    result = snakemake(tmp_path, "-n", "results/runs/3d/vae_beta7_gamma0/seed0/model.pt")
    assert result.returncode != 0
    assert "vae_beta7_gamma0/seed0 is not a run of config 'default'" in result.stdout + result.stderr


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
def test_smoke_run_trains_every_run_of_the_grid(smoke_run):
    for variant in ("2d", "3d"):
        models = sorted(p.name for p in (smoke_run / "runs" / variant).iterdir())
        assert models == ["ae", "vae_beta1_gamma0", "vae_beta1_gamma1", "vae_beta5_gamma0",
                          "vae_beta5_gamma1"]
        for model in models:
            folder = smoke_run / "runs" / variant / model / "seed0"
            summary = json.loads((folder / "run.json").read_text())
            assert summary["status"] == "completed" and summary["config"] == "smoke"
            assert (folder / "model.pt").is_file() and (folder / "history.csv").is_file()
            assert not (folder / "resume.pt").exists()


@pytest.mark.workflow
def test_smoke_run_gathers_one_metrics_row_per_run(smoke_run):
    table = pd.read_csv(smoke_run / "metrics.csv")
    assert len(table) == 10 and set(table["variant"]) == {"2d", "3d"}
    assert (table["status"] == "completed").all() and (table["config"] == "smoke").all()
    assert table.loc[table["model"] == "ae", "kl_latent"].isna().all()
    assert table.loc[table["model"] != "ae", "kl_latent"].notna().all()
    for metric in ("recon_mae", "kl_aggregate", "mean_corr", "mig", "sap", "dci_disentanglement",
                   "kinematic_error_recon", "kinematic_error_prior"):
        assert table[metric].notna().all(), metric
    shared = table[(table["model"] == "vae_beta1_gamma0")]
    assert (shared["families"] == "VAE;beta-VAE;Decorr VAE").all()
    for row in table.itertuples():
        metrics = json.loads((smoke_run / "runs" / row.variant / row.model / "seed0" / "metrics.json").read_text())
        assert len(metrics["corr_matrix"]) == 15 and len(metrics["traversal_scores"]) == 15


@pytest.mark.workflow
@pytest.mark.parametrize("extension, new_runs", [
    ("families: {beta-VAE: {beta: [1, 5, 20], gamma: [0]}}", 2),  # one beta value, both variants
    ("training: {seeds: [0, 1]}", 10),  # a second seed of every run
])
def test_extending_the_grid_trains_only_the_new_runs(smoke_run, tmp_path, extension, new_runs):
    extra = tmp_path / "extra.yaml"
    extra.write_text(extension + "\n")
    result = snakemake(smoke_run.parents[1], "-n", "--configfile", str(SMOKE), str(extra))
    assert planned_jobs(result) == {"train": new_runs, "evaluate": new_runs, "aggregate": 1, "all": 1}


@pytest.mark.workflow
def test_completed_run_has_nothing_left_to_do(smoke_run):
    result = snakemake(smoke_run.parents[1], "-n", "--configfile", str(SMOKE))
    assert result.returncode == 0 and "Nothing to be done" in result.stdout + result.stderr
