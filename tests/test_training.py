"""The training job: determinism, resume after a real kill, divergence."""

import itertools
import json
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import torch
from helpers import assert_same_weights, run_in_process

from armvae.data.dataset import EVAL_BATCH, flat_normalised, load
from armvae.families import VAE
from armvae.layout import TERMS, RunFiles
from armvae.model.autoencoder import Loss, TrajectoryAutoencoder
from armvae.model.checkpoint import load_trained
from armvae.train import loop
from armvae.train.loop import epoch_line, make_optimizer, make_step, train, train_epoch
from armvae.train.optim import FusedAdam
from armvae.train.precision import autocast, fast_bf16, fp32_terms


@pytest.fixture
def run(make_run):
    return make_run()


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


@pytest.mark.parametrize("precision", ["fp32", "bf16"])
def test_same_run_twice_gives_identical_weights(data_dir, tmp_path, make_run, precision):
    run = make_run(precision=precision)
    run_in_process(data_dir, tmp_path / "a", run)
    run_in_process(data_dir, tmp_path / "b", run)
    assert_same_weights(tmp_path / "a" / "model.pt", tmp_path / "b" / "model.pt")
    assert load_trained(tmp_path / "a" / "model.pt").precision == precision


@pytest.mark.parametrize("beta, gamma", [(None, None), (1.0, 0.0), (1.0, 1.0)])
def test_decov_on_changes_the_weights_only_where_decov_has_weight(
    data_dir, tmp_path, make_run, beta, gamma
):
    """What lets a change of decov_on leave the AE and gamma 0 runs as they are, and the
    sensitivity study re-score them (armvae.study.effective_choice)."""
    for code in ("z", "mu"):
        run_in_process(data_dir, tmp_path / code, make_run(beta=beta, gamma=gamma, decov_on=code))
    a, b = (load_trained(tmp_path / code / "model.pt").model.state_dict() for code in ("z", "mu"))
    same = all(torch.equal(a[key], b[key]) for key in a)
    assert same == (not gamma)


def test_auto_precision_is_bf16_exactly_where_it_is_fast(data_dir, tmp_path, make_run):
    summary = run_in_process(data_dir, tmp_path, make_run(precision="auto", epochs=1))
    assert summary["precision"] == ("bf16" if fast_bf16(torch.device("cpu")) else "fp32")
    assert json.loads((tmp_path / "run.json").read_text())["precision"] == summary["precision"]
    assert load_trained(tmp_path / "model.pt").run.precision == "auto"  # what the config said


@pytest.mark.parametrize("beta, gamma", list(itertools.product((0.1, 100.0), (0.0, 100.0))))
def test_bf16_loss_terms_are_within_one_percent_of_fp32(data_dir, beta, gamma):
    """On a fixed batch, after an epoch of fp32 training at these weights (so that each term has
    the size it has in such a run), with the same noise drawn."""
    data = load(data_dir)
    x = torch.from_numpy(flat_normalised(data, "train", data.normalisation("standardise")))
    torch.manual_seed(0)
    model = TrajectoryAutoencoder(600)
    loss = Loss(VAE, (beta, gamma))
    step = make_step(model, make_optimizer(model, 1e-3), loss)
    train_epoch(model, step, x[:2048], 256, torch.randperm(2048))
    batch, terms = x[2048:2560], {}
    for precision in ("fp32", "bf16"):
        torch.manual_seed(1)
        with torch.no_grad(), autocast(batch.device, precision):
            out = model(batch)
        terms[precision] = fp32_terms(batch, out, loss)
    assert out.mu.dtype == torch.bfloat16  # the bf16 pass did compute in bf16
    torch.testing.assert_close(terms["bf16"], terms["fp32"], rtol=0.01, atol=0)


def test_fused_adam_updates_exactly_as_torch_optim_adam_and_resumes(data_dir):
    """Bit for bit, step by step, also after its state went through a state_dict."""
    data = load(data_dir)
    x = torch.from_numpy(flat_normalised(data, "train", data.normalisation("standardise"))[:512])
    models = []
    for _ in range(3):
        torch.manual_seed(0)
        models.append(TrajectoryAutoencoder(600))
    theirs = torch.optim.Adam(models[0].parameters(), lr=1e-3, fused=True)
    mine, resumed = FusedAdam(models[1].parameters(), 1e-3), FusedAdam(models[2].parameters(), 1e-3)
    for i in range(4):
        if i == 2:  # the third model continues from the second's state, as a resumed run
            models[2].load_state_dict(models[1].state_dict())
            resumed.load_state_dict(mine.state_dict())
        for model, optimizer in zip(models, (theirs, mine, resumed), strict=True):
            torch.manual_seed(i)
            out = model(x[i * 128 : (i + 1) * 128])
            optimizer.zero_grad()
            loss_terms_ = fp32_terms(x[i * 128 : (i + 1) * 128], out, Loss(VAE, (1.0, 1.0)))
            loss_terms_[0].backward()
            optimizer.step()
        for p, q, r in zip(*(m.parameters() for m in models), strict=True):
            assert torch.equal(p, q)
            assert i < 2 or torch.equal(q, r)


def test_a_training_job_does_not_import_the_compiler(data_dir, tmp_path, run):
    """torch.optim's step imports torch._dynamo, a second of every job (armvae.train.optim)."""
    script = (
        "import json, sys; from pathlib import Path\n"
        "from helpers import run_in_process\n"
        "from armvae.study import Run\n"
        f"run_in_process(Path({str(data_dir)!r}), Path({str(tmp_path)!r}), "
        f"Run.from_params(json.loads({json.dumps(run.params())!r})))\n"
        "print(sorted(m for m in sys.modules if m.startswith('torch._dynamo')))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, cwd=Path(__file__).parent
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().splitlines()[-1] == "[]"


def test_a_snapshot_holds_the_weights_a_run_of_that_many_epochs_ends_with(
    data_dir, tmp_path, make_run
):
    run_in_process(data_dir, tmp_path / "kept", make_run(epochs=3, snapshots=(1, 2)))
    run_in_process(data_dir, tmp_path / "short", make_run(epochs=2))
    kept, short = (load_trained(tmp_path / d / "model.pt") for d in ("kept", "short"))
    assert sorted(kept.snapshots) == [1, 2]
    for name, weights in short.model.state_dict().items():
        assert torch.equal(kept.at(2).network.state_dict()[name], weights), name
    assert not torch.equal(kept.at(1).network.state_dict()[name], weights)
    assert kept.at(3) is kept
    back = kept.at(1).at(3)  # from a snapshot back to the final weights
    assert all(
        torch.equal(w, kept.network.state_dict()[n]) for n, w in back.network.state_dict().items()
    )
    assert back.kept_epochs == kept.at(2).kept_epochs == [1, 2, 3]
    with pytest.raises(ValueError, match="kept no weights of epoch 4, only of epochs 1, 2, 3"):
        kept.at(4)


def test_a_run_is_trained_and_scored_on_data_normalised_as_it_says(data_dir, tmp_path, make_run):
    data = load(data_dir)
    for kind in ("standardise", "none"):
        run_in_process(data_dir, tmp_path / kind, make_run(epochs=1, normalisation=kind))
    trained = {kind: load_trained(tmp_path / kind / "model.pt") for kind in ("standardise", "none")}
    assert trained["none"].run.normalisation == "none"
    read = trained["none"].normalisation
    assert (read.offset == 0).all() and (read.scale == 1).all()
    kept = trained["standardise"].normalisation
    np.testing.assert_array_equal(kept.offset, data.normalisation("standardise").offset)
    np.testing.assert_array_equal(kept.scale, data.normalisation("standardise").scale)
    with pytest.raises(AssertionError):
        assert_same_weights(tmp_path / "standardise" / "model.pt", tmp_path / "none" / "model.pt")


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


def test_a_log_gets_one_line_per_epoch_and_no_progress_bar(data_dir, tmp_path, run, capfd):
    """In a job's log (not a terminal) a bar's carriage returns would make one long line."""
    folder = tmp_path / "run"
    folder.mkdir()
    train(run, load(data_dir), RunFiles.in_folder(folder), config_name="test", progress=True)
    out, err = capfd.readouterr()
    lines = [line for line in out.splitlines() if " epoch " in line]
    assert [line.split(" epoch ")[1].split(":")[0] for line in lines] == ["1/2", "2/2"]
    assert re.match(rf"\d{{4}}-\d\d-\d\d \d\d:\d\d:\d\d {re.escape(run.folder)} ", lines[0])
    assert "loss train" in lines[0] and lines[-1].endswith("about 0 s left")
    assert "\r" not in out + err


def test_an_epoch_line_of_a_log_has_its_time_and_the_time_the_run_has_left(make_run):
    """A job's log says when each epoch ended and, from the mean epoch so far, what is left."""
    run = make_run(epochs=8)
    row = {"epoch": 2, "train_total": 12.345678, "test_total": 13.5}
    now = time.mktime((2026, 12, 20, 2, 31, 5, 0, 0, -1))
    assert epoch_line(run, row, 10.0, 20.0, now) == (
        f"2026-12-20 02:31:05 {run.folder} epoch 2/8: loss train 12.35, test 13.5; 10.0 s, "
        "about 60 s left"
    )
    assert epoch_line(run, {**row, "epoch": 8}, 10.0, 80.0, now).endswith("about 0 s left")


@pytest.mark.parametrize(
    ("objective", "hyper", "per_batch"), [("tcvae", (5.0,), True), ("vae", (1.0, 0.0), False)]
)
def test_a_batch_estimate_is_read_on_the_test_split_in_batches_of_the_training_size(
    data_dir, tmp_path, make_run, monkeypatch, objective, hyper, per_batch
):
    """The TC's minibatch-weighted estimate depends on the batch's size: its test value is read
    on training-size batches (and M^2 x D densities at 4,096 rows would cost far more than the
    training); the other objectives' test terms on EVAL_BATCH's."""
    seen, evaluate = [], loop.evaluate_loss

    def recording(*args, **kwargs):
        seen.append(args[4] if len(args) > 4 else kwargs.get("batch_size", EVAL_BATCH))
        return evaluate(*args, **kwargs)

    monkeypatch.setattr("armvae.train.loop.evaluate_loss", recording)
    run = make_run(objective=objective, hyper=hyper, epochs=1)
    files = RunFiles.in_folder(tmp_path / "run")
    files.model.parent.mkdir()
    train(run, load(data_dir), files, config_name="test", progress=False)
    assert seen == [run.batch_size if per_batch else EVAL_BATCH]
