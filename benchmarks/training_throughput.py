"""Benchmark: training throughput per core against the matmul-only ceiling; two jobs side by side.

Prints, measured in this one run on this machine:
  1. the ceiling: samples/s if a training step did nothing but its sgemm calls (forward and
     backward at the model's own layer shapes, batch 256, one thread);
  2. the real training loop (armvae.training.train_epoch, one thread) in samples/s, and its ratio
     to the ceiling (goal: >= 0.65), eager (the default) and compiled (``training.compile``, as
     configs/paper.yaml trains), all three measured in alternation so that they see the same
     machine (its speed drifts by 10 % or more from minute to minute);
  3. two 1-thread (eager) training processes at once against one alone (goal: >= 1.9 x one job).

    python benchmarks/training_throughput.py [--variant 3d] [--seconds 20]
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")  # as Snakemake sets it for a 1-thread job
os.environ.setdefault("MKL_NUM_THREADS", "1")

import torch  # noqa: E402

from armvae.dataset import CHANNELS  # noqa: E402
from armvae.models import TrajectoryAutoencoder  # noqa: E402
from armvae.training import make_optimizer, make_step, train_epoch  # noqa: E402

BATCH, TIMESTEPS = 256, 100
LOOPS = ("eager", "compiled")


def matmul_ops(input_dim: int) -> list[tuple[torch.Tensor, torch.Tensor]]:
    """The step's matmuls, at the shapes of the VAE's own Linear layers: forward y = x W^T,
    backward dW = dy^T x and dx = dy W (none for the first layer, whose input needs no gradient)."""
    layers = [
        m for m in TrajectoryAutoencoder(input_dim).modules() if isinstance(m, torch.nn.Linear)
    ]
    ops = []
    for i, layer in enumerate(layers):
        x, w = (
            torch.randn(BATCH, layer.in_features),
            torch.randn(layer.out_features, layer.in_features),
        )
        dy = torch.randn(BATCH, layer.out_features)
        ops += [(x, w.T), (dy.T, x)] + ([(dy, w)] if i else [])
    return ops


def ceiling_rate(ops, seconds: float) -> float:
    """Samples/s if a step were nothing but ``ops``."""
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        for a, b in ops:
            torch.mm(a, b)
        steps += 1
    return steps * BATCH / (time.perf_counter() - start)


def training_setup(input_dim: int, compile: bool = False):
    """The real training loop (a VAE with beta = gamma = 1) on random data: a callable that runs
    one epoch and returns its samples/s."""
    torch.manual_seed(0)
    x = torch.randn(BATCH * 40, input_dim)
    model = TrajectoryAutoencoder(input_dim)
    step = make_step(model, make_optimizer(model, 1e-3), 1.0, 1.0, compile=compile)

    def epoch() -> float:
        start = time.perf_counter()
        train_epoch(model, step, x, BATCH, torch.randperm(len(x)))
        return len(x) / (time.perf_counter() - start)

    epoch()  # warm-up (and, compiled, the compilation)
    return epoch


def interleaved(input_dim: int, seconds: float) -> dict[str, list[float]]:
    """Alternate one epoch of each training loop with as long a burst of the matmuls alone, so
    that all see the same machine; returns the per-round rates of each."""
    ops = matmul_ops(input_dim)
    loops = {mode: training_setup(input_dim, compile=mode == "compiled") for mode in LOOPS}
    rates, start = {name: [] for name in ("ceiling", *LOOPS)}, time.perf_counter()
    while time.perf_counter() - start < seconds or len(rates["ceiling"]) < 5:
        for mode, epoch in loops.items():
            rates[mode].append(epoch())
        rates["ceiling"].append(ceiling_rate(ops, BATCH * 40 / rates["eager"][-1]))
    return rates


def training_throughput(input_dim: int, seconds: float) -> float:
    epoch, rates, start = training_setup(input_dim), [], time.perf_counter()
    while time.perf_counter() - start < seconds:
        rates.append(epoch())
    return statistics.median(rates)


def side_by_side(variant: str, seconds: float, jobs: int) -> float:
    """Total samples/s of ``jobs`` 1-thread training processes started together."""
    cmd = [sys.executable, __file__, "--variant", variant, "--seconds", str(seconds), "--worker"]
    procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True) for _ in range(jobs)]
    return sum(json.loads(p.communicate()[0])["samples_per_second"] for p in procs)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--variant", choices=sorted(CHANNELS), default="3d")
    parser.add_argument("--seconds", type=float, default=20.0, help="per measurement")
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    torch.set_num_threads(1)
    input_dim = TIMESTEPS * len(CHANNELS[args.variant])
    if args.worker:
        print(json.dumps({"samples_per_second": training_throughput(input_dim, args.seconds)}))
        return

    start = time.perf_counter()
    rates = interleaved(input_dim, 2 * args.seconds)
    minutes = (time.perf_counter() - start) / 60
    one = side_by_side(args.variant, args.seconds, 1)
    two = side_by_side(args.variant, args.seconds, 2)
    ceiling = statistics.median(rates["ceiling"])
    print(
        f"{args.variant} (input {input_dim}), batch {BATCH}, torch {torch.__version__}; medians of "
        f"{len(rates['ceiling'])} interleaved rounds ({minutes:.1f} min with the compilation)"
    )
    print(f"matmul-only ceiling, 1 thread   {ceiling:9,.0f} samples/s")
    for mode in LOOPS:
        ratios = [t / c for t, c in zip(rates[mode], rates["ceiling"], strict=True)]
        print(
            f"training loop, {mode:8s} 1 thr {statistics.median(rates[mode]):9,.0f} samples/s  = "
            f"{statistics.median(ratios):.2f} x ceiling (rounds {min(ratios):.2f} to "
            f"{max(ratios):.2f}; goal >= 0.65)"
        )
    print(f"one 1-thread job alone          {one:9,.0f} samples/s")
    print(
        f"two 1-thread jobs side by side  {two:9,.0f} samples/s  = {two / one:.2f} x one job"
        " (goal >= 1.9)"
    )


if __name__ == "__main__":
    main()
