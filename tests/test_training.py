"""The training job: determinism, resume after a real kill, divergence."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import torch
from helpers import assert_same_weights

from armvae.dataset import DatasetSpec, generate, load
from armvae.layout import RunFiles
from armvae.models import TERMS
from armvae.training import load_trained, resume_identity, train


@pytest.fixture(scope="module")
def data_dir(tmp_path_factory) -> Path:
    directory = tmp_path_factory.mktemp("data") / "3d"
    generate(directory, DatasetSpec("3d", 8000, 0.7, 100, (0.5, 0.5), 0), config_name="test")
    return directory


@pytest.fixture
def run(make_run):
    return make_run()


def run_in_process(data_dir, folder, run) -> dict:
    folder.mkdir(parents=True, exist_ok=True)
    return train(
        run, load(data_dir), RunFiles.in_folder(folder), config_name="test", progress=False
    )


def test_outputs_hold_history_weights_config_and_normalisation(data_dir, tmp_path, run):
    summary = run_in_process(data_dir, tmp_path, run)
    assert summary["status"] == "completed" and summary["epochs_completed"] == 2
    history = pd.read_csv(tmp_path / "history.csv")
    assert list(history["epoch"]) == [1, 2]
    assert {f"{s}_{t}" for s in ("train", "test") for t in TERMS} <= set(history.columns)
    assert history["train_recon"].iloc[1] < history["train_recon"].iloc[0]
    trained = load_trained(tmp_path / "model.pt")
    assert trained.run == run and trained.config == "test" and trained.status == "completed"
    assert trained.dataset["mean"] == load(data_dir).meta["mean"]
    assert trained.model(torch.zeros(3, 600)).reconstruction.shape == (3, 600)
    assert json.loads((tmp_path / "run.json").read_text())["status"] == "completed"
    assert not (tmp_path / "resume.pt").exists()


def test_same_run_twice_gives_identical_weights(data_dir, tmp_path, run):
    run_in_process(data_dir, tmp_path / "a", run)
    run_in_process(data_dir, tmp_path / "b", run)
    assert_same_weights(tmp_path / "a" / "model.pt", tmp_path / "b" / "model.pt")


def test_another_seed_gives_other_weights(data_dir, tmp_path, make_run):
    run_in_process(data_dir, tmp_path / "a", make_run())
    run_in_process(data_dir, tmp_path / "b", make_run(seed=8))
    with pytest.raises(AssertionError):
        assert_same_weights(tmp_path / "a" / "model.pt", tmp_path / "b" / "model.pt")


@pytest.mark.slow
def test_compiled_training_is_deterministic_and_learns_as_eager_does(data_dir, tmp_path, make_run):
    compiled = make_run(compile=True)
    run_in_process(data_dir, tmp_path / "a", compiled)
    run_in_process(data_dir, tmp_path / "b", compiled)
    assert_same_weights(tmp_path / "a" / "model.pt", tmp_path / "b" / "model.pt")
    run_in_process(data_dir, tmp_path / "eager", make_run())
    # its own kernels and noise draws: not the same numbers as eager, but the same learning
    losses = {n: pd.read_csv(tmp_path / n / "history.csv")["test_recon"] for n in ("a", "eager")}
    assert losses["a"].iloc[-1] < losses["a"].iloc[0]
    assert losses["a"].iloc[-1] == pytest.approx(losses["eager"].iloc[-1], rel=0.1)


TRAIN_SCRIPT = """
import json, sys
from armvae.dataset import load
from armvae.layout import RunFiles
from armvae.study import Run
from armvae.training import train
data_dir, folder, params = sys.argv[1], sys.argv[2], json.loads(sys.argv[3])
train(Run.from_params(params), load(data_dir), RunFiles.in_folder(folder), config_name="test",
      progress=False)
"""


@pytest.mark.slow
@pytest.mark.parametrize("compile", [False, True], ids=["eager", "compiled"])
def test_killed_job_resumes_and_ends_with_the_same_weights(data_dir, tmp_path, make_run, compile):
    run = make_run(epochs=6, compile=compile)
    run_in_process(data_dir, tmp_path / "uninterrupted", run)

    folder = tmp_path / "killed"
    folder.mkdir()
    cmd = [sys.executable, "-c", TRAIN_SCRIPT, str(data_dir), str(folder), json.dumps(run.params())]
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    proc = subprocess.Popen(
        cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )
    deadline = time.monotonic() + 120
    while not (folder / "resume.pt").exists():  # the first epoch checkpoint
        assert proc.poll() is None and time.monotonic() < deadline, "training ended before the kill"
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert not (folder / "model.pt").exists() and (folder / "resume.pt").exists()
    done = torch.load(folder / "resume.pt", weights_only=False)["epoch"]
    assert 1 <= done < run.epochs

    restarted = subprocess.run(cmd, env=env, capture_output=True, text=True)
    assert restarted.returncode == 0, restarted.stderr
    assert f"after epoch {done}" in restarted.stdout
    assert_same_weights(tmp_path / "uninterrupted" / "model.pt", folder / "model.pt")
    history = pd.read_csv(folder / "history.csv")
    assert list(history["epoch"]) == list(range(1, 7))
    assert not (folder / "resume.pt").exists()


def test_resume_checkpoint_of_other_parameters_is_ignored(data_dir, tmp_path, make_run):
    (tmp_path / "b").mkdir()
    other = make_run(beta=9.0)
    identity = resume_identity(other, load(data_dir))
    torch.save({"identity": identity, "epoch": 1}, tmp_path / "b" / "resume.pt")
    summary = run_in_process(data_dir, tmp_path / "b", make_run(epochs=1))
    assert summary["epochs_completed"] == 1
    run_in_process(data_dir, tmp_path / "c", make_run(epochs=1))
    assert_same_weights(tmp_path / "b" / "model.pt", tmp_path / "c" / "model.pt")


def test_divergence_stops_the_run_cleanly(data_dir, tmp_path, make_run):
    summary = run_in_process(data_dir, tmp_path, make_run(epochs=5, learning_rate=1e12))
    assert summary["status"] == "diverged" and 1 <= summary["diverged_epoch"] <= 5
    assert summary["epochs_completed"] == summary["diverged_epoch"] - 1
    assert len(pd.read_csv(tmp_path / "history.csv")) == summary["epochs_completed"]
    assert load_trained(tmp_path / "model.pt").status == "diverged"
    assert json.loads((tmp_path / "run.json").read_text())["status"] == "diverged"
