"""Training one run (docs/method.md §5): an in-memory loop with a seeded permutation per epoch.

The whole training split is normalised into one tensor and batches are gathered from a seeded
permutation each epoch (no per-sample DataLoader). After every epoch history.csv gains its row
and a resume checkpoint is saved, each atomically; a killed job started again continues from it
and ends with the same weights as an uninterrupted run. A non-finite loss ends the run cleanly
with status ``diverged``. The files' formats are armvae.model.checkpoint's.
"""

import csv
import math
import sys
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path

import torch
from tqdm import tqdm

from ..clock import duration, stamp
from ..data.dataset import EVAL_BATCH, Dataset, chunked, flat_normalised
from ..files import replacing, write_json
from ..layout import RunFiles
from ..model.autoencoder import Loss, TrajectoryAutoencoder
from ..model.checkpoint import (
    Weights,
    cpu_copy,
    exclusive,
    load_resume,
    model_record,
    restore,
    save_checkpoint,
    save_resume,
)
from ..recovery import snakemake_gone
from ..study import Run
from .optim import FusedAdam
from .precision import autocast, fp32_terms, pick_device, resolve_precision

Step = Callable[[torch.Tensor], torch.Tensor]  # one optimisation step: a batch -> its loss terms


def make_optimizer(model: torch.nn.Module, learning_rate: float) -> FusedAdam:
    """Adam as one fused kernel over all parameters (armvae.train.optim)."""
    return FusedAdam(model.parameters(), learning_rate)


def model_kwargs(run: Run, input_dim: int) -> dict:
    return {
        "input_dim": input_dim,
        "latent_dim": run.latent_dim,
        "hidden": list(run.hidden),
        "variational": run.variational,
    }


def loss_of(run: Run) -> Loss:
    """The run's loss: its family's objective at its hyper-parameters and training choices."""
    return Loss(run.loss, run.hyper, run.reconstruction, run.decov_on, run.reconstruction_weight)


def history_columns(loss: Loss) -> list[str]:
    """history.csv's columns: the epoch, each loss term on train and test, cumulative seconds."""
    return ["epoch", *(f"{s}_{t}" for s in ("train", "test") for t in loss.terms), "seconds"]


def make_step(
    model: TrajectoryAutoencoder,
    optimizer: FusedAdam,
    loss: Loss,
    compile: bool = False,
    precision: str = "fp32",
) -> Step:
    """One optimisation step on a batch, returning its loss terms (in ``loss.terms`` order).

    In ``precision`` bf16 the forward pass runs under autocast (its matrix products in bf16); the
    weights, their gradients and the optimizer stay fp32, and the loss is reduced in fp32.

    With ``compile`` the forward pass, the loss and their backward go through ``torch.compile``:
    that costs about half a minute per job, and pays back where training runs for hours (the
    paper scale), as fused kernels save ~7 % of every step.
    """

    device = next(model.parameters()).device

    def terms_of(batch: torch.Tensor) -> torch.Tensor:
        with autocast(device, precision):
            out = model(batch)
        return fp32_terms(batch, out, loss)

    forward: Step = torch.compile(terms_of) if compile else terms_of

    def step(batch: torch.Tensor) -> torch.Tensor:
        terms = forward(batch)
        optimizer.zero_grad()
        terms[0].backward()
        optimizer.step()
        return terms.detach()

    return step


def train_epoch(
    model: torch.nn.Module, step: Step, x: torch.Tensor, batch_size: int, order: torch.Tensor
) -> torch.Tensor:
    """One pass of ``step`` over ``x`` in the given order (the last partial batch is dropped, so
    BatchNorm never sees a tiny batch); returns the mean of each loss term."""
    model.train()
    n_batches = len(x) // batch_size
    sums = torch.zeros((), device=x.device)  # the terms' sums, once the first batch is added
    for i in range(n_batches):
        sums = sums + step(torch.index_select(x, 0, order[i * batch_size : (i + 1) * batch_size]))
    return sums / n_batches


@torch.no_grad()
def evaluate_loss(
    model: torch.nn.Module,
    x: torch.Tensor,
    loss: Loss,
    precision: str = "fp32",
    batch_size: int = EVAL_BATCH,
) -> torch.Tensor:
    """Mean loss terms over ``x`` in eval mode (BatchNorm running statistics), z still sampled,
    in the precision the model trains in, over batches of ``batch_size`` rows."""
    model.eval()
    sums = torch.zeros(len(loss.terms), device=x.device)
    for batch in chunked(x, batch_size):
        with autocast(x.device, precision):
            out = model(batch)
        sums += fp32_terms(batch, out, loss) * len(batch)
    return sums / len(x)


def resume_identity(run: Run, data: Dataset, device: torch.device, precision: str) -> dict:
    """What a resume checkpoint must match to be continued: the run, the dataset it trains on
    (everything that determines the dataset's bytes), the optimizer whose state it holds, and
    the precision and device it trained in (``precision: auto`` resolves per machine: a run
    started where bf16 is fast and resumed where it is not starts again rather than mix)."""
    return {
        "run": run.params(),
        "dataset": asdict(data.spec),
        "optimizer": FusedAdam.__name__,
        "precision": f"{precision} on {device.type}",
    }


@dataclass
class Setup:
    """A run ready to train: its seeded model, optimizer, loss, step and batch-order generator."""

    model: TrajectoryAutoencoder
    optimizer: FusedAdam
    loss: Loss
    precision: str  # resolved: "bf16" or "fp32"
    step: Step
    order_rng: torch.Generator


def set_up(run: Run, input_dim: int, device: torch.device) -> Setup:
    """The run's model and optimizer, seeded: the same run gets the same weights and draws."""
    loss = loss_of(run)
    torch.manual_seed(run.seed)  # initial weights and the reparameterisation noise
    order_rng = torch.Generator().manual_seed(run.seed)  # the batch order of every epoch
    model = TrajectoryAutoencoder(**model_kwargs(run, input_dim)).to(device)
    optimizer = make_optimizer(model, run.learning_rate)
    precision = resolve_precision(run.precision, device)
    step = make_step(model, optimizer, loss, compile=run.compile, precision=precision)
    return Setup(model, optimizer, loss, precision, step, order_rng)


@dataclass
class Record:
    """What a run has done so far: what its resume checkpoint holds besides the weights, and
    how its training ended."""

    history: list[dict] = field(default_factory=list)  # history.csv's rows
    next_epoch: int = 1
    seconds: float = 0.0  # in the training loop, summed over every process that trained it
    snapshots: dict[int, Weights] = field(default_factory=dict)
    status: str = "completed"
    diverged_epoch: int | None = None


def resumed(path: Path, identity: dict, setup: Setup, folder: str) -> Record:
    """The record of the resume checkpoint of this run, its state loaded into ``setup``; a fresh
    record where there is none to continue."""
    state = load_resume(path, identity)
    if state is None:
        return Record()
    history, next_epoch, seconds, snapshots = restore(
        state, setup.model, setup.optimizer, setup.order_rng
    )
    print(f"resuming {folder} after epoch {state['epoch']}")
    return Record(history, next_epoch, seconds, snapshots)


def history_row(
    epoch: int, loss: Loss, train_terms: torch.Tensor, test_terms: torch.Tensor, seconds: float
) -> dict:
    """One epoch's line of history.csv (``history_columns``)."""
    values = [epoch, *train_terms.tolist(), *test_terms.tolist(), seconds]
    return dict(zip(history_columns(loss), values, strict=True))


def train_epochs(
    run: Run,
    setup: Setup,
    data: tuple[torch.Tensor, torch.Tensor],
    record: Record,
    files: RunFiles,
    identity: dict,
    progress: bool,
) -> None:
    """Train the epochs ``record`` has still to do on (train, test) ``data``, adding each to it
    and saving the resume checkpoint after it; a non-finite loss ends the run as diverged.
    Progress is a bar on a terminal and one line per epoch elsewhere (a job's log)."""
    x_train, x_test = data
    on_terminal = progress and sys.stderr.isatty()
    bar = tqdm(
        range(record.next_epoch, run.epochs + 1),
        initial=record.next_epoch - 1,
        total=run.epochs,
        desc=run.folder,
        unit="epoch",
        disable=not on_terminal,
        mininterval=2.0,
        ascii=True,
    )
    # an objective whose terms are estimates over a batch reads the test split on batches of
    # the training's size, so that its test terms estimate what its training terms do
    test_batch = run.batch_size if setup.loss.objective.estimated_per_batch else EVAL_BATCH
    for epoch in bar:
        start = time.perf_counter()
        order = torch.randperm(len(x_train), generator=setup.order_rng).to(x_train.device)
        train_terms = train_epoch(setup.model, setup.step, x_train, run.batch_size, order)
        test_terms = evaluate_loss(setup.model, x_test, setup.loss, setup.precision, test_batch)
        seconds = time.perf_counter() - start
        record.seconds += seconds
        row = history_row(epoch, setup.loss, train_terms, test_terms, record.seconds)
        if not all(math.isfinite(v) for v in row.values()):
            record.status, record.diverged_epoch = "diverged", epoch
            print(f"diverged at epoch {epoch}: non-finite loss {row}")
            break
        record.history.append(row)
        bar.set_postfix(train=f"{row['train_total']:.4g}", test=f"{row['test_total']:.4g}")
        if progress and not on_terminal:
            print(epoch_line(run, row, seconds, record.seconds), flush=True)
        if epoch in run.snapshots:
            record.snapshots[epoch] = cpu_copy(setup.model.state_dict())
        save_resume(
            files.resume,
            identity,
            epoch,
            setup.model,
            setup.optimizer,
            setup.order_rng,
            record.history,
            record.seconds,
            record.snapshots,
        )
        # after the checkpoint that holds it: a history.csv is never ahead of what can resume
        write_history(record.history, files.history, setup.loss)  # a long run can be watched
    bar.close()


def epoch_line(run: Run, row: dict, seconds: float, total: float, now: float | None = None) -> str:
    """An epoch as one line of a job's log: when it ended, its losses, how long it took and,
    from the mean of the ``total`` seconds of the epochs so far, the time the run has left."""
    epoch = row["epoch"]
    left = total / epoch * (run.epochs - epoch)
    return (
        f"{stamp(now)} {run.folder} epoch {epoch}/{run.epochs}: loss train "
        f"{row['train_total']:.4g}, test {row['test_total']:.4g}; {seconds:.1f} s, "
        f"about {duration(left)} left"
    )


def summary_of(
    run: Run,
    record: Record,
    config_name: str,
    device: torch.device,
    precision: str,
    threads: int,
    per_epoch: int,
) -> dict:
    """run.json: how the run ended, where and how fast it trained (``per_epoch`` samples an
    epoch), its last losses."""
    n_trained = len(record.history) * per_epoch
    seconds = record.seconds
    return {
        "config": config_name,
        "run": run.params(),
        "status": record.status,
        "diverged_epoch": record.diverged_epoch,
        "epochs_completed": len(record.history),
        "device": device.type,
        "precision": precision,
        "threads": threads,
        "train_seconds": seconds,
        "samples_per_second": n_trained / seconds if seconds else None,
        "final": record.history[-1] if record.history else None,
    }


def train(
    run: Run,
    data: Dataset,
    files: RunFiles,
    *,
    config_name: str,
    threads: int = 1,
    device: torch.device | None = None,
    progress: bool = True,
) -> dict:
    """Train one run and write its model, history and summary files; return the summary.

    One process at a time: a second one for the same run (say, a job left running by a killed
    Snakemake) is refused while the first holds the run's lock. The resume checkpoint goes
    when the run is done, unless the Snakemake that started this job is gone by then
    (armvae.recovery): the job it never saw end, run again, resumes after the last epoch.
    """
    with exclusive(files.lock, run.folder):
        summary = _train(run, data, files, config_name, threads, device or pick_device(), progress)
        if summary["status"] == "completed" and snakemake_gone():
            print(f"kept {files.resume}: the Snakemake that started this job is gone")
        else:
            files.resume.unlink(missing_ok=True)
        return summary


def _train(
    run: Run,
    data: Dataset,
    files: RunFiles,
    config_name: str,
    threads: int,
    device: torch.device,
    progress: bool,
) -> dict:
    """``train``'s work, once its process holds the run's lock."""
    torch.set_num_threads(threads)
    normalisation = data.normalisation(run.normalisation)
    x_train, x_test = (
        torch.from_numpy(flat_normalised(data, split, normalisation)).to(device)
        for split in ("train", "test")
    )
    setup = set_up(run, x_train.shape[1], device)
    identity = resume_identity(run, data, device, setup.precision)
    record = resumed(files.resume, identity, setup, run.folder)
    train_epochs(run, setup, (x_train, x_test), record, files, identity, progress)
    # a diverged run keeps the weights of its last finite epoch (None if it never had one)
    if record.status == "diverged":
        last_good = load_resume(files.resume, identity)
        weights = None if last_good is None else last_good["model"]
    else:
        weights = setup.model.state_dict()
    per_epoch = (len(x_train) // run.batch_size) * run.batch_size
    summary = summary_of(run, record, config_name, device, setup.precision, threads, per_epoch)
    kwargs = model_kwargs(run, x_train.shape[1])
    checkpoint = model_record(summary, kwargs, weights, record.snapshots, data.meta, normalisation)
    write_outputs(files, checkpoint, record.history, summary, setup.loss)
    return summary


def write_history(history: list[dict], path: Path, loss: Loss) -> None:
    """history.csv, a row per epoch so far, replaced whole: a reader never sees half a row."""
    with replacing(path) as tmp, open(tmp, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=history_columns(loss), lineterminator="\n")
        writer.writeheader()
        writer.writerows(history)


def write_outputs(
    files: RunFiles, checkpoint: dict, history: list[dict], summary: dict, loss: Loss
) -> None:
    """Write the history and summary, then the model, each under a temporary name until it is
    complete: ``model.pt``, renamed last, says that the run's outputs are all there."""
    with replacing(files.model) as model_tmp:
        save_checkpoint(checkpoint, model_tmp)
        write_history(history, files.history, loss)
        write_json(summary, files.summary)
