"""Command line: ``python -m armvae leaderboard results/metrics.csv --by mean_corr``."""

import argparse
import sys

import pandas as pd

from .leaderboard import leaderboard, read_table


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m armvae")
    commands = parser.add_subparsers(dest="command", required=True)
    board = commands.add_parser("leaderboard", help="the sweep's final models sorted by a metric")
    board.add_argument("table", help="a study's metrics.csv, e.g. results/metrics.csv")
    board.add_argument("--by", default="mean_corr", help="the metric to sort by (mean_corr)")
    board.add_argument("--variant", help="one variant only (2d or 3d)")
    board.add_argument("--top", type=int, help="show only the best TOP rows")
    args = parser.parse_args(argv)
    try:
        board_frame = leaderboard(read_table(args.table), args.by, args.variant, args.top)
    except (FileNotFoundError, ValueError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    with pd.option_context("display.width", 200, "display.max_columns", None):
        print(board_frame.to_string(float_format=lambda x: f"{x:.4g}"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
