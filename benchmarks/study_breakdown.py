"""Benchmark: where a finished study's time went, read from the workflow's own files.

Prints per stage the number of jobs and their wall seconds (Snakemake's `benchmark:` files under
``<results>/benchmarks/``); for the training jobs, the seconds of the training loop itself
(``train_seconds`` in each run.json: the epochs and their test-split losses) against the rest of
the job (start-up and imports, loading the data, checkpoints, writing); and, given the
Snakemake log of the run, its wall-clock time.

    python benchmarks/study_breakdown.py [results] [--log .snakemake/log/<the run>.snakemake.log]
"""

import argparse
import json
import re
from datetime import datetime
from pathlib import Path

import pandas as pd


def stage(path: Path) -> str:
    """The stage of a benchmark file: its folder below benchmarks/, notebooks by their kind."""
    parts = path.parts
    if parts[0] == "notebooks":
        return "notebook " + re.sub(r"_(2d|3d|vae_\S+|ae)$", "", path.stem)
    return parts[0] if len(parts) > 1 else path.stem


def job_seconds(results: Path) -> pd.DataFrame:
    """One row per job: its stage and wall seconds."""
    root = results / "benchmarks"
    rows = [
        {"stage": stage(tsv.relative_to(root)), "seconds": pd.read_csv(tsv, sep="\t")["s"].iloc[0]}
        for tsv in sorted(root.rglob("*.tsv"))
    ]
    return pd.DataFrame(rows, columns=["stage", "seconds"])


def training_loop_seconds(results: Path) -> float:
    """The training loops' own seconds, summed over every run."""
    runs = (results / "runs").glob("*/*/seed*/run.json")
    return sum(json.loads(path.read_text())["train_seconds"] for path in runs)


def wall_clock(log: Path) -> float:
    """Seconds from the first to the last timestamp of a Snakemake log."""
    stamps = re.findall(r"^\[(\w{3} \w{3} +\d+ [\d:]+ \d{4})\]$", log.read_text(), re.M)
    first, last = (datetime.strptime(s, "%a %b %d %H:%M:%S %Y") for s in (stamps[0], stamps[-1]))
    return (last - first).total_seconds()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", nargs="?", default="results", type=Path)
    parser.add_argument("--log", type=Path, help="the run's Snakemake log, for its wall clock")
    args = parser.parse_args()
    jobs = job_seconds(args.results)
    if jobs.empty:
        raise SystemExit(f"{args.results / 'benchmarks'} holds no benchmark files: run the study")
    table = jobs.groupby("stage")["seconds"].agg(jobs="count", seconds="sum", mean="mean")
    table["share"] = table["seconds"] / table["seconds"].sum()
    print(f"{args.results}: {len(jobs)} jobs, {jobs['seconds'].sum():,.0f} job-seconds")
    print(table.sort_values("seconds", ascending=False).to_string(float_format="{:,.2f}".format))
    if "train" in table.index:
        loop, total = training_loop_seconds(args.results), table.loc["train", "seconds"]
        print(
            f"training jobs: {loop:,.0f} s in the training loops ({loop / total:.0%}), "
            f"{total - loop:,.0f} s around them (start-up, loading, checkpoints, writing)"
        )
    if args.log:
        print(f"wall clock of the run ({args.log.name}): {wall_clock(args.log) / 60:.1f} min")


if __name__ == "__main__":
    main()
