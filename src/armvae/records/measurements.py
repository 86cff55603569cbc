"""Measurements as data: every figure the docs quote about speed or time is a row of
``docs/measurements.csv`` (when, at which commit, on which machine, by which command, what, the
value and its unit), appended by the benchmark scripts (``--record``) and rendered into the
tables of ``docs/benchmarks.md`` (``python -m armvae measurements render``). The tables show the
latest record of each figure per machine; the history stays in the CSV.
"""

import csv
import re
from dataclasses import asdict, dataclass, fields
from datetime import date
from pathlib import Path
from typing import Any

from .archive import CPU_FLAGS, Machine, commit_of

ROOT = Path(__file__).resolve().parents[3]
CSV = ROOT / "docs" / "measurements.csv"
PAGE = ROOT / "docs" / "benchmarks.md"
UNKNOWN = "unknown"
# The generated part of docs/benchmarks.md lies between these two lines.
BEGIN = (
    "<!-- measurements: generated from docs/measurements.csv by "
    "`python -m armvae measurements render`; edit the CSV, not this part -->"
)
END = "<!-- end measurements -->"
# The CPU flags that tell machines apart in the tables: all of CPU_FLAGS but AVX2, which every
# machine measured has; the CSV keeps every flag of CPU_FLAGS.
FLAG_NAMES = {flag: name for flag, name in CPU_FLAGS.items() if flag != "avx2"}
HEADER = ["| figure | value | date | commit | command | note |", "|---|---|---|---|---|---|"]


@dataclass(frozen=True)
class Measurement:
    """One figure: ``value`` ``unit`` of ``what``, measured by ``command`` (``benchmark`` names
    the table it belongs to). ``cpu``, ``flags`` (space-separated, among
    armvae.records.archive.CPU_FLAGS; ``none``) and ``cores`` describe the machine; any field that
    is not known is ``unknown``."""

    date: str
    commit: str
    cpu: str
    flags: str
    cores: str
    benchmark: str
    command: str
    what: str
    value: float
    unit: str
    note: str = ""

    @classmethod
    def here(
        cls, benchmark: str, command: str, what: str, value: float, unit: str, note: str = ""
    ) -> "Measurement":
        """A figure measured now, on this machine, in this checkout (whose commit is clean
        whatever the records file holds: an earlier figure of the same sitting is no change to
        what is measured)."""
        machine = Machine.this()
        return cls(
            date=date.today().isoformat(),
            commit=commit_of(ROOT, ignoring=CSV),
            cpu=machine.cpu,
            flags=" ".join(machine.flags) or "none",
            cores=str(machine.cores),
            benchmark=benchmark,
            command=command,
            what=what,
            value=float(value),
            unit=unit,
            note=note,
        )

    @property
    def machine(self) -> str:
        """The machine in words: its CPU, which of FLAG_NAMES it has, its cores."""
        if self.flags == UNKNOWN:
            flags = "flags unknown"
        else:
            named = [name for flag, name in FLAG_NAMES.items() if flag in self.flags.split()]
            *others, last = FLAG_NAMES.values()
            flags = ", ".join(named) or f"no {', '.join(others)} or {last}"
        cpu = "CPU unknown" if self.cpu == UNKNOWN else self.cpu
        cores = "cores unknown" if self.cores == UNKNOWN else f"{self.cores} cores"
        return f"{cpu} ({flags}; {cores})"


FIELDS = [field.name for field in fields(Measurement)]


def number(value: float) -> str:
    """``value`` as the CSV holds it: an integer without a decimal point, else the shortest
    decimal that reads back as the same float."""
    return str(int(value)) if float(value).is_integer() else repr(float(value))


def append(record: Measurement, path: Path | str = CSV) -> None:
    """Add ``record`` as the last row of the CSV at ``path`` (with the header, if it is new)."""
    path = Path(path)
    new = not path.exists() or path.stat().st_size == 0
    with path.open("a", newline="") as file:
        writer = csv.DictWriter(file, FIELDS, lineterminator="\n")
        if new:
            writer.writeheader()
        writer.writerow(asdict(record) | {"value": number(record.value)})


def read(path: Path | str = CSV) -> list[Measurement]:
    """Every record of the CSV at ``path``, in its order."""
    with Path(path).open(newline="") as file:
        rows: list[dict[str, Any]] = list(csv.DictReader(file))
    return [Measurement(**(row | {"value": float(row["value"])})) for row in rows]


def shown(value: float, unit: str) -> str:
    """A value with its unit as a table shows it: thousands separated; seconds from a minute
    on as minutes and seconds."""
    if unit == "s" and value >= 60:
        minutes, seconds = divmod(round(value), 60)
        return f"{minutes} min {seconds} s" if seconds else f"{minutes} min"
    text = f"{int(value):,}" if float(value).is_integer() else f"{value:,}"
    return f"{text} {unit}".rstrip()


def latest(records: list[Measurement]) -> list[Measurement]:
    """The latest record of each (benchmark, machine, figure), in the order each first appears;
    a dated record is later than an undated one, and of two on one date the later row wins."""
    keys: dict[tuple, Measurement] = {}
    for record in records:
        key = (record.benchmark, record.machine, record.what)
        old = keys.get(key)
        if old is None or _when(record) >= _when(old):
            keys[key] = record
    return list(keys.values())


def _when(record: Measurement) -> tuple[bool, str]:
    return (record.date != UNKNOWN, record.date)


def _short(commit: str) -> str:
    """A commit as the tables show it: 7 digits, and ``-dirty`` where the checkout had changes."""
    if commit == UNKNOWN:
        return commit
    return commit[:7] + ("-dirty" if commit.endswith("-dirty") else "")


def _code(text: str) -> str:
    return text if text == UNKNOWN else f"`{text}`"


def _cell(text: str) -> str:
    return text.replace("|", "\\|") if text else ""


def render(path: Path | str = CSV) -> str:
    """The generated part of docs/benchmarks.md: per benchmark a section, per machine a table of
    its figures (the latest record of each), with the date, commit and command of each."""
    lines = [BEGIN, ""]
    records = latest(read(path))
    for benchmark in dict.fromkeys(r.benchmark for r in records):
        lines += [f"### {benchmark}", ""]
        mine = [r for r in records if r.benchmark == benchmark]
        for machine in dict.fromkeys(r.machine for r in mine):
            lines += [f"On {machine}:", ""]
            lines += HEADER
            for r in (r for r in mine if r.machine == machine):
                commit, command = (_code(x) for x in (_short(r.commit), r.command))
                cells = [r.what, shown(r.value, r.unit), r.date, commit, command, r.note]
                lines.append("| " + " | ".join(_cell(c) for c in cells) + " |")
            lines.append("")
    return "\n".join(lines + [END]) + "\n"


def rewrite(page: str, generated: str) -> str:
    """``page`` with its generated part (from BEGIN to END) replaced by ``generated``."""
    pattern = re.compile(re.escape(BEGIN) + r".*?" + re.escape(END) + r"\n?", re.DOTALL)
    if not pattern.search(page):
        raise ValueError(f"the page has no generated part: no line {BEGIN!r} ... {END!r}")
    return pattern.sub(lambda _: generated, page, count=1)


def command_of(script: str, argv: list[str]) -> str:
    """The command line of a benchmark script as the CSV records it: without ``--record``."""
    return " ".join(["python", script, *(arg for arg in argv if arg != "--record")])


def record_all(
    benchmark: str,
    command: str,
    figures: list[tuple[str, float, str, str]],
    path: Path | str = CSV,
) -> None:
    """Append each ``(what, value, unit, note)`` of ``figures`` as measured now, here: every
    record made before the first is written, so that none names the checkout dirty for the
    rows this very call appends."""
    records = [Measurement.here(benchmark, command, *figure) for figure in figures]
    for record in records:
        append(record, path)
    print(f"recorded {len(figures)} figures in {path}")
