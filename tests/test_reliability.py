"""Faults and bad inputs a careful user tries, at the smoke scale: each is refused with a message
that names the value or file, before expensive work starts, or the workflow recovers from it.
docs/reliability.md's table lists every case and the test here that holds it."""

import copy
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import torch
import yaml
from helpers import (
    EVALUATION_SETTINGS,
    ROOT,
    SCHEMA,
    SMOKE,
    SMOKE_CONFIG,
    assert_same_weights,
    job_counts,
    merged_config,
    planned_jobs,
    run_in_process,
    snakemake,
    snakemake_command,
)

from armvae.config import (
    ConfigError,
    check_config,
    family_problems,
    raise_if,
    schema_problems,
    size_problems,
    value_problems,
)
from armvae.data import dataset
from armvae.data.dataset import Dataset, DatasetSpec, generate, load
from armvae.evaluate.metrics_table import aggregate, load_runs, runs_frame
from armvae.evaluate.scoring import evaluate
from armvae.files import write_json
from armvae.layout import VARIANTS, RunFiles, output_stem
from armvae.model.checkpoint import load_trained
from armvae.report.figures import correlations, sweeps
from armvae.report.results_page import fill
from armvae.report.table1 import write_table1
from armvae.study import expand_runs
from armvae.study_files import history_damage
from armvae.train import loop
from armvae.train import precision as train_precision
from armvae.train.loop import resume_identity, train
from armvae.workflow import process_log

SCHEMA_DATA = yaml.safe_load(SCHEMA.read_text())


@pytest.fixture
def smoke() -> dict:
    return merged_config(SMOKE)


def overlay(tmp_path, text: str) -> str:
    path = tmp_path / "overlay.yaml"
    path.write_text(text)
    return str(path)


# --- the schema: unknown keys, wrong types, sizes, duplicates ---


@pytest.mark.parametrize(
    "mutate, says",
    [
        (
            lambda c: c["dataset"].update(n_trajectories="many"),
            "dataset.n_trajectories: 'many', expected a whole number",
        ),
        (
            lambda c: c["dataset"].update(n_trajectories=0),
            "dataset.n_trajectories: 0, expected at least 10",
        ),
        (
            lambda c: c["dataset"].update(n_trajectories=-5),
            "dataset.n_trajectories: -5, expected at least 10",
        ),
        (
            lambda c: c["dataset"].update(link_lengths=[0.5, 0]),
            "dataset.link_lengths[1]: 0, expected more than 0",
        ),
        (
            lambda c: c["training"].update(batch_size=0),
            "training.batch_size: 0, expected at least 2",
        ),
        (
            lambda c: c["training"].update(epochs=2.5),
            "training.epochs: 2.5, expected a whole number",
        ),
        (
            lambda c: c["dataset"].update(train_fraction=1.0),
            "dataset.train_fraction: 1.0, expected less than 1",
        ),
        (
            lambda c: c.update(variants=["2d", "4d"]),
            "variants[1]: '4d', expected one of '2d', '3d'",
        ),
        (
            lambda c: c["families"]["beta-VAE"].update(beta=[1, "five"]),
            "families.beta-VAE.beta[1]: 'five', expected a number",
        ),
        (
            lambda c: c["families"]["Decorr VAE"].update(gamma="five"),
            "families.Decorr VAE.gamma: 'five', expected a list of numbers",
        ),
        (
            lambda c: c["families"]["Decorr VAE"].update(gamma=[-1]),
            "families.Decorr VAE.gamma[0]: -1, expected at least 0",
        ),
        (
            lambda c: c["families"]["beta-TCVAE"].update(gamma=[0]),
            "families.beta-TCVAE.gamma: not a hyper-parameter of family 'beta-TCVAE'; "
            "expected beta",
        ),
        (
            lambda c: c["families"].update({"Beta VAE": {"beta": [1]}}),
            "families.Beta VAE: not a family; expected VAE, beta-VAE, Decorr VAE, "
            "beta-Decorr VAE, beta-TCVAE, DIP-VAE-I, DIP-VAE-II",
        ),
        (
            lambda c: c["training"].update(learning_rat=0.1),
            "training.learning_rat: an unknown key; expected threads, epochs, batch_size, "
            "learning_rate, compile, precision, normalisation, reconstruction, decov_on, "
            "reconstruction_weight, seeds, extra_seeds, snapshots",
        ),
        (
            lambda c: c.update(epochs=3),
            "epochs: an unknown key; expected name, results, archives, variants, dataset, "
            "model, training, families, evaluation, sensitivity, references, figures",
        ),
        (lambda c: c["dataset"].pop("seed"), "dataset.seed: missing (every key is required)"),
        (
            lambda c: c["training"].update(compile="yes"),
            "training.compile: 'yes', expected true or false",
        ),
        (
            lambda c: c["training"].update(seeds=[0, 0]),
            "training.seeds: [0, 0], expected each value once",
        ),
        (
            lambda c: c["families"]["beta-VAE"].update(beta=[5, 5]),
            "families.beta-VAE.beta: [5, 5], expected each value once",
        ),
        (
            lambda c: c["training"]["extra_seeds"].update(models=["ae", [1]]),
            "training.extra_seeds.models[1]: [1], expected 'ae' or a list of 2 numbers",
        ),
        (lambda c: c["model"].update(latent_dim=1), "model.latent_dim: 1, expected at least 2"),
    ],
    ids=[
        "wrong-type",
        "zero-size",
        "negative-size",
        "zero-length",
        "zero-batch",
        "float-epochs",
        "fraction-1",
        "unknown-variant",
        "non-numeric-beta",
        "gamma-not-a-list",
        "negative-gamma",
        "unknown-hyper-parameter",
        "unknown-family",
        "unknown-key",
        "unknown-top-key",
        "missing-key",
        "non-boolean-compile",
        "duplicate-seed",
        "duplicate-beta",
        "not-ae-nor-a-pair",
        "one-latent",
    ],
)
def test_bad_values_fail_naming_the_key(config, mutate, says):
    """One line naming the key path, the value and what is expected, where jsonschema's own
    message (Snakemake's validate) prints the schema and the config around the key; the check
    refuses it in one line too (a fraction of epochs, before the schema, as not whole)."""
    mutate(config)
    assert schema_problems(config, SCHEMA_DATA) == [says]
    with pytest.raises(ConfigError) as error:
        check_config(config)
    key = says.split(": ")[0]
    assert re.fullmatch(f"config 'default' cannot run: {re.escape(key)}: [^\n]+", str(error.value))


def checkout_copy(tmp_path: Path) -> Path:
    """The workflow's own files (Snakefile, config.yaml, src/, workflow/) copied into a folder,
    so that a test may change its config.yaml."""
    copy = tmp_path / "checkout"
    copy.mkdir()
    for name in ("Snakefile", "config.yaml"):
        shutil.copy2(ROOT / name, copy / name)
    for name in ("src", "workflow"):
        ignore = shutil.ignore_patterns("__pycache__", "*.egg-info")
        shutil.copytree(ROOT / name, copy / name, ignore=ignore)
    return copy


def snakemake_of(checkout: Path, workdir: Path, *args: str) -> subprocess.CompletedProcess:
    """``snakemake`` (helpers.snakemake) with the Snakefile of another checkout."""
    cmd, env = snakemake_command(workdir, *args)
    cmd[cmd.index("--snakefile") + 1] = str(checkout / "Snakefile")
    return subprocess.run(cmd, capture_output=True, text=True, env=env)


def refused_before_any_job(result: subprocess.CompletedProcess, workdir: Path) -> str:
    """The one line of a refusal from the Snakefile's config check (nothing planned or run)."""
    log = result.stdout + result.stderr
    assert result.returncode != 0 and not (workdir / "results").exists()
    assert "Building DAG of jobs" not in log
    error = re.search(r"^ConfigError in file .*Snakefile.*:\n(.*)\n", log, re.M)
    assert error, log
    return error[1]


@pytest.mark.slow
@pytest.mark.parametrize(
    "text, says",
    [
        ("dataset: {n_trajectories: -1}", "dataset.n_trajectories: -1, expected at least 10"),
        (
            "families: {beta-VAE: {beta: [1, 5, five], gamma: [0]}}",
            "families.beta-VAE.beta[2]: 'five', expected a number",
        ),
        (
            "families: {beta-TCVAE: {beta: [1], gamma: [0]}}",
            "families.beta-TCVAE.gamma: not a hyper-parameter of family 'beta-TCVAE'; "
            "expected beta",
        ),
    ],
    ids=["size", "family-value", "family-hyper-parameter"],
)
def test_snakefile_rejects_bad_config_before_any_job(tmp_path, text, says):
    """In one line, where Snakemake's validate printed the schema and the config around it."""
    result = snakemake(tmp_path, "-n", "--configfile", overlay(tmp_path, text))
    assert refused_before_any_job(result, tmp_path) == f"config 'default' cannot run: {says}"
    assert len((result.stdout + result.stderr).splitlines()) < 10


@pytest.mark.slow
@pytest.mark.parametrize(
    "text, says",
    [
        (
            "training: {epochs: 1}\ntraining: {batch_size: 32}\n",
            "key 'training' is given twice in one mapping, at lines 1 and 2",
        ),
        (
            "training:\n  epochs: 1\n  batch_size: 32\n  epochs: 3\n",
            "key 'epochs' is given twice in one mapping, at lines 2 and 4",
        ),
    ],
    ids=["top-level", "nested"],
)
def test_the_snakefile_refuses_a_key_an_overlay_gives_twice(tmp_path, text, says):
    path = overlay(tmp_path, text)
    result = snakemake(tmp_path, "-n", "--configfile", str(SMOKE), path)
    assert refused_before_any_job(result, tmp_path) == (
        f"{path}: {says}; YAML would keep the last silently"
    )


@pytest.mark.slow
def test_a_number_nested_in_config_settings_is_a_number(tmp_path):
    """Snakemake reads ``--config 'training={epochs: 3}'`` as the text '3', which the schema
    refused as not a number; the Snakefile reads it as an overlay would (and a value that is not
    a number still is refused, by key)."""
    settings = ("--configfile", str(SMOKE), "--config", "training={epochs: 3, batch_size: 32}")
    assert planned_jobs(snakemake(tmp_path, "-n", *settings))["train"] > 0
    result = snakemake(tmp_path, "-n", *settings[:-1], "training={learning_rate: 1e-3}")
    assert refused_before_any_job(result, tmp_path).startswith(
        "config 'smoke' cannot run: training.learning_rate: '1e-3' is text, not a number"
    )


@pytest.mark.slow
def test_the_snakefile_refuses_a_key_config_yaml_gives_twice(tmp_path):
    checkout = checkout_copy(tmp_path)
    lines = (checkout / "config.yaml").read_text().splitlines(keepends=True)
    first = lines.index("  epochs: 8\n") + 1
    lines.insert(first, "  epochs: 9\n")
    (checkout / "config.yaml").write_text("".join(lines))
    result = snakemake_of(checkout, tmp_path / "work", "-n")
    assert refused_before_any_job(result, tmp_path / "work") == (
        f"{checkout / 'config.yaml'}: key 'epochs' is given twice in one mapping, at lines "
        f"{first} and {first + 1}; YAML would keep the last silently"
    )


@pytest.mark.slow
@pytest.mark.parametrize(
    "text",
    [
        "families: {Decorr VAE: {beta: [1], gamma: five}}\n",
        "variants: [4d]\n",
        "training:\n  epochs: 1\n  epochs: 2\n",
        "training: {learning_rate: 1e-3}\n",
    ],
    ids=["gamma-five", "unknown-variant", "duplicate-key", "value"],
)
def test_status_refuses_a_config_in_the_words_of_the_snakefile(tmp_path, text):
    """``python -m armvae status`` checks as the workflow does: the same line, exit status 2,
    no traceback."""
    path = overlay(tmp_path, text)
    said = refused_before_any_job(snakemake(tmp_path, "-n", "--configfile", path), tmp_path)
    status = subprocess.run(
        [sys.executable, "-m", "armvae", "status", "--configfile", path],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert (status.returncode, status.stdout, status.stderr) == (2, "", f"error: {said}\n")


@pytest.mark.slow
def test_an_overlay_that_is_not_a_mapping_is_refused_before_any_job(tmp_path):
    """Snakemake reads the --configfile overlays before the Snakefile and refuses this one itself,
    without its name; ``python -m armvae status`` names it (tests/test_status.py)."""
    result = snakemake(tmp_path, "-n", "--configfile", overlay(tmp_path, "- 2d\n- 3d\n"))
    assert result.returncode != 0 and not (tmp_path / "results").exists()
    assert "Config file must be given as JSON or YAML with keys at top level" in (
        result.stdout + result.stderr
    )


# --- what the schema cannot judge: NaN, infinity, counts as fractions, numbers as text, sizes ---


@pytest.mark.parametrize(
    "change, key, says",
    [
        (
            lambda c: c["families"]["beta-VAE"].update(beta=[1, float("nan")]),
            "families.beta-VAE.beta[1]",
            "not a finite number",
        ),
        (
            lambda c: c["training"].update(learning_rate=float("inf")),
            "training.learning_rate",
            "not a finite number",
        ),
        (
            lambda c: c["evaluation"].update(traversal_range=float("nan")),
            "evaluation.traversal_range",
            "not a finite number",
        ),
        (
            lambda c: c["figures"].update(selected=[[1, float("-inf")]]),
            "figures.selected[0][1]",
            "not a finite number",
        ),
        (lambda c: c["training"].update(seeds=[0, 1.0]), "training.seeds[1]", "whole number"),
        (lambda c: c["training"].update(epochs=2.0), "training.epochs", "whole number"),
        (
            lambda c: c["training"].update(learning_rate="1e-3"),
            "training.learning_rate",
            "write it as e.g. 1.0e-3",
        ),
    ],
    ids=[
        "nan-beta",
        "inf-learning-rate",
        "nan-traversal-range",
        "inf-selected",
        "float-seed",
        "float-epochs",
        "exponent-read-as-text",
    ],
)
def test_values_the_schema_lets_through_are_refused_by_key(smoke, change, key, says):
    change(smoke)
    problems = value_problems(smoke, SCHEMA_DATA)
    assert len(problems) == 1 and problems[0].startswith(f"{key}: ") and says in problems[0]


def test_every_shipped_scale_has_no_value_or_size_problem(smoke):
    for config in (merged_config(), smoke, merged_config(ROOT / "configs" / "paper.yaml")):
        assert value_problems(config, SCHEMA_DATA) == [] and size_problems(config) == []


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


def test_snapshots_at_or_after_the_last_epoch_are_refused(smoke):
    smoke["training"]["snapshots"]["epochs"] = [1, 2, 5]
    assert size_problems(smoke) == [
        "training.snapshots.epochs [2, 5] must lie before the last epoch (training.epochs 2), "
        "which every run is scored at anyway"
    ]


def test_families_whose_figure_files_would_share_a_name_are_refused(smoke):
    assert family_problems(smoke) == []
    grid = {"beta": [1], "gamma": [0]}
    smoke["families"] |= {"decorr vae": grid, "β": grid}
    assert family_problems(smoke) == [
        "families 'Decorr VAE' and 'decorr vae' would share the file name 'decorr-vae': rename "
        "one (files are named by the letters and digits of a family's name)",
        "family 'β' has no letter a-z or digit for its file name: rename it",
    ]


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


# --- the grid: nearly equal values, a scale file's families, targets outside the grid ---


def test_nearly_equal_values_give_distinct_runs_and_folders(smoke):
    smoke["families"] = {"beta-VAE": {"beta": [0.1, 0.10000001], "gamma": [0]}}
    runs = [r for r in expand_runs(smoke) if r.variant == "2d" and r.variational]
    assert [r.model for r in runs] == ["vae_beta0.1_gamma0", "vae_beta0.10000001_gamma0"]
    assert len({r.folder for r in runs}) == 2


@pytest.mark.slow
def test_a_scale_file_can_drop_families(tmp_path):
    only_vae = overlay(
        tmp_path, "families: {VAE: {beta: [1], gamma: [0]}}\nfigures: {selected: [[1, 0]]}\n"
    )
    jobs = planned_jobs(snakemake(tmp_path, "-n", "--configfile", str(SMOKE), only_vae))
    # the AE (with the smoke scale's extra seed) and the VAE, for both variants
    assert jobs["train"] == len(expand_runs(merged_config(SMOKE, only_vae))) == 2 * 3
    assert merged_config(SMOKE, only_vae)["families"] == {"VAE": {"beta": [1], "gamma": [0]}}


@pytest.mark.slow
def test_a_scale_file_without_families_keeps_them_all(tmp_path):
    jobs = planned_jobs(snakemake(tmp_path, "-n", "--configfile", str(ROOT / "configs/paper.yaml")))
    assert jobs["train"] == len(expand_runs(merged_config()))


def test_a_run_outside_the_grid_is_refused_by_name(tmp_path):
    result = snakemake(tmp_path, "-n", "results/runs/3d/vae_beta7_gamma0/seed0/model.pt")
    assert result.returncode != 0
    assert (
        "vae_beta7_gamma0/seed0 is not a run of config 'default'" in result.stdout + result.stderr
    )


def test_extra_seeds_for_a_model_outside_the_grid_are_refused_by_name(tmp_path):
    extra = overlay(tmp_path, "training: {extra_seeds: {seeds: [1], models: [ae, [7, 7]]}}")
    result = snakemake(tmp_path, "-n", "--configfile", extra)
    assert result.returncode != 0
    assert (
        "training.extra_seeds.models names models that are not in the grid: vae_beta7_gamma7"
        in (result.stdout + result.stderr)
    )


def test_a_selected_model_outside_the_grid_is_refused_by_name(tmp_path):
    extra = tmp_path / "extra.yaml"
    extra.write_text("figures: {selected: [[1, 0], [7, 7]]}\n")
    result = snakemake(tmp_path, "-n", "--configfile", str(extra))
    assert result.returncode != 0
    assert (
        "figures.selected names models that are not in the grid: vae_beta7_gamma7"
        in result.stdout + result.stderr
    )


# --- datasets: too large, files missing, truncated, damaged or from another run, interrupted ---


@pytest.fixture(scope="module")
def two_datasets(tmp_path_factory):
    """Two 3d datasets that differ only in their seed (as after a change of dataset.seed)."""
    root = tmp_path_factory.mktemp("data")
    for seed in (0, 1):
        generate(
            root / f"seed{seed}",
            DatasetSpec("3d", 1000, 0.7, 100, (0.5, 0.5), seed),
            config_name="test",
        )
    return load(root / "seed0"), load(root / "seed1")


def test_a_dataset_too_large_for_the_machine_is_refused_with_the_numbers(tmp_path):
    spec = DatasetSpec("3d", 10**9, 0.7, 100, (0.5, 0.5), 0)
    with pytest.raises(MemoryError, match=r"n_trajectories 1,000,000,000 needs .* GiB of disk"):
        generate(tmp_path / "data", spec, config_name="test")
    assert not (tmp_path / "data").exists()


def copy_of(data: Dataset, tmp_path: Path) -> None:
    """A copy of a generated dataset in ``tmp_path / "data"``, to damage."""
    shutil.copytree(data.directory, tmp_path / "data")


def test_missing_file_is_named(two_datasets, tmp_path):
    copy_of(two_datasets[0], tmp_path)
    (tmp_path / "data" / "test_factors.npy").unlink()
    with pytest.raises(FileNotFoundError, match="test_factors.npy"):
        load(tmp_path / "data")


def test_truncated_file_is_named(two_datasets, tmp_path):
    copy_of(two_datasets[0], tmp_path)
    path = tmp_path / "data" / "train.npy"
    path.write_bytes(path.read_bytes()[:5000])
    with pytest.raises(ValueError, match="train.npy"):
        load(tmp_path / "data")


def test_corrupt_metadata_is_named(two_datasets, tmp_path):
    copy_of(two_datasets[0], tmp_path)
    (tmp_path / "data" / "meta.json").write_text("{not json")
    with pytest.raises(ValueError, match="meta.json"):
        load(tmp_path / "data")


def test_metadata_from_another_run_is_caught(two_datasets, tmp_path):
    copy_of(two_datasets[0], tmp_path)
    meta_path = tmp_path / "data" / "meta.json"
    meta = json.loads(meta_path.read_text())
    meta["n_train"] = 10
    meta_path.write_text(json.dumps(meta))
    with pytest.raises(ValueError, match="train.npy .* expects"):
        load(tmp_path / "data")


def test_interrupted_generation_leaves_nothing_behind(two_datasets, tmp_path, monkeypatch):
    calls = []

    def failing(factors, spec):
        calls.append(1)
        if len(calls) > 2:
            raise KeyboardInterrupt
        return real(factors, spec)

    real = dataset.trajectory_channels
    monkeypatch.setattr(dataset, "trajectory_channels", failing)
    with pytest.raises(KeyboardInterrupt):
        generate(tmp_path / "data", two_datasets[0].spec, config_name="test", chunk_size=100)
    assert list((tmp_path / "data").iterdir()) == []


def test_a_dataset_regenerated_in_place_and_interrupted_does_not_look_finished(
    two_datasets, tmp_path, monkeypatch
):
    """Killed between the renames at the end (new arrays in place, meta.json not yet): the
    folder must not pass for the old dataset with the new arrays."""
    folder = tmp_path / "data"
    generate(folder, two_datasets[0].spec, config_name="test")
    real = os.replace

    def killed_before_meta(src, dst):
        if Path(dst).name == "meta.json":
            raise KeyboardInterrupt
        real(src, dst)

    monkeypatch.setattr(os, "replace", killed_before_meta)
    with pytest.raises(KeyboardInterrupt):
        generate(folder, two_datasets[1].spec, config_name="test")
    monkeypatch.undo()
    with pytest.raises(FileNotFoundError, match="meta.json"):
        load(folder)
    assert not list(folder.glob(".*.tmp"))


# --- training: killed, a stale checkpoint, another dataset, a second process, a full disk, NaN ---


TRAIN_SCRIPT = """
import json, sys
from armvae.data.dataset import load
from armvae.layout import RunFiles
from armvae.study import Run
from armvae.train.loop import train
data_dir, folder, params = sys.argv[1], sys.argv[2], json.loads(sys.argv[3])
train(Run.from_params(params), load(data_dir), RunFiles.in_folder(folder), config_name="test",
      progress=False)
"""


@pytest.mark.slow
@pytest.mark.parametrize(
    "compile, precision",
    [(False, "fp32"), (True, "fp32"), (False, "bf16")],
    ids=["eager", "compiled", "eager-bf16"],
)
def test_killed_job_resumes_and_ends_with_the_same_weights(
    data_dir, tmp_path, make_run, compile, precision
):
    run = make_run(epochs=6, compile=compile, precision=precision, snapshots=(1, 4))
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
    # history.csv grows while the run trains, never ahead of the checkpoint that holds its rows:
    # the kill may land between the checkpoint and the history write that follows it
    watched = (
        pd.read_csv(folder / "history.csv")
        if (folder / "history.csv").exists()
        else pd.DataFrame({"epoch": []})
    )
    assert list(watched["epoch"]) == list(range(1, len(watched) + 1))
    assert done - 1 <= len(watched) <= done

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
    identity = resume_identity(other, load(data_dir), torch.device("cpu"), "fp32")
    torch.save({"identity": identity, "epoch": 1}, tmp_path / "b" / "resume.pt")
    summary = run_in_process(data_dir, tmp_path / "b", make_run(epochs=1))
    assert summary["epochs_completed"] == 1
    run_in_process(data_dir, tmp_path / "c", make_run(epochs=1))
    assert_same_weights(tmp_path / "b" / "model.pt", tmp_path / "c" / "model.pt")


def interrupted_after_first_epoch(run, data, files, monkeypatch):
    """Train until the first resume checkpoint is written, then stop as if killed."""
    real = loop.save_resume

    def save_then_stop(*args, **kwargs):
        real(*args, **kwargs)
        raise KeyboardInterrupt

    with monkeypatch.context() as patch:
        patch.setattr(loop, "save_resume", save_then_stop)
        with pytest.raises(KeyboardInterrupt):
            train(run, data, files, config_name="test", progress=False)
    assert files.resume.is_file() and not files.model.exists()


@pytest.mark.parametrize(
    "then_on, says",
    [(1, "ignoring resume checkpoint"), (0, "resuming 3d/vae_beta1_gamma1/seed7 after epoch 1")],
    ids=["another-dataset-ignored", "same-dataset-resumed"],
)
def test_a_checkpoint_is_resumed_only_on_its_own_dataset(
    two_datasets, make_run, tmp_path, monkeypatch, capsys, then_on, says
):
    """Interrupted on the seed-0 dataset, trained again on the seed-0 or the seed-1 one (as after
    a change of dataset.seed): the same weights as a fresh run on that dataset either way."""
    run, data = make_run(epochs=2), two_datasets[then_on]
    files = RunFiles.in_folder(tmp_path / "run")
    interrupted_after_first_epoch(run, two_datasets[0], files, monkeypatch)
    train(run, data, files, config_name="test", progress=False)
    assert says in capsys.readouterr().out
    fresh = RunFiles.in_folder(tmp_path / "fresh")
    train(run, data, fresh, config_name="test", progress=False)
    assert_same_weights(files.model, fresh.model)
    assert load_trained(files.model).dataset["seed"] == then_on


def test_a_checkpoint_is_resumed_only_in_the_precision_it_trained_in(
    two_datasets, make_run, tmp_path, monkeypatch, capsys
):
    """``precision: auto`` interrupted where it resolved to fp32, trained again where bf16 is fast
    (a SLURM job re-run on another node): it starts again in bf16, the same weights as a fresh
    bf16 run, rather than mix the two."""
    run, data = make_run(epochs=2, precision="auto"), two_datasets[0]
    files = RunFiles.in_folder(tmp_path / "run")
    monkeypatch.setattr(train_precision, "fast_bf16", lambda device: False)
    interrupted_after_first_epoch(run, data, files, monkeypatch)
    monkeypatch.setattr(train_precision, "fast_bf16", lambda device: True)
    summary = train(run, data, files, config_name="test", progress=False)
    out = capsys.readouterr().out
    assert "another precision (fp32 on cpu, not bf16 on cpu)" in out and "resuming" not in out
    assert summary["precision"] == "bf16" and load_trained(files.model).precision == "bf16"
    fresh = RunFiles.in_folder(tmp_path / "fresh")
    train(run, data, fresh, config_name="test", progress=False)
    assert_same_weights(files.model, fresh.model)


HOLD_THE_LOCK = """
import sys, time
from pathlib import Path
from armvae.model.checkpoint import exclusive
with exclusive(Path(sys.argv[1]), "3d/ae/seed0"):
    print("holding", flush=True)
    time.sleep(60)
"""


def test_a_second_training_process_for_the_same_run_is_refused(two_datasets, make_run, tmp_path):
    files = RunFiles.in_folder(tmp_path / "run")
    files.lock.parent.mkdir()
    holder = subprocess.Popen(
        [sys.executable, "-c", HOLD_THE_LOCK, str(files.lock)], stdout=subprocess.PIPE, text=True
    )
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


def test_divergence_stops_the_run_cleanly(data_dir, tmp_path, make_run):
    summary = run_in_process(data_dir, tmp_path, make_run(epochs=5, learning_rate=1e12))
    assert summary["status"] == "diverged" and 1 <= summary["diverged_epoch"] <= 5
    assert summary["epochs_completed"] == summary["diverged_epoch"] - 1
    assert len(pd.read_csv(tmp_path / "history.csv")) == summary["epochs_completed"]
    assert load_trained(tmp_path / "model.pt").status == "diverged"
    assert json.loads((tmp_path / "run.json").read_text())["status"] == "diverged"


# --- evaluation and results: damaged or diverged runs, a small grid, a failing figure ---


def test_diverged_run_gets_a_file_that_says_so(trained_2d):
    data, paths = trained_2d
    (result,) = evaluate(paths["diverged"], data, EVALUATION_SETTINGS, ["VAE"])
    assert result["status"] == "diverged" and result["diverged_epoch"] >= 1
    assert result["final"] and "mean_corr" not in result


@pytest.mark.parametrize(
    "size, says",
    [
        (300, None),  # the test split's own size: nothing capped
        (500, "capped at 300 test trajectories"),
        (800, "capped at 300 test trajectories and 700 training trajectories"),
    ],
    ids=["split-size", "test-split", "both-splits"],
)
def test_a_capped_metric_samples_is_said_once_in_the_job_log(trained_2d, capsys, size, says):
    """Once for the run, whose snapshot and final model share the subsamples; the job's script
    sends its stderr to its log (armvae.workflow.logged)."""
    data, paths = trained_2d
    rows = evaluate(paths["vae"], data, {**EVALUATION_SETTINGS, "metric_samples": size}, ["VAE"])
    assert len(rows) == 2
    warnings = [line for line in capsys.readouterr().err.splitlines() if "metric_samples" in line]
    expected = f"warning: evaluation.metric_samples {size} is more than the split holds: {says}"
    assert warnings == ([expected] if says else [])


def test_corrupt_checkpoint_is_named(trained_2d, tmp_path):
    data, paths = trained_2d
    broken = tmp_path / "model.pt"
    broken.write_bytes(paths["vae"].read_bytes()[:1000])
    with pytest.raises(ValueError, match="model.pt is not a readable model checkpoint"):
        evaluate(broken, data, EVALUATION_SETTINGS, ["VAE"])


def test_a_damaged_metrics_file_is_named_when_gathering(tmp_path):
    good, bad = tmp_path / "good.json", tmp_path / "bad.json"
    good.write_text(json.dumps([metrics_row("ae")]))
    bad.write_text('{"config": "planted", "vari')
    with pytest.raises(ValueError, match=f"{bad} is not valid JSON"):
        aggregate([good, bad])
    (tmp_path / "metrics.json").write_text("[{")
    with pytest.raises(ValueError, match="metrics.json is not valid JSON"):
        load_runs(tmp_path / "metrics.json")


def test_a_value_json_cannot_hold_is_refused_naming_the_file(tmp_path):
    target = tmp_path / "metrics.json"
    with pytest.raises(ValueError, match=f"{target}: Out of range float values"):
        write_json([{"mean_corr": float("nan")}], target)
    assert list(tmp_path.iterdir()) == []  # nothing written, not even the temporary file


def test_a_damaged_model_names_the_command_with_its_scale(tmp_path):
    broken = tmp_path / "model.pt"
    broken.write_bytes(b"not a checkpoint")
    with pytest.raises(ValueError, match=r"--forcerun .*model\.pt`, with the --configfile"):
        load_trained(broken)


FAMILIES = {
    "ae": ["AE"],
    "vae_beta1_gamma0": ["VAE", "beta-VAE", "Decorr VAE"],
    "vae_beta5_gamma0": ["beta-VAE"],
    "vae_beta5_gamma1": ["beta-Decorr VAE"],
}


def test_a_results_page_block_naming_a_missing_archive_calls_it_missing(tmp_path):
    (tmp_path / "not-an-archive").mkdir()  # a folder without study.json is named as such
    with pytest.raises(FileNotFoundError) as error:
        fill("<!-- archive: budget -->\n<!-- end -->\n", tmp_path)
    assert str(error.value) == (
        f"docs/results.md names the archive budget, which is missing ({tmp_path / 'budget'})"
    )
    with pytest.raises(FileNotFoundError, match="not-an-archive is not a study archive"):
        fill("<!-- archive: not-an-archive -->\n<!-- end -->\n", tmp_path)


def test_the_study_breakdown_names_a_snakemake_log_in_which_no_job_ran(tmp_path):
    """A dry run's log, or one of a run with nothing to do, has no job's timestamp to time."""
    timed = tmp_path / "results" / "benchmarks" / "dataset"
    timed.mkdir(parents=True)
    (timed / "2d.tsv").write_text("s\th:m:s\n0.5\t0:00:00\n")
    log = tmp_path / "dry.snakemake.log"
    log.write_text("Building DAG of jobs...\nJob stats:\njob      count\n---  -----\nall 1\n")
    script = ROOT / "benchmarks" / "study_breakdown.py"
    command = [sys.executable, script, tmp_path / "results", "--log", log]
    result = subprocess.run(command, capture_output=True, text=True)
    assert result.returncode == 1 and "Traceback" not in result.stderr
    assert result.stderr == (
        f"{log}: no job ran in this Snakemake log (a dry run's?): give --log the log of the run "
        "that made the study\n"
    )


def test_the_study_breakdown_leaves_out_the_files_of_runs_no_longer_in_the_study(tmp_path):
    """A configuration taken out of the grid leaves its benchmark files behind: they are not
    counted as the study's (its field share included), and the breakdown says so."""
    results = tmp_path / "results"
    benchmarks = results / "benchmarks"
    jobs = {"train/2d/vae_beta1_gamma0/seed0": 10, "train/2d/tcvae_beta5/seed0": 4,
            "train/2d/tcvae_beta1/seed0": 100, "references/2d/pca": 1}  # fmt: skip
    for job, seconds in jobs.items():
        (benchmarks / job).parent.mkdir(parents=True, exist_ok=True)
        (benchmarks / f"{job}.tsv").write_text(f"s\th:m:s\n{seconds}\t0:00:00\n")
    rows = "variant,model,seed,setting\n" + "".join(
        f"2d,{model},0,baseline\n" for model in ("vae_beta1_gamma0", "tcvae_beta5", "pca")
    )
    (results / "metrics.csv").write_text(rows)
    script = ROOT / "benchmarks" / "study_breakdown.py"
    said = subprocess.run([sys.executable, script, results], capture_output=True, text=True)
    assert said.returncode == 0, said.stderr
    lines = said.stdout.splitlines()
    assert lines[0] == (
        f"left out 1 benchmark files of runs that are not in {results}/metrics.csv (a grid that "
        "held them before)"
    )
    assert f"{results}: 3 jobs, 15 job-seconds" in lines
    assert "the field's families: 1 jobs, adding 36.4% to the others' job-seconds" in lines


def metrics_row(model: str, completed: bool = True) -> dict:
    """The final row of one run's metrics.json as evaluation writes it (planted values)."""
    beta, gamma = (None, None) if model == "ae" else map(float, model[8:].split("_gamma"))
    row = {
        "config": "planted",
        "variant": "3d",
        "model": model,
        "beta": beta,
        "gamma": gamma,
        "seed": 0,
        "families": FAMILIES[model],
        "setting": "baseline",
        "status": "completed" if completed else "diverged",
        "epochs_completed": 1 if completed else 0,
        "diverged_epoch": None if completed else 1,
        "epoch": 1 if completed else 0,
        "final": True,
    }
    if completed:
        row.update(
            {
                "recon_mae": 0.2 + (beta or 0) / 10,
                "kl_latent": None if beta is None else 9.0,
                "decorrelation": 0.1,
                "mean_corr": 0.3,
                "probe_corr": 0.4,
                "mean_corr_active": 0.3,
                "active_units": 15,
                "corr_matrix": [[0.3] * 15] * 15,
                "active_latents": list(range(15)),
                "traversal_scores": [0.1] * 15,
            }
        )
    return row


PLANTED = {  # the runs, and the rows of Table 1 that can only say "no completed run"
    "every-run-diverged": ([metrics_row(m, completed=False) for m in FAMILIES], 11),
    "no-family-with-two-configurations": (
        [metrics_row(m) for m in ("ae", "vae_beta1_gamma0")]
        + [metrics_row(m, completed=False) for m in ("vae_beta5_gamma0", "vae_beta5_gamma1")],
        3,  # beta-Decorr VAE under each criterion; (1, 0) stands for beta-VAE and Decorr VAE
    ),
}


@pytest.mark.parametrize("case", PLANTED)
def test_table1_is_written_whatever_completed(tmp_path, case):
    rows, empty = PLANTED[case]
    table = write_table1(runs_frame(rows), "3d", tmp_path / "table1_3d")
    assert list(table["model"][:2]) == ["AE", "VAE"] and len(table) == 2 + 3 * 3
    assert (table["note"] == "no completed run").sum() == empty
    for ext in ("csv", "md", "tex", "html"):  # every format says so, not only the numbers' file
        assert (tmp_path / f"table1_3d.{ext}").read_text().count("no completed run") == empty, ext
    assert "–" in (tmp_path / "table1_3d.md").read_text()
    assert "\\bottomrule" in (tmp_path / "table1_3d.tex").read_text()


@pytest.mark.slow
@pytest.mark.parametrize("case", PLANTED)
def test_the_results_notebook_says_what_it_cannot_draw(tmp_path, case):
    (tmp_path / "metrics.json").write_text(json.dumps(PLANTED[case][0]))
    parameters = {
        "metrics_json": str(tmp_path / "metrics.json"),
        "variant": "3d",
        "figures_dir": str(tmp_path),
        "sweeps": ["beta-VAE", "beta-Decorr VAE"],  # as the workflow names them
    }
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "papermill",
            str(ROOT / "notebooks" / "results.ipynb"),
            str(tmp_path / "out.ipynb"),
            "-k",
            "python3",
            "--no-progress-bar",
            "-y",
            json.dumps(parameters),
        ],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    stems = [output_stem(tmp_path, correlations.FILE, variant="3d")]
    stems += [
        output_stem(tmp_path, sweeps.FILE, variant="3d", family=f)
        for f in ("beta-vae", "beta-decorr-vae")
    ]
    for stem in stems:  # each a figure that says why it is empty
        assert Path(f"{stem}.png").stat().st_size > 1000 and Path(f"{stem}.pdf").is_file()


@pytest.mark.slow
def test_table1_is_a_job_of_its_own_that_no_figure_can_fail(tmp_path):
    target = "results/smoke/tables/table1_2d.md"  # before --configfile, which takes what follows
    jobs = planned_jobs(snakemake(tmp_path, "-n", target, "--configfile", str(SMOKE)))
    assert jobs["results_table"] == 1 and "results_notebook" not in jobs


# --- the workflow: Snakemake stopped, its lock, a read-only folder, incremental reruns ---

# One run long enough to stop Snakemake while it trains (an epoch of 6,000 trajectories is a
# few tenths of a second on the fastest of these CPUs), short enough to finish the rerun soon
LONGER_EPOCHS = 12
LONGER = f"dataset: {{n_trajectories: 6000}}\ntraining: {{epochs: {LONGER_EPOCHS}}}\n"


@pytest.mark.slow
@pytest.mark.parametrize("stop", [signal.SIGINT, signal.SIGKILL], ids=["ctrl-c", "killed"])
def test_after_snakemake_is_stopped_the_same_command_resumes_the_training(tmp_path, stop):
    """Ctrl-C, or a lost terminal (SIGKILL), while a training job runs: the job stops with nothing
    half-written; the same command (which after a kill removes the lock Snakemake left, and
    reruns what it never saw end: profiles/default) continues that run from its resume
    checkpoint."""
    longer = overlay(tmp_path, LONGER)
    folder = tmp_path / "results/smoke/runs/3d/vae_beta1_gamma0/seed0"
    args = [
        str(folder.relative_to(tmp_path) / "model.pt"),
        "--cores",
        "1",
        "--configfile",
        str(SMOKE),
        longer,
    ]
    cmd, env = snakemake_command(tmp_path, *args)
    # its own process group, with Ctrl-C's default effect even where this test runs with SIGINT
    # ignored (a background job inherits that, and a process that starts so ignores Ctrl-C)
    first = subprocess.Popen(
        cmd,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.monotonic() + 300
    while not (folder / "resume.pt").exists():
        assert first.poll() is None and time.monotonic() < deadline, "no checkpoint was written"
        time.sleep(0.2)
    os.killpg(first.pid, stop)  # Snakemake and the job it started, as a terminal does
    assert first.wait(timeout=120) != 0
    assert not (folder / "model.pt").exists() and (folder / "resume.pt").exists()
    assert not list(folder.glob(".*.tmp"))

    rerun = snakemake(tmp_path, *args)
    assert rerun.returncode == 0, rerun.stderr
    # Snakemake had no time to release its lock on the directory
    unlocked = "unlocked the working folder: the Snakemake that had locked it is gone"
    assert (unlocked in rerun.stdout.splitlines()) == (stop == signal.SIGKILL)
    log = (tmp_path / "results/smoke/logs/train/3d/vae_beta1_gamma0/seed0.log").read_text()
    assert re.search(r"resuming 3d/vae_beta1_gamma0/seed0 after epoch \d+", log)
    history = pd.read_csv(folder / "history.csv")
    assert list(history["epoch"]) == list(range(1, LONGER_EPOCHS + 1))
    assert not (folder / "resume.pt").exists() and not (folder / "train.lock").exists()


def test_a_second_snakemake_on_the_same_folder_is_refused_naming_the_unlock(tmp_path):
    longer = overlay(tmp_path, LONGER)
    cmd, env = snakemake_command(tmp_path, "--cores", "1", "--configfile", str(SMOKE), longer)
    first = subprocess.Popen(
        cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    try:
        deadline = time.monotonic() + 120
        while not list((tmp_path / ".snakemake" / "locks").glob("*")):
            assert first.poll() is None and time.monotonic() < deadline, "no lock was taken"
            time.sleep(0.1)
        os.killpg(first.pid, signal.SIGSTOP)  # holds its lock for as long as the test needs
        second = snakemake(tmp_path, "--cores", "1", "--configfile", str(SMOKE), longer)
    finally:
        os.killpg(first.pid, signal.SIGKILL)
        first.wait()
    assert second.returncode != 0
    said = second.stdout + second.stderr
    assert "LockException" in said and str(tmp_path) in said and "--unlock" in said


def unprivileged() -> list[str]:
    """A command prefix under which root, too, obeys file permissions, as any other user does."""
    if os.geteuid() != 0:
        return []
    capabilities = "-dac_override,-dac_read_search,-fowner"
    return ["setpriv", "--bounding-set", capabilities, "--inh-caps", capabilities]


def test_a_read_only_results_folder_is_named_and_left_as_it_was(tmp_path):
    results_dir = tmp_path / "results" / "smoke"
    results_dir.mkdir(parents=True)
    results_dir.chmod(0o555)
    cmd, env = snakemake_command(tmp_path, "--cores", "1", "--configfile", str(SMOKE))
    result = subprocess.run(unprivileged() + cmd, env=env, capture_output=True, text=True)
    assert result.returncode != 0
    said = result.stdout + result.stderr
    assert "Failed to create output directory results/smoke/" in said
    assert "Permission denied: 'results/smoke/" in said
    assert list(results_dir.iterdir()) == []


def with_beta_vae_20(families: dict) -> dict:
    grown = copy.deepcopy(families)
    grown["beta-VAE"]["beta"].append(20)
    return grown


@pytest.mark.workflow
@pytest.mark.slow
@pytest.mark.parametrize(
    "extension, new_runs",
    [
        # one more beta value: a run per variant (a scale file's families replace the others,
        # so it names them all)
        (
            f"families: {json.dumps(with_beta_vae_20(SMOKE_CONFIG['families']))}",
            len(SMOKE_CONFIG["variants"]),
        ),
        # a second seed of every run (some have it already: training.extra_seeds)
        ("training: {seeds: [0, 1]}", None),
    ],
    ids=["beta-value", "seed"],
)
def test_extending_the_grid_trains_only_the_new_runs(smoke_run, tmp_path, extension, new_runs):
    extra = tmp_path / "extra.yaml"
    extra.write_text(extension + "\n")
    if new_runs is None:
        new_runs = len(
            set(expand_runs(merged_config(SMOKE, extra))) - set(expand_runs(SMOKE_CONFIG))
        )
    result = snakemake(smoke_run.parents[1], "-n", "--configfile", str(SMOKE), str(extra))
    assert planned_jobs(result) == {
        "train": new_runs,
        "evaluate": new_runs,
        "aggregate": 1,
        "results_table": len(SMOKE_CONFIG["variants"]),
        "paper_tables": len(SMOKE_CONFIG["variants"]),
        "families_table": len(SMOKE_CONFIG["variants"]),
        "all_runs_table": 1,
        "results_notebook": len(SMOKE_CONFIG["variants"]),
        "budget_notebook": len(SMOKE_CONFIG["variants"]),
        "report_landing": 1,  # the findings read the tables
        "all": 1,
    }


@pytest.mark.workflow
@pytest.mark.slow
@pytest.mark.parametrize(
    "choice",
    [
        "code: z",
        "reconstruct_from: z",
        "correlation: spearman",
        "matching: best",
        "matching: probe",
    ],
)
def test_an_evaluation_choice_re_evaluates_and_trains_nothing(smoke_run, tmp_path, choice):
    extra = overlay(tmp_path, f"evaluation: {{{choice}}}")
    jobs = planned_jobs(snakemake(smoke_run.parents[1], "-n", "--configfile", str(SMOKE), extra))
    assert "train" not in jobs and "dataset" not in jobs
    assert jobs["evaluate"] == len(expand_runs(SMOKE_CONFIG))


@pytest.mark.workflow
@pytest.mark.slow
@pytest.mark.parametrize(
    "choice", ["normalisation: minmax", "reconstruction: mean", "decov_on: mu"]
)
def test_a_training_choice_re_trains_every_run_it_changes_and_regenerates_no_dataset(
    smoke_run, tmp_path, choice
):
    """Every run, except for decov_on those without DeCov weight (armvae.study.effective_choice).
    Only the normalisation changes what the reference encoders read: only it re-fits them."""
    extra = overlay(tmp_path, f"training: {{{choice}}}")
    jobs = planned_jobs(snakemake(smoke_run.parents[1], "-n", "--configfile", str(SMOKE), extra))
    assert "dataset" not in jobs
    runs = expand_runs(SMOKE_CONFIG)
    changed = [r for r in runs if r.gamma] if "decov_on" in choice else list(runs)
    assert jobs["train"] == jobs["evaluate"] == len(changed)
    references = len(SMOKE_CONFIG["variants"]) * len(SMOKE_CONFIG["references"]["encoders"])
    assert jobs.get("reference", 0) == (references if "normalisation" in choice else 0)


@pytest.mark.workflow
@pytest.mark.slow
def test_completed_run_has_nothing_left_to_do(smoke_run):
    result = snakemake(smoke_run.parents[1], "-n", "--configfile", str(SMOKE))
    assert result.returncode == 0 and "Nothing to be done" in result.stdout + result.stderr


# --- a study's files: checked, repaired before Snakemake plans, kept for the variants not run ---


@pytest.fixture
def finished_study(smoke_run, tmp_path) -> Path:
    """A copy of the finished smoke study's working folder, Snakemake's records with it, for a
    test to damage: its results folder."""
    shutil.copytree(smoke_run.parents[1], tmp_path / "study", symlinks=True)
    return tmp_path / "study" / "results" / "smoke"


def status_of(workdir: Path, *overlays: str, prefix: tuple = ()) -> subprocess.CompletedProcess:
    """``python -m armvae status`` of the smoke study in ``workdir`` (after a command prefix)."""
    command = [sys.executable, "-m", "armvae", "status", "--configfile", str(SMOKE), *overlays]
    return subprocess.run([*prefix, *command], capture_output=True, text=True, cwd=workdir)


def cut_to(path: Path, size: int) -> int:
    """Cut a file to its first ``size`` bytes; its size before."""
    before = path.stat().st_size
    path.write_bytes(path.read_bytes()[:size])
    return before


def test_status_says_a_study_not_started_is_not_started(tmp_path):
    result = status_of(tmp_path)
    assert result.returncode == 0
    said = result.stdout.splitlines()[-1]
    assert said == "results/smoke: not started (no dataset, run or table yet)"


@pytest.mark.workflow
@pytest.mark.slow
def test_status_names_each_missing_or_damaged_file_with_what_it_belongs_to(finished_study):
    workdir = finished_study.parents[1]
    intact = status_of(workdir)
    assert intact.returncode == 0, intact.stdout + intact.stderr
    assert intact.stdout.splitlines()[-1] == "every file of the study is there and readable"
    runs = finished_study / "runs"
    history = runs / "2d/vae_beta1_gamma0/seed0/history.csv"
    history.write_text(history.read_text().splitlines()[0] + "\n")
    size = cut_to(finished_study / "data/2d/train.npy", 1000)
    cut_to(runs / "3d/ae/seed0/model.pt", 2000)
    (runs / "3d/ae/seed1/metrics.json").write_text('{"run": ')
    (finished_study / "references/3d/pca/metrics.json").unlink()
    shutil.rmtree(runs / "3d/vae_beta5_gamma0/seed0")
    table = finished_study / "metrics.csv"
    table.write_text(table.read_text().splitlines()[0] + "\n")
    result = status_of(workdir)
    assert result.returncode == 1, result.stdout + result.stderr
    said = result.stdout.splitlines()
    files = said[said.index("files: 5 damaged, 2 lost, 0 not made yet") + 1 :]
    assert sorted(files) == sorted(
        f"  results/smoke/{line}"
        for line in [
            f"data/2d/train.npy: cut short (1000 of {size} bytes) (dataset 2d)",
            "runs/2d/vae_beta1_gamma0/seed0/history.csv: cut to its header "
            "(run 2d/vae_beta1_gamma0/seed0)",
            "runs/3d/ae/seed0/model.pt: not a whole checkpoint (cut short or overwritten) "
            "(run 3d/ae/seed0)",
            "runs/3d/ae/seed1/metrics.json: not valid JSON (cut short or overwritten) "
            "(run 3d/ae/seed1)",
            "metrics.csv: cut to its header (the metrics table)",
            "runs/3d/vae_beta5_gamma0/seed0: missing (run 3d/vae_beta5_gamma0/seed0)",
            "references/3d/pca/metrics.json: missing (reference encoder 3d/pca)",
        ]
    )


@pytest.mark.parametrize(
    "rows, epochs, says",
    [
        (0, 0, None),  # diverged in its first epoch: no row, as run.json records
        (2, 2, None),
        (2, None, None),  # still training: no run.json yet
        (0, 2, "cut to its header"),
        (0, None, "cut to its header"),
        (1, 2, "1 rows where its run.json records 2 epochs"),
    ],
)
def test_a_history_is_judged_by_the_epochs_its_run_records(tmp_path, rows, epochs, says):
    files = RunFiles.in_folder(tmp_path)
    files.history.write_text("epoch,seconds\n" + "".join(f"{e},1.0\n" for e in range(rows)))
    if epochs is not None:
        write_json({"epochs_completed": epochs}, files.summary)
    assert history_damage(files.history, files.summary) == says


def delete_dataset(study: Path) -> Path:
    shutil.rmtree(study / "data/2d")
    return study / "data/2d"


def delete_run(study: Path) -> Path:
    shutil.rmtree(study / "runs/2d/vae_beta5_gamma0/seed0")  # a run no figure draws
    return study / "runs/2d/vae_beta5_gamma0/seed0"


def cut_history(study: Path) -> Path:
    history = study / "runs/2d/vae_beta5_gamma0/seed0/history.csv"
    history.write_text(history.read_text().splitlines()[0] + "\n")
    return history


def delete_reference(study: Path) -> Path:
    (study / "references/2d/pca/metrics.json").unlink()
    return study / "references/2d/pca/metrics.json"


def runs_of(variant: str) -> int:
    return sum(run.variant == variant for run in expand_runs(SMOKE_CONFIG))


UPSTREAM = ("dataset", "reference", "train", "evaluate", "aggregate")  # what the tables read
REFERENCES = len(SMOKE_CONFIG["references"]["encoders"])  # reference encoders per variant


@pytest.mark.workflow
@pytest.mark.slow
@pytest.mark.parametrize(
    "damage, says, jobs",
    [
        (
            delete_dataset,
            "data/2d: missing (dataset 2d)",
            {
                "dataset": 1,
                "reference": REFERENCES,
                "train": runs_of("2d"),
                "evaluate": runs_of("2d"),
            },
        ),
        (
            delete_run,
            "runs/2d/vae_beta5_gamma0/seed0: missing (run 2d/vae_beta5_gamma0/seed0)",
            {"train": 1, "evaluate": 1},
        ),
        (
            cut_history,
            "runs/2d/vae_beta5_gamma0/seed0/history.csv: cut to its header "
            "(run 2d/vae_beta5_gamma0/seed0)",
            {"train": 1, "evaluate": 1},
        ),
        (
            delete_reference,
            "references/2d/pca/metrics.json: missing (reference encoder 2d/pca)",
            {"reference": 1},
        ),
    ],
    ids=["dataset-folder", "run-folder", "history-cut", "reference-metrics"],
)
def test_the_study_command_rebuilds_what_is_missing_or_damaged_and_what_reads_it(
    finished_study, damage, says, jobs
):
    """Snakemake by itself rebuilds neither a missing file whose readers are up to date nor a
    file cut short; the Snakefile asks for the one and marks the other out of date (its
    modification time), so that a dry run shows exactly that work and deletes nothing."""
    path = damage(finished_study)
    before = sorted(p for p in finished_study.rglob("*") if p.is_file())
    content = path.read_bytes() if path.is_file() else None
    result = snakemake(finished_study.parents[1], "-n", "--configfile", str(SMOKE))
    repairs = [line for line in result.stdout.splitlines() if line.startswith("repairing")]
    assert repairs == [f"repairing results/smoke/{says}: built again, with everything made from it"]
    planned = planned_jobs(result)
    assert {rule: planned.get(rule, 0) for rule in UPSTREAM} == {
        rule: jobs.get(rule, 0) for rule in UPSTREAM
    } | {"aggregate": 1}
    assert sorted(p for p in finished_study.rglob("*") if p.is_file()) == before
    assert content is None or path.read_bytes() == content


@pytest.mark.workflow
@pytest.mark.slow
def test_a_run_of_one_variant_keeps_the_other_variants_rows(finished_study):
    """After a study of both variants, ``variants=[3d]`` leaves metrics.csv as it is; gathered
    again, the table keeps the 2d rows, each read from its metrics.json, where it dropped them."""
    assert SCHEMA_DATA["properties"]["variants"]["items"]["enum"] == list(VARIANTS)
    workdir, table = finished_study.parents[1], finished_study / "metrics.csv"
    rows = pd.read_csv(table)
    only_3d = ["--configfile", str(SMOKE), "--config", "variants=[3d]"]
    result = snakemake(workdir, "-n", *only_3d)
    assert "aggregate" not in planned_jobs(result)
    files = runs_of("2d") + len(SMOKE_CONFIG["references"]["encoders"])
    assert (
        f"keeping the rows of 2d (not among this run's variants) in results/smoke/metrics.csv: "
        f"{files} metrics files of {files}"
    ) in result.stdout.splitlines()
    table.unlink()
    gathered = snakemake(workdir, "results/smoke/metrics.csv", "--cores", "1", *only_3d)
    assert gathered.returncode == 0, gathered.stdout + gathered.stderr
    key = ["variant", "model", "seed", "epoch"]
    pd.testing.assert_frame_equal(
        pd.read_csv(table).sort_values(key, ignore_index=True),
        rows.sort_values(key, ignore_index=True),
        check_like=True,  # the columns of the variant gathered first come first
    )


# --- the archives the budget curves join ---


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["missing", "a-file", "unreadable"])
def test_an_archives_folder_that_cannot_be_read_is_refused_by_name(tmp_path, kind):
    """Joined as none, it would shrink the budget tables silently; the same words from
    ``python -m armvae status``."""
    instead = "give the folder of the archived studies, or archives: none to join none"
    says = {
        "missing": f"archives: nowhere is in neither {tmp_path} nor {ROOT}: {instead}",
        "a-file": f"archives: nowhere is a file, not a folder: {instead}",
        "unreadable": f"archives: nowhere cannot be read (Permission denied): {instead}",
    }[kind]
    if kind == "a-file":
        (tmp_path / "nowhere").write_text("")
    if kind == "unreadable":
        (tmp_path / "nowhere").mkdir(mode=0o000)
    path = overlay(tmp_path, "archives: nowhere\n")
    cmd, env = snakemake_command(tmp_path, "-n", "--configfile", str(SMOKE), path)
    result = subprocess.run(unprivileged() + cmd, env=env, capture_output=True, text=True)
    assert refused_before_any_job(result, tmp_path) == f"config 'smoke' cannot run: {says}"
    status = status_of(tmp_path, path, prefix=tuple(unprivileged()))
    assert (status.returncode, status.stderr) == (2, f"error: config 'smoke' cannot run: {says}\n")


@pytest.mark.slow
def test_archives_none_joins_none_and_says_so(tmp_path):
    result = snakemake(tmp_path, "-n", "--configfile", str(SMOKE))
    assert "archives: none: the budget curves join no archived study" in result.stdout.splitlines()
    assert planned_jobs(result)["budget_notebook"] == len(SMOKE_CONFIG["variants"])


@pytest.mark.slow
def test_a_study_in_another_working_folder_joins_the_checkouts_archives(tmp_path):
    """``archives: docs/results`` found from the checkout where the working folder has none."""
    result = snakemake(tmp_path, "-n", "results/tables/budget_2d.md")
    archives = re.escape(str(ROOT / "docs" / "results"))
    archived = re.findall(rf"{archives}/([^/]+)/study\.json", result.stdout)
    assert planned_jobs(result)["budget_notebook"] == 1 and "budget" in archived


# --- after the Snakemake process alone was killed, its jobs left running ---

# Two runs of 30 epochs on one variant, gathered: long enough to kill Snakemake mid-training
ORPHANS = """
variants: [2d]
dataset: {n_trajectories: 2000}
training: {epochs: 30, extra_seeds: {seeds: [], models: []}}
references: {encoders: []}
families: {VAE: {beta: [1], gamma: [0]}}
figures: {selected: [[1, 0]]}
"""


def wait_for(condition, what: str, seconds: float = 300) -> None:
    deadline = time.monotonic() + seconds
    while not condition():
        assert time.monotonic() < deadline, what
        time.sleep(0.2)


@pytest.mark.slow
def test_after_snakemake_alone_is_killed_the_same_command_keeps_the_run_its_job_finished(
    tmp_path,
):
    """SIGKILL to Snakemake alone: the training job it had started runs on and finishes the run
    by itself, keeping its final resume checkpoint (its Snakemake is gone). The same command
    removes the lock Snakemake left, reruns the job it never saw end, which resumes after the
    last epoch and trains nothing, and trains the runs not started; the study is complete."""
    args = ["results/smoke/metrics.csv", "--cores", "1", "--configfile", str(SMOKE)]
    args.append(overlay(tmp_path, ORPHANS))
    cmd, env = snakemake_command(tmp_path, *args)
    first = subprocess.Popen(
        cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    runs = tmp_path / "results/smoke/runs/2d"
    wait_for(lambda: list(runs.glob("*/seed*/resume.pt")), "no run began training")
    folder = next(runs.glob("*/seed*/resume.pt")).parent
    orphan = (folder / "train.lock").read_text().strip()
    first.kill()  # Snakemake alone: its training job goes on
    first.wait()
    wait_for(lambda: not (folder / "train.lock").exists(), "the orphaned job did not finish")
    assert (folder / "model.pt").is_file() and (folder / "resume.pt").is_file()
    finished = {name: (folder / name).read_bytes() for name in ("history.csv", "run.json")}
    shutil.copy2(folder / "model.pt", tmp_path / "orphans_model.pt")

    again = snakemake(tmp_path, *args)
    assert again.returncode == 0, again.stdout + again.stderr
    said = again.stdout.splitlines()
    assert "unlocked the working folder: the Snakemake that had locked it is gone" in said
    study = merged_config(SMOKE, Path(args[-1]))
    assert job_counts(again.stderr)["train"] == len(expand_runs(study))  # one resumed, not trained
    run = f"2d/{folder.parent.name}/{folder.name}"
    log = (tmp_path / f"results/smoke/logs/train/{run}.log").read_text()
    assert f"resuming {run} after epoch 30" in log and not re.search(r" epoch \d+/30:", log)
    # the orphan's own log, which Snakemake deleted under the job's name, under its process id
    theirs = process_log(tmp_path / f"results/smoke/logs/train/{run}.log", orphan).read_text()
    assert f"{run} epoch 30/30:" in theirs and f"kept {folder.relative_to(tmp_path)}" in theirs
    assert {name: (folder / name).read_bytes() for name in finished} == finished
    assert_same_weights(folder / "model.pt", tmp_path / "orphans_model.pt")
    assert not list(runs.glob("*/seed*/resume.pt"))
    status = status_of(tmp_path, args[-1])
    assert status.returncode == 0, status.stdout
    assert status.stdout.splitlines()[-1] == "every file of the study is there and readable"


# a training process left by a killed Snakemake: it writes its log and holds its run's lock
TRAIN_ON = """
import sys, time
from pathlib import Path
from armvae.model.checkpoint import exclusive
from armvae.workflow import logged
with logged(sys.argv[1]), exclusive(Path(sys.argv[2]), "2d/ae/seed0"):
    print("the other process's epochs", flush=True)
    time.sleep(60)
"""


@pytest.mark.slow
def test_a_job_refused_while_another_process_trains_its_run_writes_its_own_log(tmp_path):
    """Snakemake deletes a job's log before it runs the job again: the log of the process still
    doing the job stays under its second name, by its process id, as that process writes it."""
    folder = tmp_path / "results/smoke/runs/2d/ae/seed0"
    log = tmp_path / "results/smoke/logs/train/2d/ae/seed0.log"
    for parent in (folder, log.parent):
        parent.mkdir(parents=True)
    other = subprocess.Popen([sys.executable, "-c", TRAIN_ON, str(log), str(folder / "train.lock")])
    try:
        wait_for(lambda: log.is_file() and "epochs" in log.read_text(), "no log was written", 60)
        target = "results/smoke/runs/2d/ae/seed0/model.pt"
        result = snakemake(tmp_path, target, "--cores", "1", "--configfile", str(SMOKE))
        theirs = process_log(log, other.pid).read_text()
    finally:
        other.kill()
        other.wait()
    assert result.returncode != 0
    assert theirs == "the other process's epochs\n"
    assert f"2d/ae/seed0 is being trained by process {other.pid}, which holds " in log.read_text()
    assert "error: see results/smoke/logs/train/2d/ae/seed0.log" in result.stderr
