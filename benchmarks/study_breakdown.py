"""Benchmark: where a finished study's time went, read from the workflow's own files.

Prints per stage the number of jobs and their wall seconds (Snakemake's `benchmark:` files under
``<results>/benchmarks/``); for the training jobs, the seconds of the training loop itself
(``train_seconds`` in each run.json: the epochs and their test-split losses) against the rest of
the job (start-up and imports, loading the data, checkpoints, writing); and, given the
Snakemake log of the run, its wall-clock time.

    python benchmarks/study_breakdown.py [results] [--log .snakemake/log/<the run>.snakemake.log]
        [--record [--study NAME] [--command "snakemake --cores 2 ..."]]

``--record`` appends the figures to docs/measurements.csv (armvae.records.measurements), named
after the study (``--study``; by default ``default`` for ``results``, else the results folder's
name) and with the command that ran it (``--command``; by default ``snakemake --cores 2``, with
``--configfile configs/<study>.yaml`` for a study other than the default).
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
    parser.add_argument("--record", action="store_true", help="append to docs/measurements.csv")
    parser.add_argument("--study", help="the study's name in the records")
    parser.add_argument("--command", help="the command that ran the study, for the records")
    args = parser.parse_args()
    jobs = job_seconds(args.results)
    if jobs.empty:
        raise SystemExit(f"{args.results / 'benchmarks'} holds no benchmark files: run the study")
    table = jobs.groupby("stage")["seconds"].agg(jobs="count", seconds="sum", mean="mean")
    table["share"] = table["seconds"] / table["seconds"].sum()
    print(f"{args.results}: {len(jobs)} jobs, {jobs['seconds'].sum():,.0f} job-seconds")
    print(table.sort_values("seconds", ascending=False).to_string(float_format="{:,.2f}".format))
    study = args.study or ("default" if args.results.name == "results" else args.results.name)
    figures = []

    def figure(what: str, value: float, note: str = "") -> None:
        figures.append((f"{study} study: {what}", value, "s", note))

    figure("all jobs, job-seconds", round(jobs["seconds"].sum()), f"{len(jobs)} jobs")
    for name, row in table.iterrows():
        count = f"{int(row['jobs'])} jobs"
        figure(f"{name} jobs, job-seconds", round(row["seconds"]), count)
        figure(f"{name} jobs, seconds per job", round(row["mean"], 1), count)
    notebooks = jobs.loc[jobs["stage"].str.startswith("notebook"), "seconds"]
    if len(notebooks):
        figure(
            "notebook jobs (every kind), job-seconds",
            round(notebooks.sum()),
            f"{len(notebooks)} jobs",
        )
    if "train" in table.index:
        loop, total = training_loop_seconds(args.results), table.loc["train", "seconds"]
        print(
            f"training jobs: {loop:,.0f} s in the training loops ({loop / total:.0%}), "
            f"{total - loop:,.0f} s around them (start-up, loading, checkpoints, writing)"
        )
        runs = int(table.loc["train", "jobs"])
        figure("training loops, seconds", round(loop))
        figure("training loops, seconds per run", round(loop / runs, 1), f"{runs} runs")
    if args.log:
        print(f"wall clock of the run ({args.log.name}): {wall_clock(args.log) / 60:.1f} min")
        figure("wall clock", round(wall_clock(args.log)))
    if args.record:
        from armvae.records.measurements import record_all

        configfile = "" if study == "default" else f" --configfile configs/{study}.yaml"
        record_all("study breakdown", args.command or f"snakemake --cores 2{configfile}", figures)


if __name__ == "__main__":
    main()
