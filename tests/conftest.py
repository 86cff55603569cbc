import copy
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import torch
import yaml

ROOT = Path(__file__).resolve().parents[1]
SMOKE = ROOT / "configs" / "smoke.yaml"


def snakemake_command(workdir: Path, *args: str) -> tuple[list[str], dict]:
    """The command and environment that run this project's workflow in ``workdir`` with the
    snakemake of this environment."""
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    return [
        sys.executable,
        "-m",
        "snakemake",
        "--snakefile",
        str(ROOT / "Snakefile"),
        "--directory",
        str(workdir),
        *args,
    ], env


def snakemake(workdir: Path, *args: str) -> subprocess.CompletedProcess:
    cmd, env = snakemake_command(workdir, *args)
    return subprocess.run(cmd, capture_output=True, text=True, env=env)


def assert_same_weights(a: Path, b: Path):
    """Two model.pt files hold exactly the same weights."""
    wa, wb = (
        torch.load(a, weights_only=False)["state_dict"],
        torch.load(b, weights_only=False)["state_dict"],
    )
    assert wa.keys() == wb.keys()
    for key in wa:
        assert torch.equal(wa[key], wb[key]), (a, key)


def job_counts(log: str) -> dict:
    """Rule -> job count from the job-stats table that Snakemake prints before it runs."""
    return {m[1]: int(m[2]) for m in re.finditer(r"^(\w+)\s+(\d+)$", log, re.M) if m[1] != "total"}


def planned_jobs(result: subprocess.CompletedProcess) -> dict:
    """Rule -> job count of a dry run."""
    assert result.returncode == 0, result.stderr
    return job_counts(result.stdout)


@pytest.fixture(scope="session")
def default_config() -> dict:
    return yaml.safe_load((ROOT / "config.yaml").read_text())


@pytest.fixture
def config(default_config) -> dict:
    """A fresh, mutable copy of config.yaml."""
    return copy.deepcopy(default_config)
