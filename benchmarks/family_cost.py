"""Benchmark: what a training epoch of each family's objective costs beside the VAE's, and what
the field's families add to the default study's training.

Trains, in this one run on this machine, one epoch of each objective of config.yaml's families at
its first configuration (the AE besides), round by round so that every objective sees the same
machine, on a dataset of the default scale generated for the run (one thread, fp32, batch 256).
Prints each objective's median seconds per epoch and its ratio to the VAE's, then the training
seconds the default grid's runs of the field's families add to those of the paper's (each run's
epochs at its objective's measured seconds; evaluation and the notebooks, alike per run, are not
in it), and last one line: ``field_adds=<x>``.

    python benchmarks/family_cost.py [--rounds 3] [--record]

``--record`` appends these figures to docs/measurements.csv (armvae.records.measurements).
"""

import argparse
import os
import statistics
import tempfile
import time
from collections import Counter
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")  # as Snakemake sets it for a 1-thread job

import torch  # noqa: E402

from armvae.config import load_config  # noqa: E402
from armvae.data.dataset import DatasetSpec, flat_normalised, generate, load  # noqa: E402
from armvae.families import FAMILIES, OBJECTIVES, family, grid_points  # noqa: E402
from armvae.model.autoencoder import Loss, TrajectoryAutoencoder  # noqa: E402
from armvae.study import expand_runs  # noqa: E402
from armvae.train.loop import make_optimizer, make_step, train_epoch  # noqa: E402

PAPER = {f.objective.prefix for f in FAMILIES if f.paper}  # the paper's objectives: ae, vae


def first_points(config: dict) -> dict[str, tuple[float, ...]]:
    """Each objective of the config's families at its first configuration, the AE besides."""
    points = {"ae": ()}
    for name, grid in config["families"].items():
        objective = family(name).objective
        points.setdefault(objective.prefix, grid_points(objective, grid)[0])
    return points


def epoch_seconds(prefix: str, hyper: tuple[float, ...], x: torch.Tensor, config: dict) -> float:
    """One epoch of the objective at ``hyper`` on ``x``, as the training loop runs it."""
    torch.manual_seed(0)
    objective = OBJECTIVES[prefix]
    model = TrajectoryAutoencoder(
        x.shape[1], config["model"]["latent_dim"], config["model"]["hidden"], objective.variational
    )
    step = make_step(model, make_optimizer(model, 1e-3), Loss(objective, hyper))
    order = torch.randperm(len(x))
    start = time.perf_counter()
    train_epoch(model, step, x, config["training"]["batch_size"], order)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3, help="epochs of each objective")
    parser.add_argument("--record", action="store_true", help="append to docs/measurements.csv")
    args = parser.parse_args()
    torch.set_num_threads(1)
    config = load_config()
    d = config["dataset"]
    shape = (d["n_trajectories"], d["train_fraction"], d["timesteps"], tuple(d["link_lengths"]))
    spec = DatasetSpec("2d", *shape, d["seed"])
    with tempfile.TemporaryDirectory() as folder:
        generate(Path(folder) / "2d", spec, config_name="benchmark")
        data = load(Path(folder) / "2d", mmap=False)
        normalisation = data.normalisation(config["training"]["normalisation"])
        x = torch.from_numpy(flat_normalised(data, "train", normalisation))
    points = first_points(config)
    seconds: dict[str, list[float]] = {p: [] for p in points}
    for _ in range(args.rounds):
        for prefix, hyper in points.items():
            seconds[prefix].append(epoch_seconds(prefix, hyper, x, config))
    median = {p: statistics.median(s) for p, s in seconds.items()}
    for prefix, value in median.items():
        print(f"{prefix:8} {value:6.2f} s per epoch = {value / median['vae']:.2f} x the VAE's")
    runs = Counter(run.objective for run in expand_runs(config))
    paper = sum(n * median[p] for p, n in runs.items() if p in PAPER)
    field = sum(n * median[p] for p, n in runs.items() if p not in PAPER)
    print(f"the default grid's runs: {dict(runs)}")
    print(f"field_adds={field / paper:.3f}")
    if args.record:
        from armvae.records.measurements import record_all

        note = f"{args.rounds} rounds, one epoch each, 1 thread, fp32"
        figures = [
            (f"{p}: seconds per training epoch, median", round(v, 2), "s", note)
            for p, v in median.items()
        ]
        what = "the field's families: training seconds over the paper's, default grid"
        figures.append((what, round(field / paper, 3), "x", note))
        record_all("family cost", "python benchmarks/family_cost.py", figures)


if __name__ == "__main__":
    main()
