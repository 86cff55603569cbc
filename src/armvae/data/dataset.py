"""Robot-arm trajectory datasets (docs/method.md §3): generation, storage and loading.

A dataset is a folder of memory-mappable float32 ``.npy`` files plus ``meta.json``:

    train.npy, test.npy                (n, T, D) trajectories in physical units (metres, radians)
    train_factors.npy, test_factors.npy (n, 15) ground-truth factors, joint-major
    meta.json                          seed, sizes, arm, channels, normalisation statistics, config

Both variants draw the same factors for the same seed: ``2d`` and ``3d`` see the same motions and
differ only in whether ``z`` is observed.
"""

import contextlib
import dataclasses
import functools
import json
import os
import shutil
from collections.abc import Iterator, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Protocol, TypeVar

import numpy as np
from tqdm import tqdm

from ..config import split_sizes
from ..files import free_space, gib, nearest_existing, replacing
from ..layout import DATASET_FILES
from .kinematics import FACTOR_NAMES, FACTOR_RANGE, N_FACTORS, forward_kinematics, joint_angles

CHANNELS = {"2d": ("x", "y", "q1", "q2", "q3"), "3d": ("x", "y", "z", "q1", "q2", "q3")}
UNITS = {"x": "m", "y": "m", "z": "m", "q1": "rad", "q2": "rad", "q3": "rad"}
SPATIAL = ("x", "y", "z")  # the end-effector coordinates; the rest are joint angles
DTYPE = np.float32
CHUNK_SIZE = 2048  # trajectories per chunk: ~5 MB at T = 100, D = 6, so that it stays in cache
EVAL_BATCH = 4096  # rows per forward pass outside training: bounds memory on large splits


def spatial_channels(channels: Sequence[str]) -> list[int]:
    """Indices of the end-effector coordinates among a variant's channels."""
    return [list(channels).index(c) for c in SPATIAL if c in channels]


@dataclass(frozen=True)
class DatasetSpec:
    """Everything that determines a dataset's bytes."""

    variant: str
    n_trajectories: int
    train_fraction: float
    timesteps: int
    link_lengths: tuple[float, float]
    seed: int

    @property
    def n_train(self) -> int:
        return split_sizes(self.n_trajectories, self.train_fraction)[0]

    @property
    def channels(self) -> tuple[str, ...]:
        return CHANNELS[self.variant]


def trajectory_channels(factors: np.ndarray, spec: DatasetSpec) -> list[np.ndarray]:
    """The D channels of the trajectories of factors (n, 15): a list of float32 (n, T) arrays."""
    q = joint_angles(factors.astype(DTYPE, copy=False), spec.timesteps)
    q1, q2, q3 = q[..., 0, :], q[..., 1, :], q[..., 2, :]
    x, y, z = forward_kinematics(q1, q2, q3, spec.link_lengths)
    by_name = {"x": x, "y": y, "z": z, "q1": q1, "q2": q2, "q3": q3}
    return [by_name[name] for name in spec.channels]


def trajectories(factors: np.ndarray, spec: DatasetSpec) -> np.ndarray:
    """Trajectories of factors (n, 15) as float32 (n, T, D), channels in ``CHANNELS`` order."""
    return np.stack(trajectory_channels(factors, spec), axis=-1)


def split_factors(spec: DatasetSpec) -> tuple[np.ndarray, np.ndarray]:
    """Draw the N x 15 factors from U(-pi, pi) and split them 70/30 by a seeded permutation."""
    rng = np.random.default_rng(spec.seed)
    factors = rng.uniform(*FACTOR_RANGE, size=(spec.n_trajectories, N_FACTORS)).astype(DTYPE)
    order = rng.permutation(spec.n_trajectories)
    return factors[order[: spec.n_train]], factors[order[spec.n_train :]]


@dataclass
class ChannelMoments:
    """Per-channel count, mean, sum of squared deviations and range (low, high), mergeable over
    chunks (Chan et al.)."""

    count: int
    mean: np.ndarray
    m2: np.ndarray
    low: np.ndarray
    high: np.ndarray

    @classmethod
    def of(cls, channels: list[np.ndarray]) -> "ChannelMoments":
        """Moments of each channel array from float64 sums (values are O(1): no cancellation)."""
        values = [np.asarray(c, dtype=np.float64).ravel() for c in channels]
        sums = np.array([v.sum() for v in values])
        squares = np.array([np.dot(v, v) for v in values])
        count = len(values[0])
        low, high = np.array([v.min() for v in values]), np.array([v.max() for v in values])
        return cls(count, sums / count, squares - sums**2 / count, low, high)

    def merge(self, other: "ChannelMoments") -> "ChannelMoments":
        count = self.count + other.count
        delta = other.mean - self.mean
        mean = self.mean + delta * other.count / count
        m2 = self.m2 + other.m2 + delta**2 * self.count * other.count / count
        low, high = np.minimum(self.low, other.low), np.maximum(self.high, other.high)
        return ChannelMoments(count, mean, m2, low, high)

    @property
    def std(self) -> np.ndarray:
        return np.sqrt(self.m2 / self.count)


def write_trajectories(
    path: Path,
    factors: np.ndarray,
    spec: DatasetSpec,
    chunk_size: int,
    workers: int = 1,
    progress: bool = False,
) -> ChannelMoments:
    """Write the trajectories of ``factors`` into a ``.npy`` file, chunk by chunk.

    Each of ``workers`` threads computes a chunk and writes it at its own offset (numpy and
    ``os.pwrite`` release the GIL); the moments are merged in chunk order, so neither the bytes nor
    the statistics depend on ``workers``. At most ``workers`` chunks are in memory at once.
    """
    shape = (len(factors), spec.timesteps, len(spec.channels))
    header = {
        "descr": np.lib.format.dtype_to_descr(np.dtype(DTYPE)),
        "fortran_order": False,
        "shape": shape,
    }
    row_bytes = spec.timesteps * len(spec.channels) * np.dtype(DTYPE).itemsize

    with open(path, "wb") as fh:
        np.lib.format.write_array_header_2_0(fh, header)
        fh.flush()
        offset = fh.tell()

        def write_chunk(start: int) -> ChannelMoments:
            channels = trajectory_channels(factors[start : start + chunk_size], spec)
            block = np.stack(channels, axis=-1)
            if os.pwrite(fh.fileno(), block.data, offset + start * row_bytes) != block.nbytes:
                raise OSError(f"short write to {path} ({free_space(path)} free on its disk)")
            return ChannelMoments.of(channels)

        with ThreadPoolExecutor(max(1, workers)) as pool:
            starts = range(0, len(factors), chunk_size)
            chunks = list(
                tqdm(
                    pool.map(write_chunk, starts),
                    total=len(starts),
                    unit="chunk",
                    desc=path.name.strip(".").removesuffix(".tmp"),
                    disable=not progress,
                )
            )
    return functools.reduce(ChannelMoments.merge, chunks)


def available_memory() -> int | None:
    """Bytes of memory available to a new allocation (Linux's MemAvailable), None if unknown."""
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    return None


def required_resources(spec: DatasetSpec, chunk_size: int, workers: int) -> tuple[int, int]:
    """(disk, memory) in bytes that generating ``spec`` takes: the float32 files, and at the peak
    the float64 draw of all factors beside their float32 copy and split, the permutation and the
    chunks in flight."""
    n, row = spec.n_trajectories, spec.timesteps * len(spec.channels) * np.dtype(DTYPE).itemsize
    disk = n * (row + N_FACTORS * np.dtype(DTYPE).itemsize)
    memory = n * (N_FACTORS * (8 + 4 + 4) + 8) + 3 * max(1, workers) * chunk_size * row
    return disk, memory


def check_resources(directory: Path, spec: DatasetSpec, chunk_size: int, workers: int) -> None:
    """Refuse, with the numbers, a dataset that this machine cannot hold, before any work."""
    disk, memory = required_resources(spec, chunk_size, workers)
    free, available = shutil.disk_usage(nearest_existing(directory)).free, available_memory()
    short = []
    if disk > free:
        short.append(f"{gib(disk)} of disk in {directory} ({gib(free)} free)")
    if available is not None and memory > available:
        short.append(f"{gib(memory)} of memory ({gib(available)} available)")
    if short:
        raise MemoryError(
            f"a {spec.variant} dataset of dataset.n_trajectories {spec.n_trajectories:,} needs "
            f"{' and '.join(short)}: lower dataset.n_trajectories"
        )


def generate(
    directory: Path,
    spec: DatasetSpec,
    *,
    config_name: str,
    chunk_size: int = CHUNK_SIZE,
    workers: int = 1,
    progress: bool = False,
) -> dict:
    """Write a whole dataset into ``directory`` atomically; return its metadata.

    Every file is first written under a temporary name and renamed only when all are complete,
    ``meta.json`` last (an older dataset's is removed first), so an interrupted run never leaves a
    dataset that looks finished.
    """
    directory = Path(directory)
    check_resources(directory, spec, chunk_size, workers)
    (directory / "meta.json").unlink(missing_ok=True)  # an older dataset's: not complete now
    with contextlib.ExitStack() as stack:
        # entered meta.json first, so that it is renamed last: a folder with meta.json is complete
        tmp = {
            name: stack.enter_context(replacing(directory / name))
            for name in reversed(DATASET_FILES)
        }
        train_factors, test_factors = split_factors(spec)
        moments = write_trajectories(
            tmp["train.npy"], train_factors, spec, chunk_size, workers, progress
        )
        write_trajectories(tmp["test.npy"], test_factors, spec, chunk_size, workers, progress)
        for name, array in (
            ("train_factors.npy", train_factors),
            ("test_factors.npy", test_factors),
        ):
            with open(tmp[name], "wb") as fh:
                np.save(fh, array)
        meta = {
            "config": config_name,
            **asdict(spec),
            "n_train": len(train_factors),
            "n_test": len(test_factors),
            "channels": list(spec.channels),
            "units": [UNITS[c] for c in spec.channels],
            "factor_names": list(FACTOR_NAMES),
            "factor_range": list(FACTOR_RANGE),
            "layout": "(trajectory, timestep, channel), float32",
            "mean": moments.mean.tolist(),
            "std": moments.std.tolist(),
            "min": moments.low.tolist(),
            "max": moments.high.tolist(),
        }
        tmp["meta.json"].write_text(json.dumps(meta, indent=2) + "\n")
    return meta


@dataclass
class Dataset:
    """A loaded dataset: memory-mapped arrays plus its metadata."""

    directory: Path
    meta: dict
    train: np.ndarray
    test: np.ndarray
    train_factors: np.ndarray
    test_factors: np.ndarray

    @property
    def spec(self) -> DatasetSpec:
        """What made this dataset's bytes, from its metadata."""
        fields = {f.name: self.meta[f.name] for f in dataclasses.fields(DatasetSpec)}
        return DatasetSpec(**{**fields, "link_lengths": tuple(fields["link_lengths"])})

    def normalisation(self, kind: str) -> "Normalisation":
        """The per-channel map of ``kind`` (``training.normalisation``) from the training
        split's statistics: ``standardise`` to mean 0 and standard deviation 1, ``minmax`` to
        [0, 1], ``none`` the identity."""
        if kind not in NORMALISATIONS:
            raise ValueError(f"unknown normalisation {kind!r}: expected one of {NORMALISATIONS}")
        if kind == "none":
            n = len(self.meta["channels"])
            return Normalisation(np.zeros(n, dtype=DTYPE), np.ones(n, dtype=DTYPE))
        names = {"standardise": ("mean", "std"), "minmax": ("min", "max")}[kind]
        missing = [name for name in names if name not in self.meta]
        if missing:
            raise ValueError(
                f"{self.directory / 'meta.json'} has no per-channel {' or '.join(missing)} (an "
                f"older version wrote it): delete {self.directory} and rebuild it"
            )
        first, second = (np.asarray(self.meta[name], dtype=np.float64) for name in names)
        scale = second if kind == "standardise" else second - first
        return Normalisation(first.astype(DTYPE), scale.astype(DTYPE))


NORMALISATIONS = ("standardise", "minmax", "none")


@dataclass(frozen=True)
class Normalisation:
    """A per-channel affine map from metres and radians to the values a model reads,
    ``(x - offset) / scale``, applied to (..., D) arrays in float32."""

    offset: np.ndarray  # (D,)
    scale: np.ndarray

    def apply(self, x: np.ndarray) -> np.ndarray:
        return (x - self.offset) / self.scale

    def invert(self, x: np.ndarray) -> np.ndarray:
        return x * self.scale + self.offset


def flat_normalised(
    data: Dataset, split: str, normalisation: Normalisation, rows: np.ndarray | None = None
) -> np.ndarray:
    """One split (or the given rows of it) as the (n, T*D) float32 array of normalised values that
    a model reads, in memory."""
    array = getattr(data, split)
    x = np.array(array if rows is None else array[rows], dtype=np.float32)  # the one copy
    x -= normalisation.offset
    x /= normalisation.scale
    return x.reshape(len(x), -1)


class Rows(Protocol):
    """An array of rows: a numpy array or a torch tensor."""

    def __len__(self) -> int: ...
    def __getitem__(self, index: slice, /) -> Any: ...


R = TypeVar("R", bound=Rows)


def chunked(x: R, size: int = EVAL_BATCH) -> Iterator[R]:
    """Consecutive row slices of ``x`` of at most ``size`` rows."""
    return (x[start : start + size] for start in range(0, len(x), size))


def load(directory: Path, mmap: bool = True) -> Dataset:
    """Open a dataset folder, checking that every file is there and agrees with ``meta.json``."""
    directory = Path(directory)
    missing = [name for name in DATASET_FILES if not (directory / name).is_file()]
    if missing:
        raise FileNotFoundError(
            f"dataset {directory} is incomplete: missing {', '.join(missing)}; "
            f"rebuild it with `snakemake --cores 2 {directory / 'meta.json'}`"
        )
    try:
        meta = json.loads((directory / "meta.json").read_text())
    except json.JSONDecodeError as err:
        raise ValueError(
            f"{directory / 'meta.json'} is not valid JSON ({err}); delete the "
            "dataset folder and rebuild it"
        ) from err
    n_channels = len(CHANNELS[meta["variant"]])
    expected = {
        "train": (meta["n_train"], meta["timesteps"], n_channels),
        "test": (meta["n_test"], meta["timesteps"], n_channels),
        "train_factors": (meta["n_train"], N_FACTORS),
        "test_factors": (meta["n_test"], N_FACTORS),
    }
    arrays = {}
    for name, shape in expected.items():
        path = directory / f"{name}.npy"
        try:
            array = np.load(path, mmap_mode="r" if mmap else None)
        except (ValueError, OSError) as err:
            raise ValueError(
                f"{path} cannot be read as a .npy array ({err}); the dataset is "
                "corrupt: delete the folder and rebuild it"
            ) from err
        if array.shape != shape or array.dtype != DTYPE:
            raise ValueError(
                f"{path} holds {array.dtype} {array.shape}, meta.json expects "
                f"{np.dtype(DTYPE)} {shape}: the dataset is corrupt or mixed from "
                "two runs; delete the folder and rebuild it"
            )
        arrays[name] = array
    return Dataset(directory, meta, **arrays)
