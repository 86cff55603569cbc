"""Measurements as data: docs/measurements.csv, its records, and docs/benchmarks.md's tables
rendered from it (armvae.records.measurements)."""

import math
import re
from dataclasses import replace

import pytest
from helpers import ROOT

from armvae.__main__ import main
from armvae.records import measurements
from armvae.records.archive import CPU_FLAGS, Machine
from armvae.records.measurements import Measurement, append, read, render, rewrite

AMX = {"cpu": "Xeon Max", "flags": "amx_bf16 avx512_bf16 avx512f avx2", "cores": "2"}
EPYC = {"cpu": "AMD EPYC", "flags": "avx2", "cores": "2"}


def record(date, what, value, machine=AMX, benchmark="speed", command="python b.py", **fields):
    fields = {"commit": "0123456789abcdef", "unit": "s", "note": ""} | fields
    where = {key: machine[key] for key in ("cpu", "flags", "cores")}
    what = {"benchmark": benchmark, "command": command, "what": what, "value": value}
    return Measurement(date, **where, **what, **fields)


def test_the_benchmarks_page_is_in_step_with_the_measurements():
    page = measurements.PAGE.read_text()
    assert rewrite(page, render(measurements.CSV)) == page, (
        "docs/benchmarks.md is out of step with docs/measurements.csv: "
        "run python -m armvae measurements render"
    )


def test_every_record_says_when_where_and_what():
    records = read(measurements.CSV)
    assert records
    for r in records:
        assert r.date == "unknown" or re.fullmatch(r"\d{4}-\d{2}-\d{2}", r.date), r
        assert r.commit == "unknown" or re.fullmatch(r"[0-9a-f]{7,40}(-dirty)?", r.commit), r
        assert r.flags in ("unknown", "none") or set(r.flags.split()) <= set(CPU_FLAGS), r
        assert r.cores == "unknown" or r.cores.isdigit(), r
        assert r.benchmark and r.command and r.what and r.unit and math.isfinite(r.value), r


def test_append_writes_the_header_once_then_one_row_per_record(tmp_path):
    path = tmp_path / "measurements.csv"
    first = record("2026-12-17", "wall time", 651.0, note="fresh clone, 240 jobs")
    second = record("unknown", "ratio", 0.09, machine=EPYC, commit="unknown", unit="x")
    append(first, path)
    append(second, path)
    assert path.read_text() == (
        "date,commit,cpu,flags,cores,benchmark,command,what,value,unit,note\n"
        "2026-12-17,0123456789abcdef,Xeon Max,amx_bf16 avx512_bf16 avx512f avx2,2,speed,"
        'python b.py,wall time,651,s,"fresh clone, 240 jobs"\n'
        "unknown,unknown,AMD EPYC,avx2,2,speed,python b.py,ratio,0.09,x,\n"
    )
    assert read(path) == [first, second]


def test_a_record_made_here_names_this_machine_and_checkout(monkeypatch):
    monkeypatch.setattr(measurements.Machine, "this", lambda: Machine("AMD EPYC", ("avx2",), 2))

    def commit_of(folder, ignoring):
        assert ignoring == measurements.CSV  # the records file is not what is measured
        return "abc1234-dirty"

    monkeypatch.setattr(measurements, "commit_of", commit_of)
    here = Measurement.here("speed", "python b.py", "wall time", 3, "s", "a note")
    assert (here.cpu, here.flags, here.cores, here.commit) == (
        "AMD EPYC",
        "avx2",
        "2",
        "abc1234-dirty",
    )
    assert re.fullmatch(r"\d{4}-\d{2}-\d{2}", here.date) and here.value == 3.0
    flagless = replace(here, flags="none")
    assert (
        flagless.machine
        == here.machine
        == "AMD EPYC (no AMX-BF16, AVX512-BF16 or AVX-512; 2 cores)"
    )


def test_the_tables_show_the_latest_record_of_each_figure_per_machine(tmp_path):
    path = tmp_path / "measurements.csv"
    for r in (
        record("2026-12-14", "wall time", 700.0),
        record("unknown", "wall time", 9999.0, commit="unknown"),  # undated: older than any date
        record("2026-12-16", "wall time", 3144.0, machine=EPYC, command="snakemake --cores 2"),
        record("2026-12-17", "wall time", 651.0, commit="fedcba9876543210-dirty", note="fresh"),
        record("2026-12-17", "throughput", 37752.0, unit="samples/s"),
        record("2026-12-17", "wall time", 4.5, benchmark="start-up", command="unknown"),
        record("2026-12-16", "throughput", 1e3, unit="samples/s"),  # older than the row above
    ):
        append(r, path)
    assert render(path) == "\n".join(
        [
            measurements.BEGIN,
            "",
            "### speed",
            "",
            "On Xeon Max (AMX-BF16, AVX512-BF16, AVX-512; 2 cores):",
            "",
            *measurements.HEADER,
            "| wall time | 10 min 51 s | 2026-12-17 | `fedcba9-dirty` | `python b.py` | fresh |",
            "| throughput | 37,752 samples/s | 2026-12-17 | `0123456` | `python b.py` |  |",
            "",
            "On AMD EPYC (no AMX-BF16, AVX512-BF16 or AVX-512; 2 cores):",
            "",
            *measurements.HEADER,
            "| wall time | 52 min 24 s | 2026-12-16 | `0123456` | `snakemake --cores 2` |  |",
            "",
            "### start-up",
            "",
            "On Xeon Max (AMX-BF16, AVX512-BF16, AVX-512; 2 cores):",
            "",
            *measurements.HEADER,
            "| wall time | 4.5 s | 2026-12-17 | `0123456` | unknown |  |",
            "",
            measurements.END,
            "",
        ]
    )


@pytest.mark.parametrize(
    ("value", "unit", "shown"),
    [(60.0, "s", "1 min"), (59.5, "s", "59.5 s"), (0.09, "x", "0.09 x"), (106049.0, "", "106,049")],
)
def test_values_are_shown_with_their_units(value, unit, shown):
    assert measurements.shown(value, unit) == shown


def test_the_command_rewrites_only_the_generated_part(tmp_path, capsys):
    path, page = tmp_path / "measurements.csv", tmp_path / "benchmarks.md"
    append(record("2026-12-17", "wall time", 651.0), path)
    stale = f"# Benchmarks\n\nprose\n\n{measurements.BEGIN}\nold\n{measurements.END}\nafter\n"
    page.write_text(stale)
    arguments = ["measurements", "render", "--csv", str(path), "--page", str(page)]
    assert main([*arguments, "--check"]) == 1 and page.read_text() == stale
    assert main(arguments) == 0
    assert page.read_text() == f"# Benchmarks\n\nprose\n\n{render(path)}after\n"
    assert main([*arguments, "--check"]) == 0
    page.write_text("# Benchmarks without the markers\n")
    assert main(arguments) == 2 and "no generated part" in capsys.readouterr().err


def test_a_benchmark_records_its_command_without_the_record_flag():
    command = measurements.command_of("benchmarks/job_startup.py", ["--repeats", "3", "--record"])
    assert command == "python benchmarks/job_startup.py --repeats 3"


# Where no measured time may stand: a figure about speed or time is a record of
# docs/measurements.csv, shown in docs/benchmarks.md; these files link there.
NO_TIMINGS = ["README.md", "CHANGELOG.md", "config.yaml", "pyproject.toml", "docs/method.md"]
NO_TIMINGS += ["docs/workflow.md", "docs/reliability.md"]
NO_TIMINGS += [str(p.relative_to(ROOT)) for p in sorted((ROOT / "profiles").glob("*/config.yaml"))]
NO_TIMINGS += [str(p.relative_to(ROOT)) for p in sorted((ROOT / "configs").glob("*.yaml"))]
TIMING = re.compile(r"\d\s*(s|sec|seconds?|min|minutes?|h|hours?)\b|samples/s|GFLOP/s")


@pytest.mark.parametrize("name", NO_TIMINGS)
def test_no_measured_time_stands_outside_the_measurements(name):
    text = (ROOT / name).read_text()
    # the profiles' limits are settings, not measurements: `runtime: 30  # minutes`
    settings = r"runtime: \d+\s+# minutes|latency-wait: \d+\s+# seconds|timespan: \d+/\d+s"
    text = re.sub(settings, "", text)
    found = [m.group(0) for m in TIMING.finditer(text)]
    assert not found, f"{name} states a time {found}: make it a row of docs/measurements.csv"
