"""Faults and bad inputs a careful user tries, at the smoke scale: each is refused with a message
that names the value or file, before expensive work starts, or the workflow recovers from it.
The README's "Reliability" table lists every case and the test here that holds it."""

import subprocess
import sys

import pytest
import torch
import yaml
from helpers import ROOT, SMOKE, assert_same_weights, merged_config, planned_jobs, snakemake

from armvae import training
from armvae.config import ConfigError, raise_if, size_problems, value_problems
from armvae.dataset import DatasetSpec, generate, load
from armvae.layout import RunFiles
from armvae.study import expand_runs
from armvae.training import load_trained, train

SCHEMA = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())


@pytest.fixture
def smoke() -> dict:
    return merged_config(SMOKE)


def overlay(tmp_path, text: str) -> str:
    path = tmp_path / "overlay.yaml"
    path.write_text(text)
    return str(path)


# --- values the schema cannot judge: non-finite numbers, fractions as counts, numbers as text ---


@pytest.mark.parametrize(
    "change, key, says",
    [
        (lambda c: c["families"]["beta-VAE"].update(beta=[1, float("nan")]),
         "families.beta-VAE.beta[1]", "not a finite number"),
        (lambda c: c["training"].update(learning_rate=float("inf")),
         "training.learning_rate", "not a finite number"),
        (lambda c: c["evaluation"].update(traversal_range=float("nan")),
         "evaluation.traversal_range", "not a finite number"),
        (lambda c: c["figures"].update(selected=[[1, float("-inf")]]),
         "figures.selected[0][1]", "not a finite number"),
        (lambda c: c["training"].update(seeds=[0, 1.0]),
         "training.seeds[1]", "whole number"),
        (lambda c: c["training"].update(epochs=2.0), "training.epochs", "whole number"),
        (lambda c: c["training"].update(learning_rate="1e-3"),
         "training.learning_rate", "write it as e.g. 1.0e-3"),
    ],
    ids=["nan-beta", "inf-learning-rate", "nan-traversal-range", "inf-selected", "float-seed",
         "float-epochs", "exponent-read-as-text"],
)  # fmt: skip
def test_values_the_schema_lets_through_are_refused_by_key(smoke, change, key, says):
    change(smoke)
    problems = value_problems(smoke, SCHEMA)
    assert len(problems) == 1 and problems[0].startswith(f"{key}: ") and says in problems[0]


def test_every_shipped_scale_has_no_value_or_size_problem(smoke):
    for config in (merged_config(), smoke, merged_config(ROOT / "configs" / "paper.yaml")):
        assert value_problems(config, SCHEMA) == [] and size_problems(config) == []


@pytest.mark.parametrize(
    "dataset, training, says",
    [
        ({"train_fraction": 0.001}, {}, "leaves 0 training trajectories, fewer than one batch"),
        ({"train_fraction": 0.999}, {}, "leaves 0 test trajectories"),
        ({}, {"batch_size": 500}, "leaves 280 training trajectories, fewer than one batch"),
    ],
    ids=["empty-train-split", "empty-test-split", "batch-larger-than-split"],
)
def test_sizes_that_cannot_work_are_refused_naming_the_keys(smoke, dataset, training, says):
    smoke["dataset"].update(dataset)
    smoke["training"].update(training)
    problems = size_problems(smoke)
    assert len(problems) == 1 and says in problems[0] and "dataset.train_fraction" in problems[0]
    with pytest.raises(ConfigError, match="config 'smoke' cannot run"):
        raise_if(problems, "smoke")


@pytest.mark.slow
@pytest.mark.parametrize(
    "text, says",
    [
        ("training: {learning_rate: 1e-3}", "training.learning_rate: '1e-3' is text"),
        ("training: {seeds: [.nan]}", "training.seeds[0]: nan is not a finite number"),
        ("dataset: {train_fraction: 0.001}", "leaves 0 training trajectories"),
    ],
    ids=["value", "non-finite", "size"],
)
def test_the_snakefile_refuses_them_before_any_job(tmp_path, text, says):
    result = snakemake(tmp_path, "-n", "--configfile", str(SMOKE), overlay(tmp_path, text))
    assert result.returncode != 0 and says in result.stdout + result.stderr
    assert not (tmp_path / "results").exists()


# --- nearly equal hyper-parameters are distinct runs ---


def test_nearly_equal_values_give_distinct_runs_and_folders(smoke):
    smoke["families"] = {"beta-VAE": {"beta": [0.1, 0.10000001], "gamma": [0]}}
    runs = [r for r in expand_runs(smoke) if r.variant == "2d" and r.variational]
    assert [r.model for r in runs] == ["vae_beta0.1_gamma0", "vae_beta0.10000001_gamma0"]
    assert len({r.folder for r in runs}) == 2


# --- a scale file names exactly the families it runs ---


@pytest.mark.slow
def test_a_scale_file_can_drop_families(tmp_path):
    only_vae = overlay(
        tmp_path, "families: {VAE: {beta: [1], gamma: [0]}}\nfigures: {selected: [[1, 0]]}\n"
    )
    jobs = planned_jobs(snakemake(tmp_path, "-n", "--configfile", str(SMOKE), only_vae))
    assert jobs["train"] == 2 * 2  # the AE and the VAE, for both variants
    assert merged_config(SMOKE, only_vae)["families"] == {"VAE": {"beta": [1], "gamma": [0]}}


@pytest.mark.slow
def test_a_scale_file_without_families_keeps_them_all(tmp_path):
    jobs = planned_jobs(snakemake(tmp_path, "-n", "--configfile", str(ROOT / "configs/paper.yaml")))
    assert jobs["train"] == len(expand_runs(merged_config()))


# --- training: a checkpoint of another dataset, a second process, a full disk ---


@pytest.fixture(scope="module")
def two_datasets(tmp_path_factory):
    """Two 3d datasets that differ only in their seed (as after a change of dataset.seed)."""
    root = tmp_path_factory.mktemp("data")
    for seed in (0, 1):
        generate(root / f"seed{seed}", DatasetSpec("3d", 1000, 0.7, 100, (0.5, 0.5), seed),
                 config_name="test")  # fmt: skip
    return load(root / "seed0"), load(root / "seed1")


def interrupted_after_first_epoch(run, data, files, monkeypatch):
    """Train until the first resume checkpoint is written, then stop as if killed."""
    real = training.save_resume

    def save_then_stop(*args, **kwargs):
        real(*args, **kwargs)
        raise KeyboardInterrupt

    with monkeypatch.context() as patch:
        patch.setattr(training, "save_resume", save_then_stop)
        with pytest.raises(KeyboardInterrupt):
            train(run, data, files, config_name="test", progress=False)
    assert files.resume.is_file() and not files.model.exists()


def test_a_checkpoint_of_another_dataset_is_ignored(
    two_datasets, make_run, tmp_path, monkeypatch, capsys
):
    old, new = two_datasets
    run = make_run(epochs=2)
    files = RunFiles.in_folder(tmp_path / "run")
    interrupted_after_first_epoch(run, old, files, monkeypatch)
    train(run, new, files, config_name="test", progress=False)
    assert "ignoring resume checkpoint" in capsys.readouterr().out
    fresh = RunFiles.in_folder(tmp_path / "fresh")
    train(run, new, fresh, config_name="test", progress=False)
    assert_same_weights(files.model, fresh.model)
    assert load_trained(files.model).dataset["seed"] == 1


def test_a_checkpoint_of_the_same_run_and_dataset_is_resumed(
    two_datasets, make_run, tmp_path, monkeypatch, capsys
):
    data = two_datasets[0]
    run = make_run(epochs=2)
    files = RunFiles.in_folder(tmp_path / "run")
    interrupted_after_first_epoch(run, data, files, monkeypatch)
    train(run, data, files, config_name="test", progress=False)
    assert "resuming 3d/vae_beta1_gamma1/seed7 after epoch 1" in capsys.readouterr().out
    fresh = RunFiles.in_folder(tmp_path / "fresh")
    train(run, data, fresh, config_name="test", progress=False)
    assert_same_weights(files.model, fresh.model)


HOLD_THE_LOCK = """
import sys, time
from pathlib import Path
from armvae.training import exclusive
with exclusive(Path(sys.argv[1]), "3d/ae/seed0"):
    print("holding", flush=True)
    time.sleep(60)
"""


def test_a_second_training_process_for_the_same_run_is_refused(two_datasets, make_run, tmp_path):
    files = RunFiles.in_folder(tmp_path / "run")
    files.lock.parent.mkdir()
    holder = subprocess.Popen([sys.executable, "-c", HOLD_THE_LOCK, str(files.lock)],
                              stdout=subprocess.PIPE, text=True)  # fmt: skip
    try:
        assert holder.stdout.readline().strip() == "holding"
        with pytest.raises(RuntimeError, match=f"trained by process {holder.pid}, which holds"):
            train(make_run(epochs=1), two_datasets[0], files, config_name="test", progress=False)
        assert not files.resume.exists() and not files.model.exists()
    finally:
        holder.kill()
        holder.wait()
    # the lock went with the process that held it, killed or not
    train(make_run(epochs=1), two_datasets[0], files, config_name="test", progress=False)
    assert files.model.is_file() and not files.lock.exists()


def test_a_full_disk_while_saving_names_the_file_and_the_free_space(
    two_datasets, make_run, tmp_path, monkeypatch
):
    def disk_full(obj, path):
        raise RuntimeError("[enforce fail at inline_container.cc:672] . unexpected pos")

    monkeypatch.setattr(torch, "save", disk_full)
    files = RunFiles.in_folder(tmp_path / "run")
    with pytest.raises(
        OSError, match=r"cannot write .*\.resume\.pt\.tmp \(.* GiB free on its disk"
    ):
        train(make_run(epochs=1), two_datasets[0], files, config_name="test", progress=False)
    assert list(files.model.parent.iterdir()) == []  # nothing half-written left


def test_a_dataset_too_large_for_the_machine_is_refused_with_the_numbers(tmp_path):
    spec = DatasetSpec("3d", 10**9, 0.7, 100, (0.5, 0.5), 0)
    with pytest.raises(MemoryError, match=r"n_trajectories 1,000,000,000 needs .* GiB of disk"):
        generate(tmp_path / "data", spec, config_name="test")
    assert not (tmp_path / "data").exists()
