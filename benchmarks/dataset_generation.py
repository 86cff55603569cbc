"""Benchmark: generate N `3d` trajectories; print wall time and peak memory against the output size.

Goal (issue 2): N = 1,000,000 on a 2-core machine in at most 10 s wall, with peak memory at most
1.5 times the size of what is written. Each setting runs ``--repeats`` times in a fresh process
(peak memory is per process) and the median is reported, since disk writes vary from run to run.
The data land in the page cache and the kernel flushes them afterwards, as in a workflow run.

    python benchmarks/dataset_generation.py [--n N] [--repeats R] [--record]

``--record`` appends the figures to docs/measurements.csv (armvae.records.measurements).
"""

import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def one_run(n: int, workers: int) -> dict:
    """Generate once in this process; return wall time, output size and peak memory."""
    from armvae.data.dataset import DatasetSpec, generate

    spec = DatasetSpec("3d", n, 0.7, 100, (0.5, 0.5), seed=0)
    out = Path(tempfile.mkdtemp(prefix="armvae-bench-", dir=Path.cwd()))
    try:
        os.sync()  # start from a clean page cache, not one still flushing earlier writes
        start = time.perf_counter()
        generate(out, spec, config_name="benchmark", workers=workers)
        wall = time.perf_counter() - start
        written = sum(p.stat().st_size for p in out.iterdir())
    finally:
        shutil.rmtree(out)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    return {"wall": wall, "written": written, "peak": peak}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=1_000_000, help="trajectories (default 1e6)")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--record", action="store_true", help="append to docs/measurements.csv")
    parser.add_argument("--one", type=int, metavar="WORKERS", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        print(json.dumps(one_run(args.n, args.one)))
        return

    print(
        f"generating N = {args.n:,} 3d trajectories, {args.repeats} runs per setting "
        f"(goal: <= 10 s wall, peak <= 1.5 x output)"
    )
    figures, size = [], f"N = {args.n:,}"
    for workers in (1, 2):
        # one BLAS thread per worker, as Snakemake sets it for a 1-thread job
        env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
        runs = [
            json.loads(
                subprocess.run(
                    [sys.executable, __file__, "--n", str(args.n), "--one", str(workers)],
                    env=env,
                    check=True,
                    capture_output=True,
                    text=True,
                ).stdout
            )
            for _ in range(args.repeats)
        ]
        walls = [r["wall"] for r in runs]
        peak, written = max(r["peak"] for r in runs), runs[0]["written"]
        print(
            f"{workers} thread(s): wall median {statistics.median(walls):5.2f} s "
            f"(runs: {', '.join(f'{w:.2f}' for w in walls)}), "
            f"{args.n / statistics.median(walls):,.0f} trajectories/s; "
            f"output {written / 2**30:.2f} GiB, peak memory {peak / 2**30:.2f} GiB "
            f"= {peak / written:.2f} x output"
        )
        label = f"{size}, {workers} thread{'s' if workers > 1 else ''}"
        figures += [
            (
                f"{label}: wall time, median",
                round(statistics.median(walls), 2),
                "s",
                f"{len(walls)} runs, {min(walls):.2f} – {max(walls):.2f} s",
            ),
            (
                f"{label}: trajectories per second",
                round(args.n / statistics.median(walls)),
                "trajectories/s",
                "",
            ),
            (f"{label}: peak memory", round(peak / 2**30, 2), "GiB", ""),
            (f"{label}: peak memory / output", round(peak / written, 2), "x", ""),
        ]
    figures.insert(0, (f"{size}: output size", round(written / 2**30, 2), "GiB", ""))
    if args.record:
        from armvae.records.measurements import command_of, record_all

        command = command_of("benchmarks/dataset_generation.py", sys.argv[1:])
        record_all("dataset generation", command, figures)


if __name__ == "__main__":
    main()
