"""A finished study kept as data in the repository (``docs/results/<study>/``), since the results
folder is scratch space: its metrics table (final and snapshot rows), its tables as Markdown, its
figures as PNG, and ``study.json`` with the config, the commit, the date and the machine. No
weights: an archive is a few MB. The budget curves (armvae.report.budget) and the docs read
archives.
"""

import json
import os
import platform
import shutil
import subprocess
from collections.abc import Iterable
from dataclasses import asdict, dataclass
from datetime import UTC, datetime
from pathlib import Path

import pandas as pd
from PIL import Image

from ..config import split_sizes
from ..files import read_json
from ..layout import ARCHIVED_METRICS, STUDY_FILE

# The CPU features that decide which precision is fast (the first two: armvae.train.precision's
# fast_bf16 asks torch for them) and how wide the vectors are, by /proc/cpuinfo flag -> name
CPU_FLAGS = {
    "amx_bf16": "AMX-BF16",
    "avx512_bf16": "AVX512-BF16",
    "avx512f": "AVX-512",
    "avx2": "AVX2",
}


@dataclass(frozen=True)
class Machine:
    """What a measurement ran on: the CPU model, the flags among CPU_FLAGS it has, its cores."""

    cpu: str
    flags: tuple[str, ...]
    cores: int

    @classmethod
    def this(cls) -> "Machine":
        cpu, flags = platform.processor() or platform.machine(), set()
        cpuinfo = Path("/proc/cpuinfo")
        if cpuinfo.exists():
            for line in cpuinfo.read_text().splitlines():
                key, _, value = line.partition(":")
                if key.strip() == "model name":
                    cpu = value.strip()
                elif key.strip() == "flags":
                    flags = set(value.split())
        return cls(cpu, tuple(f for f in CPU_FLAGS if f in flags), os.cpu_count() or 1)


def commit_of(folder: Path | str, ignoring: Path | str | None = None) -> str:
    """The git commit of the checkout that holds ``folder``, with ``-dirty`` where it has
    uncommitted changes to tracked files other than those under ``ignoring`` (an archive being
    replaced, which Snakemake deletes before the job that writes it); ``unknown`` outside a git
    checkout."""

    def git(*args: str) -> str:
        return subprocess.run(
            ["git", "-C", str(folder), *args], capture_output=True, text=True, check=True
        ).stdout.strip()

    try:
        commit = git("rev-parse", "HEAD")
        top = Path(git("rev-parse", "--show-toplevel"))
        spec = []  # the whole checkout, less ``ignoring`` where it lies inside it
        if ignoring is not None and Path(ignoring).resolve().is_relative_to(top):
            spec = ["--", ":(top)", f":(top,exclude){Path(ignoring).resolve().relative_to(top)}"]
        dirty = git("status", "--porcelain", "--untracked-files=no", *spec)
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return f"{commit}-dirty" if dirty else commit


@dataclass(frozen=True)
class Study:
    """An archived study: its name, the config that produced it, where and when."""

    name: str
    config: dict
    commit: str
    date: str  # ISO 8601, UTC
    machine: Machine

    @property
    def n_train(self) -> int:
        """Training trajectories per epoch: trajectories seen = epochs x this."""
        data = self.config["dataset"]
        return split_sizes(data["n_trajectories"], data["train_fraction"])[0]


def write_archive(
    folder: Path | str,
    study: Study,
    tables: Iterable[Path | str],
    figures: Iterable[Path | str],
    metrics_tables: Iterable[Path | str],
) -> None:
    """``folder`` anew: ``study.json``, each metrics table under its own name, the tables under
    ``tables/`` and the figures under ``figures/``; built beside it and swapped in whole."""
    folder = Path(folder)
    staging = folder.with_name(f".{folder.name}.tmp")
    shutil.rmtree(staging, ignore_errors=True)
    for sub, paths in (("tables", tables), ("figures", figures), (".", metrics_tables)):
        (staging / sub).mkdir(parents=True, exist_ok=True)
        for path in paths:
            keep = compact_png if Path(path).suffix == ".png" else shutil.copyfile
            keep(path, staging / sub / Path(path).name)
    record = asdict(study) | {"machine": asdict(study.machine)}
    (staging / STUDY_FILE).write_text(json.dumps(record, indent=2) + "\n")
    old = folder.with_name(f".{folder.name}.old")
    if folder.exists():
        folder.rename(old)
    staging.rename(folder)
    shutil.rmtree(old, ignore_errors=True)


def compact_png(source: Path | str, target: Path | str) -> None:
    """A figure in 256 colours: a third of the bytes, the same to a reader (flat colours and
    anti-aliased text), so that the archives stay a few MB."""
    with Image.open(source) as image:
        image.convert("RGB").quantize(256, method=Image.Quantize.MEDIANCUT).save(
            target, optimize=True
        )


def load_study(folder: Path | str) -> Study:
    """The ``study.json`` of an archive; a folder without one is named."""
    path = Path(folder) / STUDY_FILE
    if not path.exists():
        raise FileNotFoundError(f"{folder} is not a study archive: it has no {STUDY_FILE}")
    record = read_json(path)
    machine = record.pop("machine")
    return Study(
        **record, machine=Machine(machine["cpu"], tuple(machine["flags"]), machine["cores"])
    )


def load_metrics(folder: Path | str) -> pd.DataFrame:
    """An archive's metrics table (every run's final and snapshot rows)."""
    return pd.read_csv(Path(folder) / ARCHIVED_METRICS)


# What a study's archives at other seeds may differ in: its name, its results folder, its seeds
# and its extra seeds (an archive at seed 1 need not train again what another's extra seeds hold)
SEED_KEYS = (("name",), ("results",), ("training", "seeds"), ("training", "extra_seeds"))


def seedless(config: dict) -> dict:
    """The config less what its study's archives at other seeds differ in (``SEED_KEYS``)."""
    rest = json.loads(json.dumps(config))
    for *path, key in SEED_KEYS:
        node = rest
        for part in path:
            node = node.get(part, {})
        node.pop(key, None)
    return rest


def join_seeds(folders: Iterable[Path | str]) -> dict[str, list[Path]]:
    """Archived studies grouped into studies: archives whose configs differ only in their
    seeds (``seedless``) are one study, named after the first of them by name
    (``budget-weighted`` for it and ``budget-weighted-seed1``); its archives, in that order.
    Two archives of one study that share a seed are refused: they would count it twice."""
    studies: dict[str, list[Path]] = {}
    keys: dict[str, str] = {}
    loaded = sorted(((Path(f), load_study(f)) for f in folders), key=lambda p: p[1].name)
    for folder, study in loaded:
        key = json.dumps(seedless(study.config), sort_keys=True)
        name = keys.setdefault(key, study.name)
        studies.setdefault(name, []).append(folder)
    for name, members in studies.items():
        seeds = [s for f in members for s in load_study(f).config["training"].get("seeds", [0])]
        if len(seeds) != len(set(seeds)):
            raise ValueError(
                f"the archives {', '.join(map(str, members))} of study {name} share a seed "
                f"(seeds {seeds}): each seed must be archived once"
            )
    return studies


def now() -> str:
    return datetime.now(UTC).isoformat(timespec="seconds")
