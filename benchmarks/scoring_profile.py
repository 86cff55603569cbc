"""Benchmark: where one evaluation job's seconds go.

Does what the `evaluate` rule does for one trained run: the job's imports in a fresh process
(as benchmarks/job_startup.py measures them), then opening the dataset and the model, scoring
every kept epoch (armvae.evaluate.scoring.evaluate) and writing metrics.json, each timed; within
the scoring, cProfile's cumulative seconds of the functions the time goes to (the encoder and
decoder, each metric, the trees that DCI fits). cProfile adds its own cost to every Python call,
so the shares inside the scoring are a guide, the phases' seconds are not.

    python benchmarks/scoring_profile.py results/runs/2d/vae_beta1_gamma0/seed0
        [--configfile configs/<study>.yaml ...] [--record]

The last line is ``evaluation_job=<s> startup_share=<x> per_epoch=<s>``: the whole job's seconds,
the share of them its imports take, and the seconds of scoring one epoch.
"""

import argparse
import cProfile
import pstats
import sys
import tempfile
import time
from pathlib import Path

import torch
from job_startup import ROOT, imports_of, timed
from threadpoolctl import threadpool_limits

from armvae.data.dataset import load
from armvae.evaluate.scoring import evaluate
from armvae.files import write_json
from armvae.layout import RunFiles
from armvae.status import study_config

# The functions whose cumulative seconds are printed, by (module, name): what scoring spends its
# time in, from the model's passes to each metric
WATCHED = [
    ("armvae/data/dataset.py", "flat_normalised"),
    ("armvae/model/checkpoint.py", "encode_flat"),
    ("armvae/model/checkpoint.py", "decode_flat"),
    ("armvae/model/checkpoint.py", "at"),
    ("armvae/evaluate/scoring.py", "codes_of"),
    ("armvae/evaluate/scoring.py", "metrics_of"),
    ("armvae/evaluate/metrics.py", "tree_probe"),
    ("armvae/evaluate/metrics.py", "probe_corr"),
    ("armvae/evaluate/metrics.py", "abs_correlation"),
    ("armvae/evaluate/metrics.py", "mig"),
    ("armvae/evaluate/metrics.py", "mean_corr"),
    ("armvae/evaluate/metrics.py", "kl_aggregate"),
    ("armvae/evaluate/metrics.py", "kinematic_error"),
    ("armvae/evaluate/metrics.py", "traversal_score"),
]


def cumulative(stats: pstats.Stats) -> dict[str, float]:
    """Each watched function's cumulative seconds in ``stats`` (0 where it was not called)."""
    seconds = dict.fromkeys((name for _, name in WATCHED), 0.0)
    for (path, _, name), (_, _, _, total, _) in stats.stats.items():  # type: ignore[attr-defined]
        if (path.replace("\\", "/").split("src/")[-1], name) in WATCHED:
            seconds[name] += total
    return seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path, help="a trained run's folder, results/runs/<v>/<m>/seedN")
    parser.add_argument("--configfile", nargs="*", default=[], help="the study's config overlays")
    parser.add_argument("--record", action="store_true", help="append to docs/measurements.csv")
    args = parser.parse_args()
    files = RunFiles.in_folder(args.run)
    if not files.model.is_file():
        raise SystemExit(f"{files.model} does not exist: give a trained run's folder")
    settings = study_config(*args.configfile)["evaluation"]
    threadpool_limits(1)  # one thread, as the rule's job has (Snakemake sets OMP_NUM_THREADS)
    torch.set_num_threads(1)
    data_folder = args.run.parents[2].parent / "data" / args.run.parents[1].name

    script = ROOT / "workflow" / "scripts" / "evaluate.py"
    startup, _ = timed([sys.executable, "-c", imports_of(script)])  # what the job imports
    start = time.perf_counter()
    data = load(data_folder)
    opened = time.perf_counter()
    profile = cProfile.Profile()
    rows = profile.runcall(evaluate, files.model, data, settings, ["VAE"])
    scored = time.perf_counter()
    with tempfile.TemporaryDirectory() as folder:
        write_json(rows, Path(folder) / "metrics.json")
    written = time.perf_counter()

    phases = {
        "start-up (imports, a fresh process)": startup,
        "opening the dataset": opened - start,
        f"scoring {len(rows)} epochs (cProfile on)": scored - opened,
        "writing metrics.json": written - scored,
    }
    job = sum(phases.values())
    print(f"{args.run}: {len(rows)} scored epochs")
    for name, seconds in phases.items():
        print(f"  {name:<40} {seconds:7.2f} s  {seconds / job:5.1%}")
    inside = cumulative(pstats.Stats(profile))
    print("inside the scoring (cumulative, nested; cProfile's seconds):")
    for name, seconds in inside.items():
        print(f"  {name:<40} {seconds:7.2f} s  {seconds / (scored - opened):5.1%}")
    per_epoch = (scored - opened) / len(rows)
    figures = [
        (f"evaluation job: {name}", round(seconds, 2), "s", "") for name, seconds in phases.items()
    ]
    figures += [
        (f"scoring: {name}, share", round(seconds / (scored - opened), 3), "x", "cProfile on")
        for name, seconds in inside.items()
    ]
    if args.record:
        from armvae.records.measurements import command_of, record_all

        command = command_of("benchmarks/scoring_profile.py", sys.argv[1:])
        record_all("scoring profile", command, figures)
    print(f"evaluation_job={job:.2f} startup_share={startup / job:.2f} per_epoch={per_epoch:.2f}")


if __name__ == "__main__":
    main()
