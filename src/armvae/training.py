"""Training one run (docs/method.md §5): an in-memory loop with a seeded permutation per epoch.

The whole training split is normalised into one tensor and batches are gathered from a seeded
permutation each epoch (no per-sample DataLoader). After every epoch history.csv gains its row
and a resume checkpoint is saved, each atomically; a killed job started again continues from it
and ends with the same weights as an uninterrupted run. A non-finite loss ends the run cleanly
with status ``diverged``.
"""

import contextlib
import copy
import csv
import fcntl
import math
import os
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from .dataset import Dataset, Normalisation
from .files import free_space, replacing, write_json
from .layout import TERMS, RunFiles
from .models import Objective, Output, TrajectoryAutoencoder, loss_terms
from .optim import FusedAdam
from .study import Run

EVAL_BATCH = 4096  # rows per forward pass outside training: bounds memory on large splits
# What model.pt keeps of the dataset's metadata: enough to map decodings back to physical units
DATASET_KEYS = ("config", "variant", "channels", "units", "timesteps", "link_lengths", "seed",
                "n_trajectories", "mean", "std")  # fmt: skip


def chunked(x, size: int = EVAL_BATCH):
    """Consecutive row slices of ``x`` of at most ``size`` rows."""
    return (x[start : start + size] for start in range(0, len(x), size))


def pick_device() -> torch.device:
    return torch.device("cuda" if torch.cuda.is_available() else "cpu")


def fast_bf16(device: torch.device) -> bool:
    """Whether ``device`` computes bf16 matrix products fast: a CPU with AMX or AVX512-BF16
    (elsewhere oneDNN only emulates bf16, slower than fp32), or a CUDA device that computes bf16
    natively (compute capability 8 or more; older GPUs emulate it)."""
    if device.type == "cuda":
        return torch.cuda.is_bf16_supported(including_emulation=False)
    return torch.cpu._is_amx_tile_supported() or torch.cpu._is_avx512_bf16_supported()


def resolve_precision(precision: str, device: torch.device) -> str:
    """The precision a run trains in on ``device``: ``auto`` is bf16 where it is fast, else fp32."""
    if precision == "auto":
        return "bf16" if fast_bf16(device) else "fp32"
    return precision


def autocast(device: torch.device, precision: str):
    """The context of a forward pass: bf16 autocast, or nothing for fp32."""
    return torch.autocast(device.type, dtype=torch.bfloat16, enabled=precision == "bf16")


def fp32_terms(batch: torch.Tensor, out: Output, objective: Objective) -> torch.Tensor:
    """The loss terms (``TERMS`` order) reduced in fp32, whatever precision the forward pass ran
    in: squared errors, KL and the DeCov covariance all accumulate in fp32."""
    out = Output(*(None if t is None else t.float() for t in out))
    terms = loss_terms(batch, out, objective)
    return torch.stack([terms[t] for t in TERMS])


def make_optimizer(model: torch.nn.Module, learning_rate: float) -> FusedAdam:
    """Adam as one fused kernel over all parameters (armvae.optim)."""
    return FusedAdam(model.parameters(), learning_rate)


def model_kwargs(run: Run, input_dim: int) -> dict:
    return {
        "input_dim": input_dim,
        "latent_dim": run.latent_dim,
        "hidden": list(run.hidden),
        "variational": run.variational,
    }


def objective(run: Run) -> Objective:
    """The run's loss; the AE trains on reconstruction alone (beta = gamma = 0)."""
    weights = {"beta": run.beta, "gamma": run.gamma} if run.variational else {}
    return Objective(**weights, reconstruction=run.reconstruction, decov_on=run.decov_on)


def flat_normalised(
    data: Dataset, split: str, normalisation: Normalisation, device: torch.device, rows=None
) -> torch.Tensor:
    """One split (or the given rows of it) as a (n, T*D) float32 tensor of normalised values, in
    memory on ``device``."""
    array = getattr(data, split)
    x = np.array(array if rows is None else array[rows], dtype=np.float32)  # the one copy
    x -= normalisation.offset
    x /= normalisation.scale
    return torch.from_numpy(x.reshape(len(x), -1)).to(device)


def make_step(model, optimizer, loss: Objective, compile: bool = False, precision: str = "fp32"):
    """One optimisation step on a batch, returning its loss terms (in ``TERMS`` order).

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

    if compile:
        terms_of = torch.compile(terms_of)

    def step(batch: torch.Tensor) -> torch.Tensor:
        terms = terms_of(batch)
        optimizer.zero_grad()
        terms[0].backward()
        optimizer.step()
        return terms.detach()

    return step


def train_epoch(model, step, x: torch.Tensor, batch_size: int, order: torch.Tensor) -> torch.Tensor:
    """One pass of ``step`` over ``x`` in the given order (the last partial batch is dropped, so
    BatchNorm never sees a tiny batch); returns the mean of each loss term."""
    model.train()
    n_batches = len(x) // batch_size
    sums = torch.zeros(len(TERMS), device=x.device)
    for i in range(n_batches):
        sums += step(torch.index_select(x, 0, order[i * batch_size : (i + 1) * batch_size]))
    return sums / n_batches


@torch.no_grad()
def evaluate_loss(model, x: torch.Tensor, loss: Objective, precision: str = "fp32") -> torch.Tensor:
    """Mean loss terms over ``x`` in eval mode (BatchNorm running statistics), z still sampled,
    in the precision the model trains in."""
    model.eval()
    sums = torch.zeros(len(TERMS), device=x.device)
    for batch in chunked(x):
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


def load_resume(path: Path, identity: dict) -> dict | None:
    """The resume checkpoint of this exact run and dataset, or None (missing, unreadable, or
    another run's or dataset's: it only costs the epochs it held)."""
    if not path.is_file():
        return None
    try:
        state = torch.load(path, map_location="cpu", weights_only=False)
    except Exception as err:
        print(f"ignoring unreadable resume checkpoint {path}: {err}")
        return None
    held = state.get("identity") or {}
    for part in identity:
        if held.get(part) != identity[part]:
            print(f"ignoring resume checkpoint {path}: it belongs to another {part} "
                  f"({held.get(part)}, not {identity[part]})")  # fmt: skip
            return None
    return state


def save_checkpoint(obj, path: Path) -> None:
    """torch.save, whose failure to write (a full disk) is an OSError like any other write's."""
    try:
        torch.save(obj, path)
    except RuntimeError as err:
        raise OSError(f"cannot write {path} ({free_space(path)} free on its disk): {err}") from err


def save_resume(
    path: Path,
    identity: dict,
    epoch: int,
    model,
    optimizer,
    order_rng,
    history: list,
    seconds: float,
    snapshots: dict,
) -> None:
    """Everything needed to continue after ``epoch`` exactly as if never stopped."""
    cuda = next(model.parameters()).is_cuda
    with replacing(path) as tmp:
        save_checkpoint(
            {
                "identity": identity,
                "epoch": epoch,
                "model": model.state_dict(),
                "optimizer": optimizer.state_dict(),
                "order_rng": order_rng.get_state(),
                "torch_rng": torch.get_rng_state(),
                "cuda_rng": torch.cuda.get_rng_state() if cuda else None,
                "history": history,
                "seconds": seconds,
                "snapshots": snapshots,
            },
            tmp,
        )


def restore(state: dict, model, optimizer, order_rng) -> tuple[list, int, float, dict]:
    """Load a resume checkpoint into the run; return its history, next epoch, seconds and
    snapshots."""
    model.load_state_dict(state["model"])
    optimizer.load_state_dict(state["optimizer"])
    order_rng.set_state(state["order_rng"])
    torch.set_rng_state(state["torch_rng"])
    if state["cuda_rng"] is not None:
        torch.cuda.set_rng_state(state["cuda_rng"])
    return state["history"], state["epoch"] + 1, state["seconds"], state["snapshots"]


@contextlib.contextmanager
def exclusive(lock: Path, what: str):
    """Hold ``lock`` (an flock, which ends with its process however it ends) while training
    ``what``; refuse, naming the holder, if another process holds it."""
    lock.parent.mkdir(parents=True, exist_ok=True)
    with open(lock, "a+") as handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            handle.seek(0)
            raise RuntimeError(
                f"{what} is being trained by process {handle.read().strip() or '?'}, which holds "
                f"{lock}: let it finish or stop it, then run again"
            ) from None
        handle.truncate(0)
        handle.write(f"{os.getpid()}\n")
        handle.flush()
        try:
            yield
        finally:
            lock.unlink(missing_ok=True)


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
    Snakemake) is refused while the first holds the run's lock.
    """
    with exclusive(files.lock, run.folder):
        return _train(run, data, files, config_name, threads, device or pick_device(), progress)


def history_row(epoch: int, train_terms, test_terms, seconds: float) -> dict:
    """One epoch's line of history.csv: every loss term on train and test, cumulative seconds."""
    return {
        "epoch": epoch,
        **{f"train_{t}": v for t, v in zip(TERMS, train_terms.tolist(), strict=True)},
        **{f"test_{t}": v for t, v in zip(TERMS, test_terms.tolist(), strict=True)},
        "seconds": seconds,
    }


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
        flat_normalised(data, split, normalisation, device) for split in ("train", "test")
    )
    loss = objective(run)

    torch.manual_seed(run.seed)  # initial weights and the reparameterisation noise
    order_rng = torch.Generator().manual_seed(run.seed)  # the batch order of every epoch
    model = TrajectoryAutoencoder(**model_kwargs(run, x_train.shape[1])).to(device)
    optimizer = make_optimizer(model, run.learning_rate)
    precision = resolve_precision(run.precision, device)
    step = make_step(model, optimizer, loss, compile=run.compile, precision=precision)
    history, first_epoch, seconds, snapshots = [], 1, 0.0, {}

    identity = resume_identity(run, data, device, precision)
    state = load_resume(files.resume, identity)
    if state is not None:
        history, first_epoch, seconds, snapshots = restore(state, model, optimizer, order_rng)
        print(f"resuming {run.folder} after epoch {state['epoch']}")

    status, diverged_epoch = "completed", None
    bar = tqdm(
        range(first_epoch, run.epochs + 1),
        initial=first_epoch - 1,
        total=run.epochs,
        desc=run.folder,
        unit="epoch",
        disable=not progress,
        mininterval=2.0,
        ascii=True,
    )
    for epoch in bar:
        start = time.perf_counter()
        order = torch.randperm(len(x_train), generator=order_rng).to(device)
        train_terms = train_epoch(model, step, x_train, run.batch_size, order)
        test_terms = evaluate_loss(model, x_test, loss, precision)
        seconds += time.perf_counter() - start
        row = history_row(epoch, train_terms, test_terms, seconds)
        if not all(math.isfinite(v) for v in row.values()):
            status, diverged_epoch = "diverged", epoch
            print(f"diverged at epoch {epoch}: non-finite loss {row}")
            break
        history.append(row)
        bar.set_postfix(train=f"{row['train_total']:.4g}", test=f"{row['test_total']:.4g}")
        if epoch in run.snapshots:
            snapshots[epoch] = cpu_copy(model.state_dict())
        save_resume(
            files.resume, identity, epoch, model, optimizer, order_rng, history, seconds, snapshots
        )
        # after the checkpoint that holds it: a history.csv is never ahead of what can resume
        write_history(history, files.history)  # so that a long run can be watched
    bar.close()
    # a diverged run keeps the weights of its last finite epoch (None if it never had one)
    last_good = (
        load_resume(files.resume, identity)
        if status == "diverged"
        else {"model": model.state_dict()}
    )

    n_trained = len(history) * (len(x_train) // run.batch_size) * run.batch_size
    summary = {
        "config": config_name,
        "run": run.params(),
        "status": status,
        "diverged_epoch": diverged_epoch,
        "epochs_completed": len(history),
        "device": device.type,
        "precision": precision,
        "threads": threads,
        "train_seconds": seconds,
        "samples_per_second": n_trained / seconds if seconds else None,
        "final": history[-1] if history else None,
    }
    checkpoint = {
        **summary,
        "model_kwargs": model_kwargs(run, x_train.shape[1]),
        "state_dict": None if last_good is None else cpu_copy(last_good["model"]),
        "snapshots": snapshots,  # epoch -> weights (training.snapshots), epochs reached only
        "dataset": {k: data.meta[k] for k in DATASET_KEYS},
        # what the model reads and writes: (x - offset) / scale of metres and radians
        "normalisation": {
            "offset": normalisation.offset.tolist(),
            "scale": normalisation.scale.tolist(),
        },  # fmt: skip
    }
    write_outputs(files, checkpoint, history, summary)
    files.resume.unlink(missing_ok=True)
    return summary


def cpu_copy(state_dict: dict) -> dict:
    """Weights as they are now, on the CPU (a copy that later steps do not change)."""
    return {k: v.detach().to("cpu", copy=True) for k, v in state_dict.items()}


HISTORY_COLUMNS = ("epoch", *(f"{s}_{t}" for s in ("train", "test") for t in TERMS), "seconds")


def write_history(history: list, path: Path) -> None:
    """history.csv, a row per epoch so far, replaced whole: a reader never sees half a row."""
    with replacing(path) as tmp, open(tmp, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=HISTORY_COLUMNS, lineterminator="\n")
        writer.writeheader()
        writer.writerows(history)


def write_outputs(files: RunFiles, checkpoint: dict, history: list, summary: dict) -> None:
    """Write the history and summary, then the model, each under a temporary name until it is
    complete: ``model.pt``, renamed last, says that the run's outputs are all there."""
    with replacing(files.model) as model_tmp:
        save_checkpoint(checkpoint, model_tmp)
        write_history(history, files.history)
        write_json(summary, files.summary)


@dataclass(frozen=True)
class Trained:
    """A trained run as its model.pt holds it."""

    model: TrajectoryAutoencoder | None  # eval mode, on the CPU; None if it diverged at once
    run: Run
    config: str  # the name of the config that trained it
    status: str  # "completed" or "diverged"
    precision: str  # what the training step computed in: "bf16" or "fp32"
    epochs_completed: int
    diverged_epoch: int | None
    dataset: dict  # the dataset's metadata (DATASET_KEYS)
    normalisation: Normalisation  # the map from metres and radians to what the model reads
    snapshots: dict  # epoch -> the weights at its end (training.snapshots)

    def model_at(self, epoch: int) -> TrajectoryAutoencoder:
        """The model as it was at the end of ``epoch``: a snapshot, or the final model."""
        if epoch == self.epochs_completed and self.model is not None:
            return self.model
        if epoch not in self.snapshots:
            raise KeyError(f"{self.run.folder} kept no weights of epoch {epoch}")
        model = copy.deepcopy(self.model)
        model.load_state_dict(self.snapshots[epoch])
        return model.eval()


def load_trained(path) -> Trained:
    """The trained run in ``path``; the model is None if the run diverged before its first
    epoch finished."""
    try:
        checkpoint = torch.load(path, map_location="cpu", weights_only=False)
        model = None
        if checkpoint["state_dict"] is not None:
            model = TrajectoryAutoencoder(**checkpoint["model_kwargs"])
            model.load_state_dict(checkpoint["state_dict"])
            model.eval()
        trained = Trained(
            model,
            Run.from_params(checkpoint["run"]),
            **{
                k: checkpoint[k]
                for k in ("config", "status", "precision", "epochs_completed", "diverged_epoch")
            },
            dataset=checkpoint["dataset"],
            normalisation=Normalisation(
                *(
                    np.asarray(checkpoint["normalisation"][k], dtype=np.float32)
                    for k in ("offset", "scale")
                )
            ),  # fmt: skip
            snapshots=checkpoint["snapshots"],
        )
    except Exception as err:
        raise ValueError(
            f"{path} is not a readable model checkpoint of this version of armvae "
            f"({type(err).__name__}: {err}); re-train it: `snakemake --cores 2 --forcerun {path}`"
            ", with the --configfile of its scale (configs/<scale>.yaml) unless it is the default"
        ) from err
    return trained
