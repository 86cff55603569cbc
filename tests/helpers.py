"""What several test modules share: the project's paths, running its workflow, comparing runs."""

import os
import re
import subprocess
import sys
from pathlib import Path

import torch
import yaml

from armvae.config import load_config
from armvae.data.dataset import load
from armvae.layout import RunFiles
from armvae.train.loop import train

ROOT = Path(__file__).resolve().parents[1]
SMOKE = ROOT / "configs" / "smoke.yaml"
SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"


def snakemake_command(workdir: Path, *args: str) -> tuple[list[str], dict]:
    """The command and environment that run this project's workflow in ``workdir`` with the
    snakemake of this environment."""
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    snakefile = ["--snakefile", str(ROOT / "Snakefile"), "--directory", str(workdir)]
    return [sys.executable, "-m", "snakemake", *snakefile, *args], env


def snakemake(workdir: Path, *args: str) -> subprocess.CompletedProcess:
    cmd, env = snakemake_command(workdir, *args)
    return subprocess.run(cmd, capture_output=True, text=True, env=env)


def assert_same_weights(a: Path, b: Path):
    """Two model.pt files hold exactly the same weights, final and kept snapshots alike."""
    ca, cb = (torch.load(path, weights_only=False) for path in (a, b))
    assert ca["snapshots"].keys() == cb["snapshots"].keys()
    pairs = [(ca["state_dict"], cb["state_dict"])]
    pairs += [(ca["snapshots"][e], cb["snapshots"][e]) for e in ca["snapshots"]]
    for wa, wb in pairs:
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


def merged_config(*overlays: Path) -> dict:
    """config.yaml with the ``--configfile`` overlays, as the Snakefile sees it."""
    return load_config(*overlays)


def run_in_process(data_dir, folder, run) -> dict:
    """Train ``run`` on the dataset in ``data_dir`` into ``folder``: its summary."""
    folder.mkdir(parents=True, exist_ok=True)
    return train(
        run, load(data_dir), RunFiles.in_folder(folder), config_name="test", progress=False
    )


SMOKE_CONFIG = merged_config(SMOKE)

# evaluation settings small enough for a test
EVALUATION_SETTINGS = {
    **yaml.safe_load((ROOT / "config.yaml").read_text())["evaluation"],
    "metric_samples": 300,
    "dci_trees": 5,
    "prior_samples": 50,
}


# The Snakemake report in a window of 1400 x 900 pixels (snakemake/report/html_reporter/template):
# an image is shown at its pixel size, centred in the content pane (so that what is taller than
# the pane loses its top) and no wider than it (Tailwind's img max-width: 100 %). The pane is
# the window beside the menu, less its padding (p-3: 12 pixels a side); the widest, with the menu
# hidden, scales a wide image down least: the bound that every figure must meet
REPORT_PANE = (1400 - 2 * 12, 900 - 2 * 12)


def shown_whole(pixels: tuple[int, int]) -> bool:
    """Whether an image of ``pixels`` (width, height) is shown whole in the report's pane."""
    width, height = pixels
    return height * min(1.0, REPORT_PANE[0] / width) <= REPORT_PANE[1]
