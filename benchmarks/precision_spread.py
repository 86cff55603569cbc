"""Benchmark: do bf16 runs end where fp32 runs do? Final test losses of two finished studies of
the same grid and seeds, one trained in fp32 and one in bf16, against the fp32 seed-to-seed spread.

Prints per (variant, model) the fp32 and bf16 final test losses over the seeds (mean, std, range),
the difference of the means in fp32 standard deviations, and how many bf16 runs lie inside the
fp32 range of the seeds; last one line ``inside_fp32_range=<k>/<n> largest_shift_sd=<x>``.

    snakemake --cores 2 --until train --directory <fp32 folder> --configfile <grid> <fp32 overlay>
    snakemake --cores 2 --until train --directory <bf16 folder> --configfile <grid> <bf16 overlay>
    python benchmarks/precision_spread.py <fp32 results folder> <bf16 results folder> [--record]

``--record`` appends the last line's figures, the median shift and the number of configurations
whose bf16 mean is the lower to docs/measurements.csv (armvae.records.measurements).
"""

import argparse
import json
import sys
from pathlib import Path

import pandas as pd


def final_losses(results: Path) -> pd.DataFrame:
    """One row per completed run: variant, model, seed, precision and final test loss."""
    rows = []
    for path in sorted((results / "runs").glob("*/*/seed*/run.json")):
        summary = json.loads(path.read_text())
        if summary["status"] == "completed":
            run = summary["run"]
            rows.append(
                {
                    "variant": run["variant"],
                    "model": run["model"],
                    "seed": run["seed"],
                    "precision": summary["precision"],
                    "test_loss": summary["final"]["test_total"],
                }
            )
    if not rows:
        raise SystemExit(f"{results / 'runs'} holds no completed run: train the grid first")
    return pd.DataFrame(rows)


def compare(fp32: pd.DataFrame, bf16: pd.DataFrame) -> pd.DataFrame:
    """Per (variant, model): both precisions' statistics over seeds, the shift of the bf16 mean
    in fp32 standard deviations and the bf16 runs inside the fp32 range."""
    keys = ["variant", "model"]
    fp32_stats, bf16_stats = (
        frame.groupby(keys)["test_loss"]
        .agg(["mean", "std", "min", "max", "count"])
        .add_suffix(suffix)
        for frame, suffix in ((fp32, "_fp32"), (bf16, "_bf16"))
    )
    table = fp32_stats.join(bf16_stats, how="inner")
    if table.empty:
        raise SystemExit("the two folders have no (variant, model) in common")
    table["shift_sd"] = (table["mean_bf16"] - table["mean_fp32"]) / table["std_fp32"]
    inside = bf16.join(table[["min_fp32", "max_fp32"]], on=keys)
    inside["inside"] = inside["test_loss"].between(inside["min_fp32"], inside["max_fp32"])
    table["inside"] = inside.groupby(keys)["inside"].sum()
    return table


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("fp32", type=Path, help="results folder of the fp32 study")
    parser.add_argument("bf16", type=Path, help="results folder of the bf16 study")
    parser.add_argument("--record", action="store_true", help="append to docs/measurements.csv")
    args = parser.parse_args()
    fp32, bf16 = final_losses(args.fp32), final_losses(args.bf16)
    for name, frame in (("fp32", fp32), ("bf16", bf16)):
        if set(frame["precision"]) != {name}:
            raise SystemExit(f"{name} folder holds runs in {sorted(set(frame['precision']))}")
    table = compare(fp32, bf16)
    columns = [
        "mean_fp32",
        "std_fp32",
        "min_fp32",
        "max_fp32",
        "mean_bf16",
        "std_bf16",
        "min_bf16",
        "max_bf16",
        "shift_sd",
        "inside",
        "count_bf16",
    ]
    print("final test loss over seeds (sum of squares per trajectory + beta KL + gamma DeCov)")
    print(table[columns].to_string(float_format="{:,.2f}".format))
    inside, runs = int(table["inside"].sum()), int(table["count_bf16"].sum())
    shift, lower = table["shift_sd"].abs(), int((table["shift_sd"] < 0).sum())
    print(f"median_shift_sd={shift.median():.2f} bf16_lower={lower}/{len(table)}")
    print(f"inside_fp32_range={inside}/{runs} largest_shift_sd={shift.max():.2f}")
    if args.record:
        from armvae.records.measurements import command_of, record_all

        figures = [
            (
                "bf16 runs inside the fp32 range of their configuration's seeds",
                inside,
                f"of {runs} runs",
                "",
            ),
            ("largest shift of a configuration's bf16 mean", round(shift.max(), 2), "fp32 sd", ""),
            (
                "median shift of a configuration's bf16 mean",
                round(shift.median(), 2),
                "fp32 sd",
                "",
            ),
            ("configurations whose bf16 mean is the lower", lower, f"of {len(table)}", ""),
        ]
        command = command_of("benchmarks/precision_spread.py", sys.argv[1:])
        record_all("precision spread", command, figures)


if __name__ == "__main__":
    main()
