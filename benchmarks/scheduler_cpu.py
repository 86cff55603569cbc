"""Benchmark: the CPU that the `snakemake` process itself takes while it waits for its jobs.

Two costs, both in Snakemake 9's own process (docs/snakemake-scheduler.md):

- With a job rate limit set (`--max-jobs-per-timespan`, by default 100/1s, and it cannot be
  switched off), every scheduling pass that waits starts a `threading.Timer` of one timespan whose
  firing makes another pass; every finished job starts one more such chain, so the passes per
  second grow with the jobs done. This project's workflow profile (profiles/default) lengthens
  the timespan.
- A rule with `benchmark:` is sampled by a thread of the snakemake process every 0.5 s for its
  first 15 s (then every 30 s), and each sample reads the job's /proc/<pid>/smaps_rollup
  (psutil's memory_full_info), which for a process that has imported PyTorch costs far more than
  the rest of the sample.

This runs N jobs on 2 cores that each import PyTorch and sleep (as a job of this workflow starts),
once under Snakemake's default, once under the profile, and once under the profile with a
`benchmark:` file per job, and prints for each the wall time, the snakemake process's own CPU
seconds, that as a share of one core, and the most threads it had at once.

    python benchmarks/scheduler_cpu.py [--jobs 20 40] [--sleep 2] [--record]

The last line, ``scheduler_cpu_default=<share> scheduler_cpu_profile=<share>
scheduler_cpu_benchmarked=<share>``, gives the three shares at the largest N. ``--record``
appends the figures to docs/measurements.csv.
"""

import argparse
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from armvae.records.process import Usage, watch

ROOT = Path(__file__).resolve().parents[1]
PROFILE = ROOT / "profiles" / "default"
SNAKEFILE = """
rule all:
    input: expand("out/{{i}}.txt", i=range({jobs}))

rule one:
    output: "out/{{i}}.txt"
    {benchmark}
    shell: "{python} -c 'import time, torch; time.sleep({sleep})' && touch {{output}}"
"""


@dataclass(frozen=True)
class Setting:
    """How the toy workflow is run: with which workflow profile, with or without `benchmark:`."""

    name: str
    profile: str  # a --workflow-profile, or "none"
    benchmarked: bool


SETTINGS = [
    Setting("Snakemake's default", "none", False),
    Setting("profiles/default", str(PROFILE), False),
    Setting("profiles/default, benchmark:", str(PROFILE), True),
]


def run(jobs: int, sleep: float, setting: Setting) -> Usage:
    """``jobs`` jobs on 2 cores in a fresh folder, run as ``setting`` says."""
    benchmark = 'benchmark: "bench/{i}.tsv"' if setting.benchmarked else ""
    snakefile = SNAKEFILE.format(jobs=jobs, sleep=sleep, benchmark=benchmark, python=sys.executable)
    with tempfile.TemporaryDirectory() as folder:
        Path(folder, "Snakefile").write_text(snakefile)
        command = [sys.executable, "-m", "snakemake", "--cores", "2", "--quiet", "all"]
        usage = watch(
            [*command, "--workflow-profile", setting.profile],
            cwd=folder,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
        )
        if usage.returncode:
            raise SystemExit(f"snakemake failed ({usage.returncode}) in {folder}")
        return usage


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, nargs="+", default=[20, 40])
    parser.add_argument("--sleep", type=float, default=2.0, help="seconds each job sleeps")
    parser.add_argument("--record", action="store_true", help="append to docs/measurements.csv")
    args = parser.parse_args()
    if min(args.jobs) < 1 or args.sleep <= 0:
        raise SystemExit("--jobs must be at least 1 and --sleep above 0")
    print(f"{'setting':<30} {'jobs':>5} {'wall s':>7} {'cpu s':>7} {'share':>6} {'threads':>7}")
    figures, last = [], {}
    for jobs in args.jobs:
        for setting in SETTINGS:
            usage = run(jobs, args.sleep, setting)
            print(
                f"{setting.name:<30} {jobs:>5} {usage.wall:>7.1f} {usage.cpu:>7.2f} "
                f"{usage.share:>6.1%} {usage.peak_threads:>7}"
            )
            what = f"{jobs} jobs importing PyTorch, sleep {args.sleep:g} s, 2 cores, {setting.name}"
            figures += [
                (f"{what}: snakemake's own CPU", round(usage.cpu, 2), "s", ""),
                (f"{what}: share of one core", round(usage.share, 3), "x", ""),
                (f"{what}: threads at most", usage.peak_threads, "threads", ""),
            ]
            last[setting.name] = usage.share
    if args.record:
        from armvae.records.measurements import command_of, record_all

        record_all("scheduler", command_of("benchmarks/scheduler_cpu.py", sys.argv[1:]), figures)
    default, profile, benchmarked = last.values()
    print(
        f"scheduler_cpu_default={default:.3f} scheduler_cpu_profile={profile:.3f} "
        f"scheduler_cpu_benchmarked={benchmarked:.3f}"
    )


if __name__ == "__main__":
    main()
