"""Every file a finished study holds, checked: each missing or damaged one named with what it
belongs to (``results/runs/2d/ae/seed0/history.csv: cut to its header (run 2d/ae/seed0)``).

``python -m armvae status`` prints what ``study_problems`` finds, and the Snakefile repairs it
before Snakemake plans (armvae.repair): Snakemake rebuilds neither a missing file whose readers
are up to date nor a file cut short. Readable here means what can be judged without reading a
file whole: JSON that parses, a ``.npy`` array as long as its header says, ``model.pt`` a whole
zip archive (as ``torch.save`` writes it; its tensors are read when it is loaded), a history with
a row per epoch that run.json records. Standard library only, as the Snakefile imports it.
"""

import ast
import csv
import json
import math
import re
import zipfile
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path

from .layout import (
    DATASET_FILES,
    DATASET_META,
    METRICS_JSON,
    METRICS_TABLE,
    REFERENCE_METRICS,
    SENSITIVITY_TABLE,
    RunFiles,
)
from .study import BASELINE, Run, expand_runs

MISSING = "missing"


@dataclass(frozen=True)
class Problem:
    """A file (or a folder of them) that a finished study should hold, missing or damaged;
    ``outputs`` are the workflow's files it stands for, ``readers`` the files made from it."""

    path: Path
    what: str  # MISSING, or how it is damaged
    owner: str  # what it belongs to: "run 2d/ae/seed0", "dataset 2d"
    outputs: tuple[Path, ...]
    readers: tuple[Path, ...] = ()

    def __str__(self) -> str:
        return f"{self.path}: {self.what} ({self.owner})"

    @property
    def missing(self) -> bool:
        return self.what == MISSING

    @property
    def lost(self) -> bool:
        """Missing while what is made from it is there: Snakemake, which rebuilds a missing file
        only for a reader that needs to run, would leave it missing."""
        return self.missing and any(reader.exists() for reader in self.readers)


def json_damage(path: Path) -> str | None:
    """How a JSON file is damaged (None where it parses)."""
    try:
        json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError):
        return "empty" if path.stat().st_size == 0 else "not valid JSON (cut short or overwritten)"
    return None


NPY_MAGIC = b"\x93NUMPY"
NPY_TYPE = re.compile(r"^[<>|=]?([a-zA-Z])(\d+)$")  # "<f4": a simple type and its byte size


def npy_damage(path: Path) -> str | None:
    """How a ``.npy`` array file is damaged: its header unreadable, or the file shorter than
    the header's shape and type say (None where it is whole)."""
    with open(path, "rb") as f:
        start = f.read(8)
        if len(start) < 8 or start[:6] != NPY_MAGIC:
            return "not a NumPy array file"
        width = 2 if start[6] == 1 else 4
        length = int.from_bytes(f.read(width), "little")
        try:
            header = ast.literal_eval(f.read(length).decode("latin1"))
            shape, descr = tuple(header["shape"]), header["descr"]
        except (ValueError, SyntaxError, KeyError, TypeError):
            return "its header is damaged"
    kind = NPY_TYPE.match(descr) if isinstance(descr, str) else None
    if kind is None:
        return None  # a structured type: its size is not judged here
    item = int(kind[2]) * (4 if kind[1] == "U" else 1)
    expected, size = 8 + width + length + math.prod(shape) * item, path.stat().st_size
    return f"cut short ({size} of {expected} bytes)" if size < expected else None


def zip_damage(path: Path) -> str | None:
    """How a ``torch.save`` file (a zip archive) is damaged: cut short, its directory is gone."""
    try:
        with zipfile.ZipFile(path) as archive:
            names = archive.namelist()
    except (zipfile.BadZipFile, OSError):
        return "not a whole checkpoint (cut short or overwritten)"
    return None if any(n.endswith("data.pkl") for n in names) else "not a torch checkpoint"


def rows(path: Path) -> int | None:
    """Data rows of a CSV file below its header (None where it has no header); ValueError
    where it is not a CSV table (NUL bytes, binary content)."""
    with open(path, newline="", errors="replace") as f:
        try:
            lines = list(csv.reader(f))
        except csv.Error as err:
            raise ValueError(f"not a CSV table ({err})") from None
    return len(lines) - 1 if lines else None


def epochs_recorded(summary: Path) -> int | None:
    """The epochs a run's run.json says it completed (None where it cannot say)."""
    try:
        epochs = json.loads(summary.read_text()).get("epochs_completed")
    except (OSError, ValueError, AttributeError):
        return None
    return epochs if isinstance(epochs, int) else None


def history_damage(history: Path, summary: Path) -> str | None:
    """How a history is damaged: no header, or fewer or more rows than run.json's epochs (at
    least one row where run.json cannot say: a run that diverged in its first epoch has none)."""
    try:
        found, expected = rows(history), epochs_recorded(summary)
    except ValueError as err:
        return str(err)
    if found is None:
        return "empty"
    if found == 0 and expected != 0:
        return "cut to its header"
    if expected is not None and found != expected:
        return f"{found} rows where its run.json records {expected} epochs"
    return None


def table_damage(path: Path) -> str | None:
    """How a table is damaged: empty, or a header without rows."""
    try:
        found = rows(path)
    except ValueError as err:
        return str(err)
    return "empty" if found is None else "cut to its header" if found == 0 else None


Damage = Callable[[Path], str | None]  # how a file that is there is damaged (None: it is whole)


def file_problems(
    files: Mapping[Path, Damage], owner: str, readers: tuple[Path, ...]
) -> Iterator[Problem]:
    """Each of ``files`` missing or damaged."""
    for path, damage in files.items():
        what = MISSING if not path.is_file() else damage(path)
        if what:
            yield Problem(path, what, owner, (path,), readers)


def folder_problems(
    folder: Path, files: Mapping[Path, Damage], owner: str, readers: tuple[Path, ...]
) -> Iterator[Problem]:
    """A folder's files each missing or damaged, or the folder once where it is missing."""
    if folder.is_dir():
        yield from file_problems(files, owner, readers)
    else:
        yield Problem(folder, MISSING, owner, tuple(files), readers)


@dataclass(frozen=True)
class StudyFiles:
    """Where a config's study keeps its files (armvae.layout), below its results folder."""

    results: Path

    def dataset(self, variant: str) -> Path:
        return self.results / "data" / variant

    def run(self, run: Run) -> RunFiles:
        return RunFiles.in_folder(self.results / "runs" / run.folder)

    def reference(self, variant: str, encoder: str) -> Path:
        name = REFERENCE_METRICS.format(variant=variant, reference=encoder)
        return self.results / "references" / name

    def table(self, run: Run) -> Path:
        """The table that gathers a run's metrics: the study's, or the sensitivity study's."""
        return self.results / (METRICS_TABLE if run.setting == BASELINE else SENSITIVITY_TABLE)


def dataset_problems(where: StudyFiles, variant: str, config: dict) -> Iterator[Problem]:
    """A dataset's meta.json and arrays, read by its variant's runs and reference encoders."""
    folder = where.dataset(variant)
    files: dict[Path, Damage] = {folder / name: npy_damage for name in DATASET_FILES}
    files[folder / DATASET_META] = json_damage
    runs = [where.run(run) for run in expand_runs(config) if run.variant == variant]
    readers = tuple(path for run in runs for path in (run.model, run.metrics))
    readers += tuple(where.reference(variant, e) for e in config["references"]["encoders"])
    yield from folder_problems(folder, files, f"dataset {variant}", readers)


def run_problems(where: StudyFiles, run: Run) -> Iterator[Problem]:
    """A run's training outputs and its metrics, read by its metrics and the metrics table."""
    files = where.run(run)
    damage: dict[Path, Damage] = {
        files.model: zip_damage,
        files.history: lambda path: history_damage(path, files.summary),
        files.summary: json_damage,
        files.metrics: json_damage,
    }
    readers = (files.metrics, where.table(run))
    yield from folder_problems(files.model.parent, damage, f"run {run.folder}", readers)


def study_problems(config: dict) -> list[Problem]:
    """Every output a finished study of ``config`` holds that is missing or damaged: datasets,
    runs, reference encoders' metrics, then the metrics table."""
    where = StudyFiles(Path(config["results"]))
    problems = [p for v in config["variants"] for p in dataset_problems(where, v, config)]
    problems += [p for run in expand_runs(config) for p in run_problems(where, run)]
    table = where.results / METRICS_TABLE
    for variant in config["variants"]:
        for encoder in config["references"]["encoders"]:
            reference = {where.reference(variant, encoder): json_damage}
            owner = f"reference encoder {variant}/{encoder}"
            problems += file_problems(reference, owner, (table,))
    tables: dict[Path, Damage] = {table: table_damage, where.results / METRICS_JSON: json_damage}
    problems += file_problems(tables, "the metrics table", ())
    return problems


def begun(config: dict) -> bool:
    """Whether a study has made anything yet (a dataset, a run, a reference, a table)."""
    results = Path(config["results"])
    return any((results / name).exists() for name in ("data", "runs", "references", METRICS_TABLE))


SHOWN = 5  # files not made yet named by status; a study under way has many


def status_lines(config: dict) -> tuple[list[str], int]:
    """What ``python -m armvae status`` says of a study's files, and its exit status: 1 where a
    study that has begun misses a file or holds a damaged one, else 0. The damaged and the lost
    (missing while what is made from it is there) are each named; of the files not made yet,
    which a study under way has many of and the runs' line above counts, the first few."""
    if not begun(config):
        return [f"{config['results']}: not started (no dataset, run or table yet)"], 0
    problems = study_problems(config)
    if not problems:
        return ["every file of the study is there and readable"], 0
    damaged = [p for p in problems if not p.missing]
    lost = [p for p in problems if p.lost]
    to_make = [p for p in problems if p.missing and not p.lost]
    head = f"files: {len(damaged)} damaged, {len(lost)} lost, {len(to_make)} not made yet"
    lines = [head, *(f"  {p}" for p in damaged + lost)]
    lines += [f"  {p.path}: not made yet ({p.owner})" for p in to_make[:SHOWN]]
    if len(to_make) > SHOWN:
        lines.append(f"  ... and {len(to_make) - SHOWN} more not made yet")
    return lines, 1
