"""The smoke study on a real SLURM cluster, through Snakemake's SLURM executor plugin.

Run by `make test-slurm`, inside tests/slurm/cluster.sh (which brings a one-node cluster up and
down); `make test` leaves these out (marker ``slurm``). In order: a local reference run, the same
config as SLURM jobs (results must be equal), a planted failure (reported with its log), and the
re-run after the fix (only the missing work is redone).
"""

import subprocess

import pandas as pd
import pytest
import torch

from conftest import ROOT, SMOKE, job_counts, snakemake

pytestmark = pytest.mark.slurm

# README, "Running on a cluster": the profile, plus what a cluster without an accounting database
# (like this one) needs.
CLUSTER = ["--workflow-profile", str(ROOT / "profiles" / "slurm"), "--slurm-no-account",
           "--slurm-status-command", "squeue"]
# A one-node cluster answers at once: check soon and often, to keep the test short.
QUICK = ["--slurm-init-seconds-before-status-checks", "2", "--seconds-between-status-checks", "2"]
SMOKE_ARGS = ["--configfile", str(SMOKE)]
OUTPUTS = ["metrics.csv", "metrics.json", "tables/table1_2d.csv", "tables/table1_3d.csv"]


def on_slurm(workdir, *args):
    return snakemake(workdir, *CLUSTER, *QUICK, *SMOKE_ARGS, *args)


def slurm_jobs() -> pd.DataFrame:
    """Every job the cluster still remembers (MinJobAge keeps finished ones for 5 minutes)."""
    out = subprocess.run(["squeue", "--states=all", "--noheader", "--format=%i|%k|%T|%m|%l"],
                         capture_output=True, text=True, check=True).stdout
    rows = [line.split("|") for line in out.splitlines()]
    return pd.DataFrame(rows, columns=["id", "comment", "state", "memory", "time_limit"])


def assert_same_results(a, b):
    """Metrics, Table 1 and every model's weights equal between two results folders."""
    for name in OUTPUTS:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    models = sorted(p.relative_to(a) for p in a.glob("runs/*/*/seed*/model.pt"))
    assert models and models == sorted(p.relative_to(b) for p in b.glob("runs/*/*/seed*/model.pt"))
    for model in models:
        wa, wb = (torch.load(root / model, weights_only=False)["state_dict"] for root in (a, b))
        assert all(torch.equal(wa[k], wb[k]) for k in wa), model


@pytest.fixture(scope="module")
def local(tmp_path_factory):
    workdir = tmp_path_factory.mktemp("local")
    result = snakemake(workdir, "--cores", "2", *SMOKE_ARGS)
    assert result.returncode == 0, result.stderr
    return workdir / "results" / "smoke"


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """The smoke study run as SLURM jobs; returns (results folder, Snakemake's log)."""
    workdir = tmp_path_factory.mktemp("cluster")
    result = on_slurm(workdir)
    assert result.returncode == 0, result.stderr
    return workdir / "results" / "smoke", result.stderr


def test_the_readme_shows_the_command_tested_here():
    readme = (ROOT / "README.md").read_text()
    command = ["snakemake", *CLUSTER, *SMOKE_ARGS]
    assert " ".join(command).replace(f"{ROOT}/", "") in readme
    assert " ".join(QUICK) in readme


def test_every_job_runs_as_a_slurm_job_with_the_profiles_resources(cluster):
    _, log = cluster
    planned = job_counts(log)
    jobs = slurm_jobs()
    jobs["rule"] = jobs["comment"].str.extract(r"^rule_(\w+?)(?:_wildcards_|$)")[0]
    assert (jobs["state"] == "COMPLETED").all()
    assert jobs["rule"].value_counts().to_dict() == {r: n for r, n in planned.items() if r != "all"}
    train = jobs[jobs["rule"] == "train"]
    assert (train["memory"] == "8000M").all() and (train["time_limit"] == "3:00:00").all()


def test_results_equal_those_of_a_local_run(cluster, local):
    assert_same_results(cluster[0], local)


def test_failed_job_is_reported_with_its_log_and_rerun_redoes_only_the_missing_work(cluster, local):
    results, _ = cluster
    model = results / "runs" / "3d" / "ae" / "seed0" / "model.pt"
    model.write_bytes(model.read_bytes()[:100])  # planted: a corrupt model file
    failed = on_slurm(results.parents[1])
    assert failed.returncode != 0
    log = results / "logs" / "evaluate" / "3d" / "ae" / "seed0.log"
    assert "Error in rule evaluate" in failed.stderr and str(log.relative_to(results.parents[1])) in failed.stderr
    assert f"{model.relative_to(results.parents[1])}" in log.read_text()
    assert "FAILED" in set(slurm_jobs()["state"])

    model.unlink()  # the fix: train that run again
    fixed = on_slurm(results.parents[1])
    assert fixed.returncode == 0, fixed.stderr
    redone = job_counts(fixed.stderr)
    assert redone["train"] == 1 and redone["evaluate"] == 1 and "dataset" not in redone
    assert_same_results(results, local)

