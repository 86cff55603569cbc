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
from armvae.report.leaderboard import formatted, leaderboard, notes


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
    with pytest.raises(ValueError, match="no weights of epoch 7, only of epochs 1, 2$"):
        armvae.load_run(paths["vae"].parent, epoch=1).at(7)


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


def row(model, mean_corr, mae, kl, seed=0, final=True, status="completed", variant="2d", **more):
    return {
        "config": "t",
        "variant": variant,
        "model": model,
        "families": "x",
        "beta": 1.0,
        "gamma": 0.0,
        "seed": seed,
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
        **more,
    }


TABLE = pd.DataFrame(
    [
        row("a", 0.3, 0.2, 10.0),
        row("a", 0.5, 0.4, 12.0, seed=1),  # a over its seeds: 0.4 ± 0.141, 0.3, 11
        row("b", 0.5, 0.1, None),  # an AE: no latent KL
        row("c", 0.35, 0.35, 5.0),
        row("b", 0.9, 0.0, 1.0, final=False),  # a snapshot
        row("d", 0.99, 0.0, 1.0, status="diverged"),
        row("e", 0.95, 0.0, 1.0, variant="3d", recon_mae_z=0.1),  # a metric of 3d only
        row("ica_joints", 0.999, 0.3, None, families="references"),
    ]
)


def models(board) -> list[str]:
    return list(board.rows["model"])


def test_leaderboard_ranks_configurations_over_their_seeds_best_first():
    board = leaderboard(TABLE, "mean_corr", variant="2d")
    assert models(board) == ["b", "a", "c"] and list(board.rows["seeds"]) == [1, 2, 1]
    a = board.rows.iloc[1]
    assert (a["mean_corr"], a["recon_mae"], a["kl_latent"]) == pytest.approx((0.4, 0.3, 11))
    assert a["mean_corr_std"] == pytest.approx(np.std([0.3, 0.5], ddof=1))
    assert models(leaderboard(TABLE, "recon_mae", variant="2d")) == ["b", "a", "c"]
    assert models(leaderboard(TABLE, "mean_corr", top=2)) == ["e", "b"]


def test_leaderboard_leaves_out_what_has_no_value_of_the_metric_and_counts_it():
    board = leaderboard(TABLE, "kl_latent", variant="2d")
    assert models(board) == ["c", "a"] and board.unranked == 1  # b, the AE
    board = leaderboard(TABLE, "recon_mae_z")
    assert models(board) == ["e"] and board.unranked == 3  # the 2d configurations
    assert notes(board, "recon_mae_z")[0] == "left out: 3 configurations without recon_mae_z"


def test_leaderboard_ranks_the_reference_encoders_only_when_asked_and_marks_them():
    board = leaderboard(TABLE, "mean_corr")
    assert "ica_joints" not in models(board) and board.references == 1
    assert not board.rows["reference"].any()
    assert "reference" not in formatted(board.rows, "mean_corr")
    assert notes(board, "mean_corr") == ["left out: 1 reference encoder (--references ranks them)"]
    board = leaderboard(TABLE, "mean_corr", references=True)
    assert models(board)[0] == "ica_joints" and board.references == 0
    assert list(board.rows["reference"]) == [True, False, False, False, False]


def test_leaderboard_refuses_unknown_metrics_and_variants_by_name():
    with pytest.raises(ValueError, match="no metric 'mcc'.*mean_corr"):
        leaderboard(TABLE, "mcc")
    with pytest.raises(ValueError, match="no variant '4d'"):
        leaderboard(TABLE, "mean_corr", variant="4d")
    with pytest.raises(
        ValueError,
        match="^no completed model of variant 2d has a value of 'recon_mae_z': expected one of "
        "recon_mae, kl_latent, mean_corr, active_units$",
    ):
        leaderboard(TABLE, "recon_mae_z", variant="2d")


def test_leaderboard_command_prints_mean_and_sd_over_seeds(tmp_path, capsys):
    TABLE.to_csv(tmp_path / "metrics.csv", index=False)
    assert main(["leaderboard", str(tmp_path / "metrics.csv"), "--variant", "2d"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "variant 2d, setting baseline, by mean_corr (highest first):"
    assert lines[1].split() == [
        "model",
        "seeds",
        "mean_corr",
        "recon_mae",
        "kl_latent",
        "active_units",
    ]
    assert " ".join(lines[3].split()) == ("2 a 2 0.400 ± 0.141 0.300 ± 0.141 11.000 ± 1.414 3 ± 0")
    assert [line.split()[1] for line in lines[2:5]] == ["b", "a", "c"]
    assert lines[5:] == ["left out: 1 reference encoder (--references ranks them)"]


def test_leaderboard_command_ranks_each_variant_apart_and_shows_a_setting_that_varies(
    tmp_path, capsys
):
    """A 2d and a 3d model never share a ranking; a sensitivity study's settings are columns."""
    table = pd.concat([TABLE, TABLE.iloc[[0]].assign(setting="mean", mean_corr=0.9)])
    table.to_csv(tmp_path / "metrics.csv", index=False)
    assert main(["leaderboard", str(tmp_path / "metrics.csv"), "--by", "recon_mae"]) == 0
    out = capsys.readouterr().out
    first, second = out.split("\n\n")
    assert first.splitlines()[0] == "variant 2d, by recon_mae (lowest first):"
    assert first.splitlines()[1].split()[:3] == ["model", "setting", "seeds"]
    assert second.splitlines()[0] == "variant 3d, setting baseline, by recon_mae (lowest first):"
    assert [line.split()[1] for line in second.splitlines()[2:]] == ["e"]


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
    assert "has a value of 'recon_mae_z'" in command_refusal(
        capsys, str(table), "--by", "recon_mae_z", "--variant", "2d"
    )


def test_leaderboard_command_on_a_folder_ends_without_a_traceback(tmp_path):
    command = [sys.executable, "-m", "armvae", "leaderboard", str(tmp_path)]
    done = subprocess.run(command, capture_output=True, text=True)
    assert done.returncode == 2 and done.stderr == (
        f"error: {tmp_path} is a folder: expected a study's metrics.csv, e.g. results/metrics.csv\n"
    )


def test_leaderboard_piped_into_a_reader_that_stops_early_ends_quietly(tmp_path):
    """``python -m armvae leaderboard ... | head -1``: no BrokenPipeError traceback."""
    table = tmp_path / "metrics.csv"
    many = pd.DataFrame([row(f"m{i}", 0.5, 0.1, 1.0) for i in range(2000)])
    many.to_csv(table, index=False)  # a ranking longer than a pipe's buffer holds
    command = f"set -o pipefail; {sys.executable} -m armvae leaderboard {table} | head -1"
    done = subprocess.run(["bash", "-c", command], capture_output=True, text=True)
    assert done.stdout.count("\n") == 1 and done.stderr == "" and done.returncode == 0


def test_a_run_prints_as_one_line_and_refuses_an_epoch_that_is_not_one(trained_2d):
    run = armvae.load_run(trained_2d[1]["vae"].parent)
    text = repr(run)
    who = "2d/vae_beta1_gamma0/seed0: VAE beta 1, gamma 0"
    assert text == f"<Trained {who}, epoch 2 of 2, completed>"
    with pytest.raises(TypeError, match="epoch None: expected an epoch number"):
        run.at(None)


def test_a_dataset_folder_is_named_as_one(tmp_path):
    (tmp_path / "meta.json").write_text("{}")
    with pytest.raises(FileNotFoundError, match="holds a dataset, not a run"):
        armvae.load_run(tmp_path)
