"""Benchmark: where a finished study's time went, read from the workflow's own files.

Prints per stage the number of jobs and their wall seconds (Snakemake's `benchmark:` files under
``<results>/benchmarks/``); for the training jobs, the seconds of the training loop itself
(``train_seconds`` in each run.json: the epochs and their test-split losses) against the rest of
the job (start-up and imports, loading the data, checkpoints, writing); for the evaluation jobs,
the seconds of each scored epoch against those of the job besides (a line fitted to the jobs'
seconds in the epochs each scored: the selected runs score their snapshots too); and, given the
Snakemake log of the run, its wall-clock time. With ``--run``, it runs the study first (the
command given, from the repository root) and samples the ``snakemake`` process's own CPU while it
runs (armvae.records.process), which no benchmark file records: the scheduler's share of one core,
kept beside the results in ``benchmarks/snakemake.json``.

    python benchmarks/study_breakdown.py [results] [--run "snakemake --cores 2"]
        [--log .snakemake/log/<the run>.snakemake.log]
        [--record [--study NAME] [--command "snakemake --cores 2 ..."]]

The last line is ``study_overhead=<x> scheduler_cpu=<share>``: the cores' seconds over the run's
wall clock (wall x cores) per second of training loop, and the scheduler's share of one core
(``unmeasured`` without a ``--run`` of this results folder).

``--record`` appends the figures to docs/measurements.csv (armvae.records.measurements), named
after the study (``--study``; by default ``default`` for ``results``, else the results folder's
name) and with the command that ran it (``--command``; by default ``snakemake --cores 2``, with
``--configfile configs/<study>.yaml`` for a study other than the default).
"""

import argparse
import json
import re
import shlex
from dataclasses import asdict
from datetime import datetime
from pathlib import Path

import numpy as np
import pandas as pd

from armvae.families import FAMILIES
from armvae.layout import METRICS_TABLE, SENSITIVITY_TABLE
from armvae.records.process import Usage, watch
from armvae.study import BASELINE

ROOT = Path(__file__).resolve().parents[1]


def stage(path: Path) -> str:
    """The stage of a benchmark file: its folder below benchmarks/, notebooks by their kind."""
    parts = path.parts
    if parts[0] == "notebooks":
        return "notebook " + re.sub(r"_(2d|3d|vae_\S+|ae)$", "", path.stem)
    return parts[0] if len(parts) > 1 else path.stem


def study_models(results: Path) -> set[tuple[str, ...]] | None:
    """The study's runs and reference encoders, from its tables (metrics.csv, and the sensitivity
    study's): (variant, model folder, seed folder) and (variant, model folder) each, a setting's
    model under both its folders (its own where the setting re-trains it); None where the study
    has no table yet."""
    tables = [results / name for name in (METRICS_TABLE, SENSITIVITY_TABLE)]
    if not any(table.exists() for table in tables):
        return None
    columns = ["variant", "model", "seed", "setting"]
    rows = pd.concat(pd.read_csv(t, usecols=columns, dtype=str) for t in tables if t.exists())
    runs = set()
    for row in rows.itertuples():
        folders = (
            {row.model} if row.setting == BASELINE else {row.model, f"{row.model}_{row.setting}"}
        )
        for model in folders:
            runs |= {(row.variant, model, f"seed{row.seed}"), (row.variant, model)}
    return runs


def in_study(path: Path, models: set[tuple[str, ...]] | None) -> bool:
    """Whether a benchmark file (below benchmarks/) is of a run or reference encoder the study
    still has: one that a grid no longer holds left its files behind."""
    if models is None or path.parts[0] not in ("train", "evaluate", "references"):
        return True
    if path.parts[0] == "references":
        return (path.parts[1], path.stem) in models
    seed = path.stem.split("_", 1)[0]  # evaluate/<run>_<setting>.tsv: a setting's scores
    return (*path.parts[1:-1], seed) in models


def benchmark_files(results: Path) -> list[Path]:
    """The benchmark files of the study's jobs, below benchmarks/; says how many it leaves out."""
    root, models = results / "benchmarks", study_models(results)
    files = sorted(tsv.relative_to(root) for tsv in root.rglob("*.tsv"))
    kept = [path for path in files if in_study(path, models)]
    if len(kept) < len(files):
        print(
            f"left out {len(files) - len(kept)} benchmark files of runs that are not in "
            f"{results / METRICS_TABLE} (a grid that held them before)"
        )
    return kept


def job_seconds(results: Path, files: list[Path]) -> pd.DataFrame:
    """One row per job: its stage and wall seconds."""
    rows = [
        {"stage": stage(path), "seconds": seconds(results / "benchmarks" / path)} for path in files
    ]
    return pd.DataFrame(rows, columns=["stage", "seconds"])


def seconds(tsv: Path) -> float:
    """A job's wall seconds, from its benchmark file."""
    return float(pd.read_csv(tsv, sep="\t")["s"].iloc[0])


# The run names of the field's families (beta-TCVAE, DIP-VAE), beside the paper's
FIELD_PREFIXES = tuple(sorted({f.objective.prefix + "_" for f in FAMILIES if not f.paper}))


def field_share(results: Path, files: list[Path]) -> tuple[int, float] | None:
    """The field's families' training and evaluation jobs: how many, and their wall seconds over
    every other job's, what they add to the study (Snakemake's ``cpu_time`` is sampled, and
    misses most of a job shorter than its interval); None where there are none."""
    field = [path for path in files if any(p.startswith(FIELD_PREFIXES) for p in path.parts)]
    theirs = sum(seconds(results / "benchmarks" / path) for path in field)
    rest = sum(seconds(results / "benchmarks" / path) for path in files) - theirs
    return (len(field), theirs / rest) if field and rest else None


def training_loop_seconds(results: Path) -> float:
    """The training loops' own seconds, summed over the study's runs."""
    models = study_models(results)
    runs = (results / "runs").glob("*/*/seed*/run.json")
    kept = [path for path in runs if models is None or path.parts[-4:-1] in models]
    return sum(json.loads(path.read_text())["train_seconds"] for path in kept)


def evaluation_split(results: Path) -> tuple[float, float] | None:
    """An evaluation job's seconds as a line in the epochs it scored (a run's metrics.json has a
    row per scored epoch): the seconds of each scoring and those of the job besides (start-up,
    loading, writing); None where every job scored the same number of epochs."""
    seconds, scorings = [], []
    for tsv in sorted((results / "benchmarks" / "evaluate").glob("*/*/seed*.tsv")):
        variant, model = tsv.parts[-3:-1]
        metrics = results / "runs" / variant / model / tsv.stem / "metrics.json"
        seconds.append(pd.read_csv(tsv, sep="\t")["s"].iloc[0])
        scorings.append(len(json.loads(metrics.read_text())))
    if len(set(scorings)) < 2:
        return None
    per_scoring, besides = np.polyfit(scorings, seconds, 1)
    return float(per_scoring), float(besides)


def wall_clock(log: Path) -> float:
    """Seconds from the first to the last timestamp of a Snakemake log; a log without any (a dry
    run's, or a run's that had nothing to do) is named, as it times no job."""
    stamps = re.findall(r"^\[(\w{3} \w{3} +\d+ [\d:]+ \d{4})\]$", log.read_text(), re.M)
    if not stamps:
        raise SystemExit(
            f"{log}: no job ran in this Snakemake log (a dry run's?): give --log the log of the "
            "run that made the study"
        )
    first, last = (datetime.strptime(s, "%a %b %d %H:%M:%S %Y") for s in (stamps[0], stamps[-1]))
    return (last - first).total_seconds()


def cores_of(command: list[str]) -> int:
    """The cores a ``snakemake`` command was given (``--cores N``, ``-c N``)."""
    for flag in ("--cores", "-c"):
        if flag in command and command.index(flag) + 1 < len(command):
            return int(command[command.index(flag) + 1])
    raise SystemExit(f"{shlex.join(command)}: give the study's cores as --cores N")


def run_study(command: list[str], results: Path) -> Usage:
    """Run the study; keep the scheduler's own CPU in ``<results>/benchmarks/snakemake.json``."""
    usage = watch(command, cwd=ROOT)
    if usage.returncode:
        raise SystemExit(f"{shlex.join(command)} failed with exit code {usage.returncode}")
    record = {"command": shlex.join(command), "cores": cores_of(command), **asdict(usage)}
    (results / "benchmarks" / "snakemake.json").write_text(json.dumps(record, indent=1) + "\n")
    return usage


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", nargs="?", default="results", type=Path)
    parser.add_argument("--run", type=shlex.split, help="run the study first, this command")
    parser.add_argument("--log", type=Path, help="the run's Snakemake log, for its wall clock")
    parser.add_argument("--cores", type=int, default=2, help="the cores it ran on (with --log)")
    parser.add_argument("--record", action="store_true", help="append to docs/measurements.csv")
    parser.add_argument("--study", help="the study's name in the records")
    parser.add_argument("--command", help="the command that ran the study, for the records")
    args = parser.parse_args()
    if args.run:
        cores_of(args.run)  # before the study, not after it
        run_study(args.run, args.results)
    files = benchmark_files(args.results)
    jobs = job_seconds(args.results, files)
    if jobs.empty:
        raise SystemExit(f"{args.results / 'benchmarks'} holds no benchmark files: run the study")
    table = jobs.groupby("stage")["seconds"].agg(jobs="count", seconds="sum", mean="mean")
    table["share"] = table["seconds"] / table["seconds"].sum()
    print(f"{args.results}: {len(jobs)} jobs, {jobs['seconds'].sum():,.0f} job-seconds")
    print(table.sort_values("seconds", ascending=False).to_string(float_format="{:,.2f}".format))
    study = args.study or ("default" if args.results.name == "results" else args.results.name)
    figures = []

    def figure(what: str, value: float, note: str = "", unit: str = "s") -> None:
        figures.append((f"{study} study: {what}", value, unit, note))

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
    field = field_share(args.results, files)
    if field:
        count, added = field
        print(f"the field's families: {count} jobs, adding {added:.1%} to the others' job-seconds")
        what = "the field's families' jobs, job-seconds over the others'"
        figure(what, round(added, 3), f"{count} jobs", "x")
    split = evaluation_split(args.results)
    if split:
        per_scoring, besides = split
        print(
            f"evaluation jobs: {per_scoring:.2f} s per scored epoch, {besides:.2f} s a job besides "
            "(start-up, loading, writing; a line fitted to the jobs' seconds)"
        )
        figure("evaluation jobs, seconds per scored epoch", round(per_scoring, 2))
        figure("evaluation jobs, seconds a job besides the scoring", round(besides, 2))
    scheduler = args.results / "benchmarks" / "snakemake.json"
    watched = json.loads(scheduler.read_text()) if scheduler.exists() else None
    if args.log and not watched:
        print(f"wall clock of the run ({args.log.name}): {wall_clock(args.log) / 60:.1f} min")
        figure("wall clock", round(wall_clock(args.log)))
    if watched:
        share = watched["cpu"] / watched["wall"]
        print(
            f"the snakemake process itself: {watched['cpu']:,.0f} CPU-s over "
            f"{watched['wall']:,.0f} s of wall clock ({share:.1%} of one core), "
            f"{watched['peak_threads']} threads at most"
        )
        figure("snakemake process, own CPU seconds", round(watched["cpu"]))
        figure("snakemake process, share of one core", round(share, 3), unit="x")
        figure("snakemake process, threads at most", watched["peak_threads"], unit="threads")
        figure("wall clock", round(watched["wall"]), watched["command"])
    overhead = study_overhead(args.results, watched, args.log, args.cores)
    if overhead is not None:
        figure(
            "study overhead, (wall x cores) / training-loop seconds", round(overhead, 2), unit="x"
        )
    if args.record:
        from armvae.records.measurements import record_all

        configfile = "" if study == "default" else f" --configfile configs/{study}.yaml"
        record_all("study breakdown", args.command or f"snakemake --cores 2{configfile}", figures)
    shown = "unmeasured" if overhead is None else f"{overhead:.2f}"
    share = f"{watched['cpu'] / watched['wall']:.3f}" if watched else "unmeasured"
    print(f"study_overhead={shown} scheduler_cpu={share}")


def study_overhead(
    results: Path, watched: dict | None, log: Path | None, cores: int
) -> float | None:
    """The cores' seconds over the run (wall x cores) per second of training loop; None where
    the run's wall clock is not known (neither watched nor given its log)."""
    loop = training_loop_seconds(results)
    if watched:
        wall, cores = watched["wall"], watched["cores"]
    else:
        wall = wall_clock(log) if log else None
    return wall * cores / loop if wall and loop else None


if __name__ == "__main__":
    main()
