"""The smoke study on a real SLURM cluster, through Snakemake's SLURM executor plugin.

Run by `make test-slurm`, inside tests/slurm/cluster.sh (which brings a one-node cluster up and
down); `make test` leaves these out (marker ``slurm``). The smoke config, cut down to its 3d
variant (smoke_3d.yaml), runs as SLURM jobs while one training job is cancelled as it runs (a
planted failure, as when a node is lost); the same command run again must redo only the missing
work, and the results must equal a local run's.
"""

import copy
import re
import subprocess
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml
from helpers import ROOT, SMOKE, assert_same_weights, job_counts, snakemake, snakemake_command

pytestmark = pytest.mark.slurm

PROFILE_DIR = ROOT / "profiles" / "slurm"
PROFILE = yaml.safe_load((PROFILE_DIR / "config.yaml").read_text())
# docs/cluster.md: the profile, plus what a cluster without an accounting database
# (like this one) needs.
CLUSTER = [
    "--workflow-profile",
    str(PROFILE_DIR),
    "--slurm-no-account",
    "--slurm-status-command",
    "squeue",
]
# A one-node cluster answers at once: check soon and often, to keep the test short.
QUICK = ["--slurm-init-seconds-before-status-checks", "1", "--seconds-between-status-checks", "1"]
# the smoke study on its 3d variant with one reference encoder: every rule, fewer jobs
SMOKE_ARGS = ["--configfile", str(SMOKE), str(Path(__file__).with_name("smoke_3d.yaml"))]
SMOKE_ON_SLURM = [*CLUSTER, *QUICK, *SMOKE_ARGS]
OUTPUTS = ["metrics.csv", "metrics.json", "tables/table1_3d.csv"]
CANCELLED = (
    "rule_train_wildcards_3d_ae_0"  # the SLURM job comment of the run whose job is cancelled
)


def slurm_jobs(*logs: str) -> pd.DataFrame:
    """The SLURM jobs that these Snakemake logs submitted, as the cluster still lists them
    (the test cluster keeps finished ones for an hour: MinJobAge), or every job it lists."""
    out = subprocess.run(
        ["squeue", "--states=all", "--noheader", "--format=%i|%k|%T|%m|%l"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    jobs = pd.DataFrame(
        [line.split("|") for line in out.splitlines()],
        columns=["id", "comment", "state", "memory", "time_limit"],
    )
    jobs["rule"] = jobs["comment"].str.extract(r"^rule_(\w+?)(?:_wildcards_|$)")[0]
    submitted = {i for log in logs for i in re.findall(r"submitted with SLURM jobid (\d+)", log)}
    return jobs[jobs["id"].isin(submitted)] if logs else jobs


def gpus_requested(job_id: str) -> str | None:
    """The job's GPU request as SLURM holds it (``gres:gpu:1``), or None."""
    out = subprocess.run(
        ["scontrol", "show", "job", job_id], capture_output=True, text=True, check=True
    ).stdout
    match = re.search(r"TresPerJob=(\S*gpu\S*)", out)
    return match and match[1]


def run_cancelling(
    workdir, comment: str, timeout: float = 1800
) -> tuple[subprocess.CompletedProcess, str]:
    """The smoke study on SLURM, cancelling the job with ``comment`` as soon as it runs; returns
    Snakemake's result (its log as stderr) and the cancelled SLURM job id. ``timeout`` only
    guards against a hang: on a slow 2-core machine (no AMX), with another study running beside
    it, the run took over 10 minutes (2026-12-16)."""
    cmd, env = snakemake_command(workdir, *SMOKE_ON_SLURM)
    deadline, cancelled = time.monotonic() + timeout, None
    # the log goes to a file: a pipe left unread while polling could fill up and stall Snakemake
    with open(workdir / "snakemake-first-run.log", "w+") as log:
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env)
        while cancelled is None and proc.poll() is None and time.monotonic() < deadline:
            jobs = slurm_jobs()
            running = jobs[(jobs["comment"] == comment) & (jobs["state"] == "RUNNING")]
            if len(running):
                cancelled = running["id"].iloc[0]
                subprocess.run(["scancel", cancelled], check=True)
            time.sleep(0.2)
        proc.wait(timeout=max(1.0, deadline - time.monotonic()))
        log.seek(0)
        output = log.read()
    assert cancelled is not None, f"job {comment} never ran:\n{output}"
    return subprocess.CompletedProcess(cmd, proc.returncode, "", output), cancelled


def assert_same_results(a, b):
    """Metrics, Table 1 and every model's weights equal between two results folders."""
    for name in OUTPUTS:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    models = sorted(p.relative_to(a) for p in a.glob("runs/*/*/seed*/model.pt"))
    assert models and models == sorted(p.relative_to(b) for p in b.glob("runs/*/*/seed*/model.pt"))
    for model in models:
        assert_same_weights(a / model, b / model)


@pytest.fixture(scope="module")
def local(tmp_path_factory):
    """The smoke study run locally, as far as the outputs compared (its notebooks left out)."""
    workdir = tmp_path_factory.mktemp("local")
    targets = [f"results/smoke/{name}" for name in OUTPUTS]
    result = snakemake(workdir, *targets, "--cores", "2", *SMOKE_ARGS)
    assert result.returncode == 0, result.stderr
    return workdir / "results" / "smoke"


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """The smoke study on SLURM with one job cancelled, then the same command again."""
    workdir = tmp_path_factory.mktemp("cluster")
    failed, cancelled = run_cancelling(workdir, CANCELLED)
    rerun = snakemake(workdir, *SMOKE_ON_SLURM)
    return {
        "workdir": workdir,
        "results": workdir / "results" / "smoke",
        "failed": failed,
        "cancelled": cancelled,
        "rerun": rerun,
    }


def test_the_cluster_page_shows_the_command_tested_here():
    page = (ROOT / "docs" / "cluster.md").read_text()
    command = ["snakemake", *CLUSTER, *SMOKE_ARGS]
    assert " ".join(command).replace(f"{ROOT}/", "") in page
    assert " ".join(QUICK) in page
    # the README's command and the page's are the same
    paper = "snakemake --workflow-profile profiles/slurm --configfile configs/paper.yaml"
    assert paper in page and paper in (ROOT / "README.md").read_text()


def test_the_failed_job_is_reported_with_its_logs(cluster):
    failed, workdir = cluster["failed"], cluster["workdir"]
    assert failed.returncode != 0
    assert (
        "Error in rule train" in failed.stderr
        and f"SLURM-job '{cluster['cancelled']}' failed" in failed.stderr
    )
    assert "results/smoke/logs/train/3d/ae/seed0.log" in failed.stderr
    slurm_log = f".snakemake/slurm_logs/rule_train/3d_ae_0/{cluster['cancelled']}.log"
    assert str(workdir / slurm_log) in failed.stderr and (workdir / slurm_log).is_file()


def test_the_rerun_redoes_only_the_missing_work(cluster):
    rerun = cluster["rerun"]
    assert rerun.returncode == 0, rerun.stderr
    redone = job_counts(rerun.stderr)
    assert redone["train"] == 1 and redone["evaluate"] == 1, redone  # the cancelled run alone
    assert "dataset" not in redone and sum(redone.values()) < sum(
        job_counts(cluster["failed"].stderr).values()
    )


def test_every_job_ran_as_a_slurm_job_with_the_profiles_resources(cluster):
    jobs = slurm_jobs(cluster["failed"].stderr, cluster["rerun"].stderr)
    assert jobs.loc[jobs["state"] != "COMPLETED", "id"].tolist() == [cluster["cancelled"]]
    # the first run's plan, each job done once: by the first run, or (the missing work) the rerun
    planned = {rule: n for rule, n in job_counts(cluster["failed"].stderr).items() if rule != "all"}
    assert jobs.loc[jobs["state"] == "COMPLETED", "rule"].value_counts().to_dict() == planned
    train, asked = jobs[jobs["rule"] == "train"], PROFILE["set-resources"]["train"]
    hours, minutes = divmod(asked["runtime"], 60)  # squeue writes the limit as h:mm:ss
    assert (train["memory"] == f"{asked['mem_mb']}M").all()
    assert (train["time_limit"] == f"{hours}:{minutes:02d}:00").all()
    assert all(gpus_requested(job) is None for job in train["id"])


def test_the_profiles_gpu_choice_trains_in_a_gpu_allocation(tmp_path):
    """docs/cluster.md: `gpu: 1` under train in the profile; the test node's GPU is a stand-in, so
    the job still trains on the CPU, but SLURM schedules it as a GPU job."""
    profile = copy.deepcopy(PROFILE)
    profile["set-resources"]["train"]["gpu"] = 1
    (tmp_path / "profile").mkdir()
    (tmp_path / "profile" / "config.yaml").write_text(yaml.safe_dump(profile))
    model = "results/smoke/runs/3d/vae_beta5_gamma1/seed0/model.pt"
    cluster = [str(tmp_path / "profile") if arg == str(PROFILE_DIR) else arg for arg in CLUSTER]
    # the target first: --configfile takes every argument after it
    result = snakemake(tmp_path / "work", model, *cluster, *QUICK, *SMOKE_ARGS)
    assert result.returncode == 0, result.stderr
    jobs = slurm_jobs(result.stderr).set_index("rule")["id"]
    assert gpus_requested(jobs["train"]) == "gres:gpu:1" and gpus_requested(jobs["dataset"]) is None
    assert (tmp_path / "work" / model).is_file()


def test_results_equal_those_of_a_local_run(cluster, local):
    assert_same_results(cluster["results"], local)
