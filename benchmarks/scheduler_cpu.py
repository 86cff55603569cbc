"""Benchmark: the CPU that the `snakemake` process itself takes while it waits for its jobs.

Snakemake 9's local scheduler, with a job rate limit set (`--max-jobs-per-timespan`, by default
100/1s, and it cannot be switched off), ends every scheduling pass that waits by starting a
`threading.Timer` of one timespan whose firing makes another pass; every finished job starts one
more such chain, so the passes per second grow with the jobs done and their CPU with the square of
them (docs/snakemake-scheduler.md). This runs N trivial jobs (`sleep`, one
core each) on 2 cores for each N, once under Snakemake's default and once under this project's
workflow profile (profiles/default), and prints for each the wall time against the ideal
(N / 2 x the sleep), the snakemake process's own CPU seconds, that as a share of one core, and the
most threads it had at once.

    python benchmarks/scheduler_cpu.py [--jobs 20 40 80] [--sleep 2] [--record]

The last line, ``scheduler_cpu_default=<share> scheduler_cpu_profile=<share>``, gives both shares
at the largest N. ``--record`` appends the figures to docs/measurements.csv.
"""

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

from armvae.records.process import Usage, watch

ROOT = Path(__file__).resolve().parents[1]
PROFILE = ROOT / "profiles" / "default"
SNAKEFILE = """
rule all:
    input: expand("out/{{i}}.txt", i=range({jobs}))

rule one:
    output: "out/{{i}}.txt"
    shell: "sleep {sleep} && touch {{output}}"
"""
SETTINGS = {"Snakemake's default": "none", "profiles/default": str(PROFILE)}


def run(jobs: int, sleep: float, profile: str) -> Usage:
    """``jobs`` trivial jobs on 2 cores in a fresh folder, with the workflow profile ``profile``."""
    with tempfile.TemporaryDirectory() as folder:
        Path(folder, "Snakefile").write_text(SNAKEFILE.format(jobs=jobs, sleep=sleep))
        command = [sys.executable, "-m", "snakemake", "--cores", "2", "--quiet", "all"]
        usage = watch(
            [*command, "--workflow-profile", profile],
            cwd=folder,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
        )
        if usage.returncode:
            raise SystemExit(f"snakemake failed ({usage.returncode}) in {folder}")
        return usage


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, nargs="+", default=[20, 40, 80])
    parser.add_argument("--sleep", type=float, default=2.0, help="seconds each job sleeps")
    parser.add_argument("--record", action="store_true", help="append to docs/measurements.csv")
    args = parser.parse_args()
    if min(args.jobs) < 1 or args.sleep <= 0:
        raise SystemExit("--jobs must be at least 1 and --sleep above 0")
    print(
        f"{'setting':<20} {'jobs':>5} {'wall s':>7} {'ideal s':>7} {'cpu s':>7} {'share':>6} "
        f"{'threads':>7}"
    )
    figures, last = [], {}
    for jobs in args.jobs:
        for name, profile in SETTINGS.items():
            usage = run(jobs, args.sleep, profile)
            ideal = -(-jobs // 2) * args.sleep
            print(
                f"{name:<20} {jobs:>5} {usage.wall:>7.1f} {ideal:>7.1f} {usage.cpu:>7.2f} "
                f"{usage.share:>6.1%} {usage.peak_threads:>7}"
            )
            what = f"{jobs} jobs of sleep {args.sleep:g} s on 2 cores, {name}"
            figures += [
                (f"{what}: snakemake's own CPU", round(usage.cpu, 2), "s", ""),
                (f"{what}: share of one core", round(usage.share, 3), "x", ""),
                (f"{what}: threads at most", usage.peak_threads, "threads", ""),
                (f"{what}: wall time beyond the ideal", round(usage.wall - ideal, 1), "s", ""),
            ]
            last[name] = usage.share
    if args.record:
        from armvae.records.measurements import command_of, record_all

        record_all("scheduler", command_of("benchmarks/scheduler_cpu.py", sys.argv[1:]), figures)
    shares = list(last.values())
    print(f"scheduler_cpu_default={shares[0]:.3f} scheduler_cpu_profile={shares[1]:.3f}")


if __name__ == "__main__":
    main()
