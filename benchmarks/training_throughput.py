"""Benchmark: training throughput per core against the matmul-only ceilings; two jobs side by side.

Prints, measured in this one run on this machine, every figure in alternation round by round so
that all see the same machine (its speed drifts by 10 % or more from minute to minute):
  1. the ceilings: samples/s if a training step did nothing but its matrix products (forward and
     backward at the model's own layer shapes, batch 256, one thread), in fp32 and in bf16;
  2. the real training loop (armvae.train.loop.train_epoch, one thread) in samples/s: eager fp32,
     eager bf16 (``training.precision: bf16``, what ``auto`` picks on a CPU with AMX or
     AVX512-BF16) and compiled bf16 (``training.compile``), each against both ceilings;
  3. two 1-thread training processes of the default loop (``precision: auto``) at once against
     one alone;
and last one line: ``step_vs_ceiling=<y> precision=<fp32|bf16> two_jobs=<z>``, the default
loop (eager, the precision that ``auto`` picks here) against the ceiling of that precision, and
two jobs against one.

    python benchmarks/training_throughput.py [--variant 3d] [--seconds 20] [--record]

``--record`` appends these figures to docs/measurements.csv (armvae.records.measurements).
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

from armvae.data.dataset import CHANNELS  # noqa: E402
from armvae.families import VAE  # noqa: E402
from armvae.model.autoencoder import Loss, TrajectoryAutoencoder  # noqa: E402
from armvae.train.loop import make_optimizer, make_step, train_epoch  # noqa: E402
from armvae.train.precision import resolve_precision  # noqa: E402

BATCH, TIMESTEPS = 256, 100
PRECISIONS = {"fp32": torch.float32, "bf16": torch.bfloat16}
LOOPS = {
    "eager fp32": (False, "fp32"),
    "eager bf16": (False, "bf16"),
    "compiled bf16": (True, "bf16"),
}
DEFAULT = resolve_precision("auto", torch.device("cpu"))  # the default loop's precision here


def matmul_ops(input_dim: int, dtype: torch.dtype) -> list[tuple[torch.Tensor, torch.Tensor]]:
    """The step's matmuls, at the shapes of the VAE's own Linear layers: forward y = x W^T,
    backward dW = dy^T x and dx = dy W (none for the first layer, whose input needs no gradient)."""
    layers = [
        m for m in TrajectoryAutoencoder(input_dim).modules() if isinstance(m, torch.nn.Linear)
    ]
    ops = []
    for i, layer in enumerate(layers):
        x = torch.randn(BATCH, layer.in_features, dtype=dtype)
        w = torch.randn(layer.out_features, layer.in_features, dtype=dtype)
        dy = torch.randn(BATCH, layer.out_features, dtype=dtype)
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


def training_setup(input_dim: int, compile: bool = False, precision: str = "fp32"):
    """The real training loop (a VAE with beta = gamma = 1) on random data: a callable that runs
    one epoch and returns its samples/s."""
    torch.manual_seed(0)
    x = torch.randn(BATCH * 40, input_dim)
    model = TrajectoryAutoencoder(input_dim)
    optimizer = make_optimizer(model, 1e-3)
    step = make_step(model, optimizer, Loss(VAE, (1.0, 1.0)), compile=compile, precision=precision)

    def epoch() -> float:
        start = time.perf_counter()
        train_epoch(model, step, x, BATCH, torch.randperm(len(x)))
        return len(x) / (time.perf_counter() - start)

    epoch()  # warm-up (and, compiled, the compilation)
    return epoch


def interleaved(input_dim: int, seconds: float) -> dict[str, list[float]]:
    """Alternate one epoch of each training loop with as long a burst of each ceiling's matmuls,
    so that all see the same machine; returns the per-round rates of each."""
    ops = {name: matmul_ops(input_dim, dtype) for name, dtype in PRECISIONS.items()}
    loops = {name: training_setup(input_dim, *setup) for name, setup in LOOPS.items()}
    rates = {name: [] for name in (*ops, *loops)}
    start = time.perf_counter()
    while time.perf_counter() - start < seconds or len(rates["fp32"]) < 5:
        for name, epoch in loops.items():
            rates[name].append(epoch())
        for name, matmuls in ops.items():
            rates[name].append(ceiling_rate(matmuls, BATCH * 40 / rates["eager fp32"][-1]))
    return rates


def training_throughput(input_dim: int, seconds: float) -> float:
    epoch, rates, start = training_setup(input_dim, precision=DEFAULT), [], time.perf_counter()
    while time.perf_counter() - start < seconds:
        rates.append(epoch())
    return statistics.median(rates)


def side_by_side(variant: str, seconds: float, jobs: int) -> float:
    """Total samples/s of ``jobs`` 1-thread training processes started together."""
    cmd = [sys.executable, __file__, "--variant", variant, "--seconds", str(seconds), "--worker"]
    procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True) for _ in range(jobs)]
    return sum(json.loads(p.communicate()[0])["samples_per_second"] for p in procs)


def ratio(rates: dict, a: str, b: str) -> tuple[float, float, float]:
    """Median, lowest and highest round-by-round ratio of ``a`` to ``b``."""
    ratios = [x / y for x, y in zip(rates[a], rates[b], strict=True)]
    return statistics.median(ratios), min(ratios), max(ratios)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--variant", choices=sorted(CHANNELS), default="3d")
    parser.add_argument("--seconds", type=float, default=20.0, help="per measurement")
    parser.add_argument("--record", action="store_true", help="append to docs/measurements.csv")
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
    rounds = f"medians of {len(rates['fp32'])} alternated rounds; torch {torch.__version__}"
    figures = [("alternated rounds, wall time with the compilation", round(60 * minutes), "s", "")]
    for name in PRECISIONS:
        ceiling = round(statistics.median(rates[name]))
        figures.append((f"matmul-only ceiling, {name}", ceiling, "samples/s", rounds))
    bf16_vs_fp32 = round(ratio(rates, "bf16", "fp32")[0], 2)
    figures.append(("bf16 ceiling / fp32 ceiling", bf16_vs_fp32, "x", rounds))
    one = side_by_side(args.variant, args.seconds, 1)
    two = side_by_side(args.variant, args.seconds, 2)
    print(
        f"{args.variant} (input {input_dim}), batch {BATCH}, torch {torch.__version__}; medians of "
        f"{len(rates['fp32'])} interleaved rounds ({minutes:.1f} min with the compilation); "
        f"precision auto is {DEFAULT} here"
    )
    for name in PRECISIONS:
        print(
            f"matmul-only ceiling, {name}, 1 thr {statistics.median(rates[name]):9,.0f} samples/s"
        )
    print(f"bf16 ceiling / fp32 ceiling             {ratio(rates, 'bf16', 'fp32')[0]:9.2f}")
    for name in LOOPS:
        vs = {c: ratio(rates, name, c) for c in PRECISIONS}
        print(
            f"training loop, {name:13s} 1 thread {statistics.median(rates[name]):9,.0f} samples/s"
            f"  = {vs['fp32'][0]:.2f} x fp32 ceiling, {vs['bf16'][0]:.2f} x bf16 ceiling "
            f"(rounds {vs['bf16'][1]:.2f} to {vs['bf16'][2]:.2f}), "
            f"{ratio(rates, name, 'eager fp32')[0]:.2f} x eager fp32"
        )
        loop = f"training loop, {name}"
        spread = f"rounds {vs['bf16'][1]:.2f} – {vs['bf16'][2]:.2f}"
        figures += [
            (loop, round(statistics.median(rates[name])), "samples/s", rounds),
            (f"{loop} / fp32 ceiling", round(vs["fp32"][0], 2), "x", rounds),
            (f"{loop} / bf16 ceiling", round(vs["bf16"][0], 2), "x", spread),
        ]
        if name != "eager fp32":
            eager = round(ratio(rates, name, "eager fp32")[0], 2)
            figures.append((f"{loop} / eager fp32", eager, "x", rounds))
    print(f"one 1-thread job alone ({DEFAULT})      {one:9,.0f} samples/s")
    print(f"two 1-thread jobs side by side       {two:9,.0f} samples/s  = {two / one:.2f} x one")
    step_vs_ceiling = ratio(rates, f"eager {DEFAULT}", DEFAULT)[0]
    print(f"step_vs_ceiling={step_vs_ceiling:.2f} precision={DEFAULT} two_jobs={two / one:.2f}")
    auto = f"precision auto: {DEFAULT}"
    figures += [
        ("training step / ceiling of auto's precision", round(step_vs_ceiling, 2), "x", auto),
        ("one 1-thread job alone", round(one), "samples/s", auto),
        ("two 1-thread jobs side by side", round(two), "samples/s", auto),
        ("two jobs / one", round(two / one, 2), "x", ""),
    ]
    if args.record:
        from armvae.records.measurements import command_of, record_all

        figures = [(f"{args.variant}: {what}", *rest) for what, *rest in figures]
        command = command_of("benchmarks/training_throughput.py", sys.argv[1:])
        record_all("training throughput", command, figures)


if __name__ == "__main__":
    main()
