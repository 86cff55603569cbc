"""Benchmark: what a job pays before it does any work, and where that goes.

Every job of the workflow is a fresh Python process, and every `snakemake` command (each SLURM
job runs one too) builds the DAG first. Prints, for each script under workflow/scripts/, the
seconds a fresh process takes to run the script's own imports (read from the script, so that
the figure follows the code), and for `snakemake --dry-run` of the smoke config its whole wall
time; each the median of ``--repeats`` processes, with the three top-level imports that took
longest (python -X importtime, from the first of them).

    python benchmarks/job_startup.py [--repeats 3] [--record]

``--record`` appends the figures to docs/measurements.csv (armvae.records.measurements).
"""

import argparse
import ast
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCRIPTS = sorted((ROOT / "workflow" / "scripts").glob("*.py"))


def imports_of(script: Path) -> str:
    """The script's import statements, as source."""
    tree = ast.parse(script.read_text())
    statements = [node for node in tree.body if isinstance(node, ast.Import | ast.ImportFrom)]
    return "\n".join(ast.unparse(node) for node in statements)


def timed(command: list[str]) -> tuple[float, str]:
    """Wall seconds of one run of ``command``, and its stderr."""
    start = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True, cwd=ROOT)
    seconds = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(command[:4])} ... failed:\n{done.stderr[-2000:]}")
    return seconds, done.stderr


def slowest_imports(importtime: str, n: int = 3) -> str:
    """The ``n`` top-level imports with the largest cumulative time in -X importtime output."""
    top = [
        (int(m[1]) / 1e6, m[2])
        for m in re.finditer(r"^import time:\s+\d+ \|\s+(\d+) \| (\S+)$", importtime, re.M)
    ]
    return ", ".join(f"{name} {s:.1f} s" for s, name in sorted(top, reverse=True)[:n])


def measure(command: list[str], repeats: int) -> tuple[float, str]:
    """Median wall seconds over ``repeats`` runs, and the slowest imports of an extra one."""
    seconds = statistics.median(timed(command)[0] for _ in range(repeats))
    _, importtime = timed([command[0], "-X", "importtime", *command[1:]])
    return seconds, slowest_imports(importtime)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--record", action="store_true", help="append to docs/measurements.csv")
    args = parser.parse_args()
    rows = [
        (f"job {script.stem}", [sys.executable, "-c", imports_of(script)]) for script in SCRIPTS
    ]
    with tempfile.TemporaryDirectory() as workdir:
        dry_run = ["--snakefile", str(ROOT / "Snakefile"), "--directory", workdir, "--dry-run"]
        smoke = ["--configfile", str(ROOT / "configs" / "smoke.yaml")]
        rows.append(
            ("snakemake --dry-run (smoke)", [sys.executable, "-m", "snakemake", *dry_run, *smoke])
        )
        print(f"{'what':<30} {'seconds':>8}  slowest imports (cumulative)", flush=True)
        figures = []
        for name, command in rows:
            seconds, slowest = measure(command, args.repeats)
            print(f"{name:<30} {seconds:>8.2f}  {slowest}", flush=True)
            figures.append((name, round(seconds, 2), "s", f"slowest imports: {slowest}"))
    if args.record:
        from armvae.records.measurements import command_of, record_all

        record_all("job start-up", command_of("benchmarks/job_startup.py", sys.argv[1:]), figures)


if __name__ == "__main__":
    main()
