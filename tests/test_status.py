"""How far a study is, from its files (armvae.status, ``python -m armvae status``)."""

import json
from pathlib import Path

import pandas as pd
import pytest
from helpers import ROOT

from armvae.__main__ import main
from armvae.clock import duration
from armvae.config import load_config
from armvae.layout import RunFiles
from armvae.status import best_so_far, report, study_state
from armvae.study_files import SHOWN, status_lines, study_problems


@pytest.fixture
def config(tmp_path):
    config = load_config(ROOT / "configs" / "smoke.yaml")
    config["results"] = str(tmp_path / "results")
    return config


def write_history(folder, epochs, seconds_per_epoch):
    folder.mkdir(parents=True, exist_ok=True)
    seconds = [seconds_per_epoch * (e + 1) for e in range(epochs)]
    pd.DataFrame({"epoch": range(1, epochs + 1), "seconds": seconds}).to_csv(
        folder / "history.csv", index=False
    )


def test_trained_running_and_waiting_runs_are_told_apart(config):
    states = study_state(config)
    done, going, *rest = states
    runs = RunFiles.in_folder(f"{config['results']}/runs/{done.run.folder}")
    write_history(runs.model.parent, done.run.epochs, 2.0)
    runs.model.touch()
    runs.metrics.touch()
    going_folder = RunFiles.in_folder(f"{config['results']}/runs/{going.run.folder}")
    write_history(going_folder.model.parent, 1, 4.0)
    done, going, *rest = study_state(config)
    assert done.trained and done.scored and not done.in_progress
    assert going.in_progress and going.epochs_done == 1 and going.last_epoch_seconds == 4.0
    assert going.seconds_left == (going.run.epochs - 1) * 4.0
    assert not any(s.trained or s.in_progress for s in rest)
    text = report([done, going, *rest], config, cores=2, now=going.updated + 30)
    assert f"{len(states)} runs, 1 trained, 1 in progress, {len(rest)} not started" in text
    assert f"epoch 1/{going.run.epochs}" in text and "last epoch 30 s ago" in text
    # the waiting runs at the median pace of the two timed ones, 3 s per epoch, on 2 cores
    left = ((going.run.epochs - 1) * 4.0 + sum(s.run.epochs * 3.0 for s in rest)) / 2
    assert f"training left: about {duration(left)} on 2 cores (3 s per epoch" in text
    assert f"still to score: {len(states) - 1} runs" in text


def test_before_any_epoch_the_time_left_is_not_guessed(config):
    text = report(study_state(config), config, cores=2)
    assert "0 trained, 0 in progress" in text and "no epoch has finished yet" in text


def test_the_command_names_a_missing_configfile(capsys):
    assert main(["status", "--configfile", "configs/nope.yaml"]) == 2
    assert "configs/nope.yaml: no such file" in capsys.readouterr().err
    assert main(["status", "--cores", "0"]) == 2


@pytest.mark.parametrize(
    "text, says",
    [
        (
            "- 2d\n- 3d\n",
            "{path}: a config file must be a mapping of keys (name:, training: ...), but this "
            "one is a list",
        ),
        (
            "families: {Decorr VAE: {beta: [1], gamma: five}}\n",
            "config 'default' cannot run: families.Decorr VAE.gamma: 'five', expected a list "
            "of numbers",
        ),
        (
            "variants: [4d]\n",
            "config 'default' cannot run: variants[0]: '4d', expected one of '2d', '3d'",
        ),
        (
            "training:\n  epochs: 1\n  epochs: 2\n",
            "{path}: key 'epochs' is given twice in one mapping, at lines 2 and 3; YAML would "
            "keep the last silently",
        ),
    ],
    ids=["list-overlay", "gamma-five", "unknown-variant", "duplicate-key"],
)
def test_the_command_refuses_a_bad_config_in_one_line(tmp_path, capsys, text, says):
    """As the Snakefile refuses it (test_reliability.py holds that the words are the same)."""
    path = tmp_path / "overlay.yaml"
    path.write_text(text)
    assert main(["status", "--configfile", str(path)]) == 2
    said = capsys.readouterr()
    assert said.err == f"error: {says.format(path=path)}\n" and said.out == ""


def test_the_command_reads_snakemakes_config_settings(tmp_path, monkeypatch, capsys):
    """``status --config 'variants=[3d]'`` is the study ``snakemake --config 'variants=[3d]'``
    runs, refused in the same words where it cannot run (not read as ``--configfile``)."""
    monkeypatch.chdir(tmp_path)
    runs = {}
    for settings in ([], ["variants=[3d]", "training={epochs: 5}"]):
        assert main(["status", "--config", *settings]) == 0
        runs[len(settings)] = int(capsys.readouterr().out.split(": ")[1].split()[0])
    assert runs[0] == 2 * runs[2] > 0
    assert main(["status", "--config", "variants=[4d]"]) == 2
    said = capsys.readouterr().err
    assert (
        said
        == "error: config 'default' cannot run: variants[0]: '4d', expected one of '2d', '3d'\n"
    )
    assert main(["status", "--config", "training={epochs: 3, epochs: 4}"]) == 2
    assert capsys.readouterr().err == (
        "error: --config training={epochs: 3, epochs: 4}: key 'epochs' is given twice in one "
        "mapping, on line 1; YAML would keep the last silently\n"
    )
    assert main(["status", "--config", "variants"]) == 2
    assert capsys.readouterr().err.startswith("error: --config variants: expected KEY=VALUE")


def test_a_study_under_way_counts_what_is_not_made_yet_and_names_what_is_lost(config):
    """Files a study has still to make are counted (the first few named), not listed as lost:
    a file is lost where what is made from it is there."""
    results = Path(config["results"])
    (results / "runs").mkdir(parents=True)
    lines, code = status_lines(config)
    count = len(study_problems(config))
    assert code == 1 and lines[0] == f"files: 0 damaged, 0 lost, {count} not made yet"
    assert lines[-1] == f"  ... and {count - SHOWN} more not made yet"
    assert len(lines) == 2 + SHOWN and "not made yet (dataset 2d)" in lines[1]
    (results / "metrics.csv").write_text("variant\n2d\n")  # what a finished study made of them
    lines, _ = status_lines(config)
    assert lines[0].startswith("files: 0 damaged, ") and ", 0 lost," not in lines[0]
    assert f"  {results / 'runs/2d/ae/seed0'}: missing (run 2d/ae/seed0)" in lines


def test_the_best_scored_run_so_far_is_told_by_each_of_the_papers_columns(config):
    """Read from the runs' metrics.json while the study runs, each column's better end as the
    metric catalogue says; a diverged run and an unreadable file are passed over."""
    runs = Path(config["results"]) / "runs"
    ae, vae, other = [s.run for s in study_state(config) if s.run.variant == "2d"][:3]
    planted = {
        ae: {"recon_mae": 0.1, "kl_latent": None, "mean_corr": 0.4, "status": "completed"},
        vae: {"recon_mae": 0.2, "kl_latent": 5.0, "mean_corr": 0.3, "status": "completed"},
        other: {"recon_mae": 0.01, "kl_latent": 0.1, "mean_corr": 0.9, "status": "diverged"},
    }
    for run, values in planted.items():
        row = {"variant": "2d", "model": run.model, "seed": run.seed, "final": True, **values}
        metrics = RunFiles.in_folder(runs / run.folder).metrics
        metrics.parent.mkdir(parents=True)
        metrics.write_text(json.dumps([{**row, "final": False}, row]))
    assert best_so_far(study_state(config), runs) == [
        "best so far in 2d (2 scored):",
        f"  Recon. MAE (normalised)  0.1  {ae.model} seed {ae.seed}",
        f"  Latent KL (nats)         5  {vae.model} seed {vae.seed}",
        f"  Mean corr. (matched)     0.4  {ae.model} seed {ae.seed}",
    ]
    RunFiles.in_folder(runs / ae.folder).metrics.write_text('{"cut')
    assert best_so_far(study_state(config), runs)[0] == "best so far in 2d (1 scored):"
