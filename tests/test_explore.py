"""Exploring by hand: one run opened from its folder alone, and the sweep's leaderboard."""

import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from helpers import EVALUATION_SETTINGS

import armvae
from armvae.__main__ import main
from armvae.data.dataset import flat_normalised
from armvae.evaluate.scoring import evaluate, physical
from armvae.explore import listing
from armvae.files import write_json
from armvae.model.checkpoint import load_trained
from armvae.report.leaderboard import leaderboard


def test_load_run_maps_trajectories_in_metres_like_the_evaluation(trained_2d):
    data, paths = trained_2d
    run = armvae.load_run(paths["vae"].parent)
    assert (run.run.beta, run.epoch, run.latent_dim, run.timesteps) == (1.0, 2, 15, 100)
    assert run.channels == data.meta["channels"] and run.label == "2d VAE beta 1, gamma 0, seed 0"
    test = np.asarray(data.test[:50])
    coder = load_trained(paths["vae"])
    flat = flat_normalised(data, "test", coder.normalisation, np.arange(50))
    expected = physical(coder, coder.decode_flat(coder.encode_flat(flat)[0]), data)
    np.testing.assert_array_equal(run.reconstruct(test), expected)
    assert run.decode(np.zeros(15)).shape == (1, 100, len(run.channels))
    assert list(run.history["epoch"]) == [1, 2] and run.metrics is None


def test_load_run_opens_a_kept_snapshot_and_its_metrics(trained_2d, tmp_path):
    data, paths = trained_2d
    folder = paths["vae"].parent
    final, first = armvae.load_run(folder), armvae.load_run(folder, epoch=1)
    test = np.asarray(data.test[:20])
    assert not np.allclose(final.encode(test), first.encode(test))
    write_json(evaluate(paths["vae"], data, EVALUATION_SETTINGS, ["VAE"]), folder / "metrics.json")
    try:
        scored = armvae.load_run(folder, epoch=1)
        assert list(scored.metrics["epoch"]) == [1, 2]
        assert scored.final_metrics()["epoch"] == 1 and not scored.final_metrics()["final"]
    finally:
        (folder / "metrics.json").unlink()


def test_load_run_names_what_is_wrong(trained_2d, tmp_path):
    _, paths = trained_2d
    with pytest.raises(FileNotFoundError, match="has not been trained"):
        armvae.load_run(tmp_path)
    with pytest.raises(ValueError, match="diverged before its first epoch"):
        armvae.load_run(paths["diverged"].parent)
    run = armvae.load_run(paths["vae"].parent)
    with pytest.raises(ValueError, match=r"shape \(n, 100, 5\)"):
        run.encode(np.zeros((3, 100, 2)))
    with pytest.raises(ValueError, match="15 latents"):
        run.decode(np.zeros((3, 4)))
    with pytest.raises(ValueError, match="no weights of epoch 7, only of epochs 1, 2$"):
        armvae.load_run(paths["vae"].parent, epoch=7)
    with pytest.raises(ValueError, match="no weights of epoch 2, only of epochs 1$"):
        armvae.load_run(paths["vae"].parent, epoch=1).at(2)


def refusal(folder) -> str:
    """What armvae.load_run says of a folder with no run to open."""
    with pytest.raises(FileNotFoundError) as refused:
        armvae.load_run(folder)
    return str(refused.value)


def test_load_run_names_a_folder_that_does_not_exist_and_what_is_there(
    trained_2d, tmp_path, monkeypatch
):
    _, paths = trained_2d
    runs = tmp_path / "results" / "runs"
    (runs / "3d").mkdir(parents=True)
    (runs / "2d" / "vae_beta1_gamma0").mkdir(parents=True)
    for seed in (0, 1):  # linked, as a results folder on another disk would be
        (runs / "2d" / "vae_beta1_gamma0" / f"seed{seed}").symlink_to(paths["vae"].parent)
    nearest = "does not exist; the nearest folder that does"
    assert refusal(runs / "4d/ae/seed0") == f"{runs}/4d/ae/seed0 {nearest}, {runs}, holds 2d, 3d"
    monkeypatch.chdir(tmp_path)
    assert refusal("result/runs") == f"result/runs {nearest}, {tmp_path}, holds results"
    below = "is not a run folder: open one of the runs below it,"
    assert refusal("results/runs/2d/vae_beta1_gamma0") == (
        f"results/runs/2d/vae_beta1_gamma0 {below} seed0, seed1"
    )
    assert refusal("results/runs") == (
        f"results/runs {below} 2d/vae_beta1_gamma0/seed0, 2d/vae_beta1_gamma0/seed1"
    )
    assert refusal("results/runs/3d") == (
        "results/runs/3d/model.pt does not exist: the run has not been trained"
    )


def test_an_error_names_at_most_twenty_entries_and_counts_the_rest():
    assert listing([f"seed{i}" for i in range(3)]) == "seed0, seed1, seed2"
    assert listing([str(i) for i in range(25)]) == ", ".join(map(str, range(20))) + " and 5 more"
    assert listing([]) == "nothing"


def test_importing_armvae_does_not_load_torch():
    code = "import armvae, armvae.layout, sys; assert 'torch' not in sys.modules"
    assert subprocess.run([sys.executable, "-c", code]).returncode == 0


def row(model, mean_corr, mae, kl, final=True, status="completed", variant="2d"):
    return {
        "config": "t",
        "variant": variant,
        "model": model,
        "families": "x",
        "beta": 1.0,
        "gamma": 0.0,
        "seed": 0,
        "setting": "baseline",
        "status": status,
        "epochs_completed": 2,
        "diverged_epoch": None,
        "epoch": 2,
        "final": final,
        "recon_mae": mae,
        "kl_latent": kl,
        "mean_corr": mean_corr,
        "active_units": 3,
    }


TABLE = pd.DataFrame(
    [
        row("a", 0.3, 0.2, 10.0),
        row("b", 0.5, 0.1, None),
        row("c", 0.4, 0.3, 5.0),
        row("b", 0.9, 0.0, 1.0, final=False),  # a snapshot
        row("d", 0.99, 0.0, 1.0, status="diverged"),
        row("e", 0.95, 0.0, 1.0, variant="3d"),
    ]
)


def test_leaderboard_sorts_final_completed_models_best_first():
    assert list(leaderboard(TABLE, "mean_corr", variant="2d")["model"]) == ["b", "c", "a"]
    assert list(leaderboard(TABLE, "recon_mae", variant="2d")["model"]) == ["b", "a", "c"]
    assert list(leaderboard(TABLE, "kl_latent", variant="2d")["model"]) == ["c", "a", "b"]
    assert list(leaderboard(TABLE, "mean_corr", top=2)["model"]) == ["e", "b"]
    assert list(leaderboard(TABLE, "mean_corr").columns[:5]) == [
        "variant",
        "model",
        "seed",
        "setting",
        "mean_corr",
    ]


def test_leaderboard_refuses_unknown_metrics_and_variants_by_name():
    with pytest.raises(ValueError, match="no metric 'mcc'.*mean_corr"):
        leaderboard(TABLE, "mcc")
    with pytest.raises(ValueError, match="no variant '4d'"):
        leaderboard(TABLE, "mean_corr", variant="4d")


def test_leaderboard_command_prints_the_table(tmp_path, capsys):
    TABLE.to_csv(tmp_path / "metrics.csv", index=False)
    assert main(["leaderboard", str(tmp_path / "metrics.csv"), "--by", "recon_mae"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split()[:5] == ["variant", "model", "seed", "setting", "recon_mae"]
    assert [line.split()[2] for line in lines[1:]] == ["e", "b", "a", "c"]


def command_refusal(capsys, *arguments) -> str:
    """The one line that the leaderboard command answers bad input with (exit status 2)."""
    try:
        status = main(["leaderboard", *arguments])
    except SystemExit as exit:  # argparse's refusals
        status = exit.code
    captured = capsys.readouterr()
    assert status == 2 and not captured.out
    (line,) = captured.err.splitlines()
    return line


def test_leaderboard_command_refuses_bad_input_in_one_line(tmp_path, capsys):
    table = tmp_path / "metrics.csv"
    TABLE.to_csv(table, index=False)
    write_json([{"final": True}], tmp_path / "metrics.json")
    (tmp_path / "study").mkdir()
    expected = "expected a study's metrics.csv, e.g. results/metrics.csv"
    assert (
        command_refusal(capsys, str(tmp_path)) == f"error: {tmp_path} is a folder: expected {table}"
    )
    assert command_refusal(capsys, str(tmp_path / "study")) == (
        f"error: {tmp_path}/study is a folder: {expected}"
    )
    assert command_refusal(capsys, str(tmp_path / "metrics.json")).startswith(
        f"error: {tmp_path}/metrics.json is not a metrics table (its header lacks variant, "
    )
    assert "missing.csv does not exist" in command_refusal(capsys, str(tmp_path / "missing.csv"))
    for top in ("-3", "0", "two"):
        assert command_refusal(capsys, str(table), "--top", top) == (
            "python -m armvae leaderboard: error: argument --top: "
            f"'{top}' is not a number of rows: expected 1 or more"
        )
    assert "no metric 'mcc'" in command_refusal(capsys, str(table), "--by", "mcc")


def test_leaderboard_command_on_a_folder_ends_without_a_traceback(tmp_path):
    command = [sys.executable, "-m", "armvae", "leaderboard", str(tmp_path)]
    done = subprocess.run(command, capture_output=True, text=True)
    assert done.returncode == 2 and done.stderr == (
        f"error: {tmp_path} is a folder: expected a study's metrics.csv, e.g. results/metrics.csv\n"
    )
