import copy
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
SMOKE = ROOT / "configs" / "smoke.yaml"


def snakemake_command(workdir: Path, *args: str) -> tuple[list[str], dict]:
    """The command and environment that run this project's workflow in ``workdir`` with the
    snakemake of this environment."""
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    return [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"),
            "--directory", str(workdir), *args], env


def snakemake(workdir: Path, *args: str) -> subprocess.CompletedProcess:
    cmd, env = snakemake_command(workdir, *args)
    return subprocess.run(cmd, capture_output=True, text=True, env=env)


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
