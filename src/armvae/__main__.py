"""Command line: ``python -m armvae leaderboard results/metrics.csv --by mean_corr``;
``python -m armvae measurements render`` (docs/benchmarks.md's tables from docs/measurements.csv);
``python -m armvae results-page`` (docs/results.md's tables from the study archives);
``python -m armvae render-archives`` (every archive's tables and budget figures from its data);
``python -m armvae predict`` (docs/predictions/weight-2.csv from the archives, before its runs);
``python -m armvae status [--configfile configs/budget.yaml]`` (how far a study is, and each of its
files that is missing or damaged).
"""

import argparse
import os
import sys
from pathlib import Path
from typing import Any, NoReturn

import pandas as pd
import yaml

from . import status
from .config import ConfigError, command_line_settings, load_config
from .records import measurements
from .report import archived, prediction, results_page
from .report.leaderboard import formatted, heading, notes, per_variant, read_table
from .study_files import status_lines


class Parser(argparse.ArgumentParser):
    """Refuses bad arguments in one line, naming the value and what is expected (``--help``
    gives the usage); an option is taken only by its whole name, so that ``status --config`` is
    not read as ``--configfile``."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message}\n")


def rows(text: str) -> int:
    """How many rows to show: a whole number, 1 or more."""
    if not text.isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of rows: expected 1 or more")
    return int(text)


def rewrite_page(page: Path, new: str, source: Path, command: str, check: bool) -> int:
    """Write ``new`` over ``page``, a page generated from ``source``; with ``check``, only say
    whether the page is out of step with it (exit status 1)."""
    text = page.read_text()
    if check:
        if new != text:
            print(f"{page} is out of step with {source}: run python -m armvae {command}")
            return 1
        return 0
    if new != text:
        page.write_text(new)
        print(f"rewrote the tables of {page} from {source}")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = Parser(prog="python -m armvae")
    commands = parser.add_subparsers(dest="command", required=True)
    board = commands.add_parser(
        "leaderboard", help="the sweep's configurations, over their seeds, sorted by a metric"
    )
    board.add_argument("table", help="a study's metrics.csv, e.g. results/metrics.csv")
    board.add_argument("--by", default="mean_corr", help="the metric to sort by (mean_corr)")
    board.add_argument("--variant", help="one variant only (2d or 3d)")
    board.add_argument("--top", type=rows, help="show only the best TOP rows")
    board.add_argument(
        "--references", action="store_true", help="rank the reference encoders too, marked"
    )
    measured = commands.add_parser("measurements", help="the measurements and their tables")
    measured.add_argument("action", choices=["render"], help="render: rewrite the tables")
    measured.add_argument("--csv", type=Path, default=measurements.CSV, help="the records")
    measured.add_argument("--page", type=Path, default=measurements.PAGE, help="the page")
    measured.add_argument("--check", action="store_true", help="only check, exit 1 if stale")
    page = commands.add_parser("results-page", help="docs/results.md's tables from the archives")
    page.add_argument("--page", type=Path, default=Path("docs/results.md"), help="the page")
    page.add_argument("--archives", type=Path, default=Path("docs/results"), help="the archives")
    page.add_argument("--readme", type=Path, default=Path("README.md"), help="its findings too")
    page.add_argument("--check", action="store_true", help="only check, exit 1 if stale")
    render = commands.add_parser(
        "render-archives", help="every archive's tables and budget figures from its own data"
    )
    render.add_argument("--archives", type=Path, default=Path("docs/results"), help="archives")
    render.add_argument("--check", action="store_true", help="only check, exit 1 if stale")
    predict = commands.add_parser("predict", help="the weight-2 prediction from the archives")
    predict.add_argument("--out", type=Path, default=prediction.PREDICTION, help="the file")
    predict.add_argument("--archives", type=Path, default=Path("docs/results"), help="archives")
    predict.add_argument("--check", action="store_true", help="only check, exit 1 if stale")
    state = commands.add_parser("status", help="how far a study is: runs done and left, files lost")
    state.add_argument("--configfile", nargs="*", default=[], help="the study's scale file(s)")
    state.add_argument(
        "--config", nargs="*", default=[], metavar="KEY=VALUE", help="as given to snakemake"
    )
    state.add_argument("--cores", type=int, default=2, help="the cores it runs on (for the time)")
    args = parser.parse_args(argv)
    if args.command == "status":
        if args.cores < 1:
            print(f"error: --cores {args.cores}: expected at least 1", file=sys.stderr)
            return 2
        try:
            config = load_config(*args.configfile, settings=command_line_settings(args.config))
        except (FileNotFoundError, ConfigError, yaml.YAMLError) as err:
            print(f"error: {err}", file=sys.stderr)
            return 2
        states = status.study_state(config)
        print(status.report(states, config, args.cores))
        for line in status.best_so_far(states, Path(config["results"]) / "runs"):
            print(line)
        lines, code = status_lines(config)
        print("\n".join(lines))
        return code
    if args.command == "results-page":
        try:
            stale = 0
            for path in (args.page, args.readme):
                new = results_page.fill(path.read_text(), args.archives)
                stale |= rewrite_page(path, new, args.archives, "results-page", args.check)
            return stale
        except (FileNotFoundError, ValueError) as err:
            print(f"error: {err}", file=sys.stderr)
            return 2
    if args.command == "render-archives":
        try:
            changed = archived.render_archives(args.archives, args.check)
        except (FileNotFoundError, ValueError) as err:
            print(f"error: {err}", file=sys.stderr)
            return 2
        verb = "out of step with its data" if args.check else "rendered anew"
        for table in changed:
            print(f"{table}: {verb}")
        if args.check and changed:
            print("run: python -m armvae render-archives")
        return 1 if args.check and changed else 0
    if args.command == "predict":
        try:
            new = prediction.prediction_csv(args.archives)
            if not (args.out.exists() or args.check):
                args.out.parent.mkdir(parents=True, exist_ok=True)
                args.out.write_text("")
            return rewrite_page(args.out, new, args.archives, "predict", args.check)
        except (FileNotFoundError, ValueError) as err:
            print(f"error: {err}", file=sys.stderr)
            return 2
    if args.command == "measurements":
        try:
            new = measurements.rewrite(args.page.read_text(), measurements.render(args.csv))
            return rewrite_page(args.page, new, args.csv, "measurements render", args.check)
        except (FileNotFoundError, ValueError) as err:
            print(f"error: {err}", file=sys.stderr)
            return 2
    try:
        table = read_table(args.table)
        boards = per_variant(table, args.by, args.variant, args.top, args.references)
    except (FileNotFoundError, ValueError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    for k, (variant, ranked) in enumerate(boards.items()):
        print(("\n" if k else "") + heading(variant, ranked, args.by))
        with pd.option_context("display.width", 200, "display.max_columns", None):
            print(formatted(ranked.rows, args.by).to_string())
        for line in notes(ranked, args.by):
            print(line)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except BrokenPipeError:
        # the reader closed the pipe (``| head``): it has what it asked for, so stop quietly and
        # successfully; stdout goes to /dev/null so that the interpreter's own flush at exit
        # does not fail again
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        sys.exit(0)
