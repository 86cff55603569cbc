from pathlib import Path

import numpy as np
import pytest

from armvae.data import dataset
from armvae.data.dataset import DatasetSpec, generate, load
from armvae.data.kinematics import forward_kinematics
from armvae.layout import DATASET_FILES

SPEC = DatasetSpec(
    "3d", n_trajectories=1000, train_fraction=0.7, timesteps=100, link_lengths=(0.5, 0.5), seed=3
)


def build(tmp_path: Path, spec=SPEC, name="data", **kwargs) -> dataset.Dataset:
    generate(tmp_path / name, spec, config_name="test", **kwargs)
    return load(tmp_path / name)


@pytest.fixture(scope="module")
def data3d(tmp_path_factory):
    return build(tmp_path_factory.mktemp("d3"))


@pytest.fixture(scope="module")
def data2d(tmp_path_factory):
    return build(tmp_path_factory.mktemp("d2"), DatasetSpec(**{**SPEC.__dict__, "variant": "2d"}))


def file_bytes(directory: Path) -> dict:
    return {name: (directory / name).read_bytes() for name in DATASET_FILES}


def test_same_seed_and_n_give_identical_bytes_whatever_the_threads(tmp_path):
    a = build(tmp_path, name="a", chunk_size=77, workers=1)
    b = build(tmp_path, name="b", chunk_size=77, workers=2)
    assert file_bytes(a.directory) == file_bytes(b.directory)


def test_chunking_changes_only_the_last_digits_of_the_statistics(tmp_path, data3d):
    other = build(tmp_path, chunk_size=77)
    np.testing.assert_array_equal(other.train, data3d.train)
    np.testing.assert_allclose(other.meta["std"], data3d.meta["std"], rtol=1e-13)


def test_another_seed_gives_other_data(tmp_path, data3d):
    other = build(tmp_path, DatasetSpec(**{**SPEC.__dict__, "seed": 4}))
    assert not np.array_equal(other.train_factors, data3d.train_factors)


def test_split_sizes_and_no_overlap(data3d):
    assert data3d.train.shape == (700, 100, 6) and data3d.test.shape == (300, 100, 6)
    assert data3d.train_factors.shape == (700, 15) and data3d.test_factors.shape == (300, 15)
    train = {row.tobytes() for row in np.asarray(data3d.train_factors)}
    test = {row.tobytes() for row in np.asarray(data3d.test_factors)}
    assert len(train) == 700 and len(test) == 300 and not train & test


def test_files_are_memory_mapped_float32(data3d):
    assert isinstance(data3d.train, np.memmap) and data3d.train.dtype == np.float32


def test_normalisation_statistics_are_the_training_splits(data3d):
    flat = np.asarray(data3d.train, dtype=np.float64).reshape(-1, 6)
    np.testing.assert_allclose(data3d.meta["mean"], flat.mean(axis=0), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(data3d.meta["std"], flat.std(axis=0), rtol=1e-9)
    test_mean = np.asarray(data3d.test, dtype=np.float64).reshape(-1, 6).mean(axis=0)
    assert not np.allclose(data3d.meta["mean"], test_mean, rtol=1e-6)
    np.testing.assert_array_equal(data3d.meta["min"], flat.min(axis=0))
    np.testing.assert_array_equal(data3d.meta["max"], flat.max(axis=0))


@pytest.mark.parametrize("kind", ["standardise", "minmax", "none"])
def test_each_normalisation_maps_the_training_split_as_named_and_back(data3d, kind):
    train = np.asarray(data3d.train)
    normalisation = data3d.normalisation(kind)
    flat = normalisation.apply(train).reshape(-1, 6)
    if kind == "standardise":
        np.testing.assert_allclose(flat.mean(axis=0), 0, atol=1e-4)
        np.testing.assert_allclose(flat.std(axis=0), 1, atol=1e-4)
    elif kind == "minmax":
        np.testing.assert_allclose(flat.min(axis=0), 0, atol=1e-6)
        np.testing.assert_allclose(flat.max(axis=0), 1, atol=1e-6)
    else:
        np.testing.assert_array_equal(flat, train.reshape(-1, 6))
    np.testing.assert_allclose(
        normalisation.invert(normalisation.apply(train[:5])), train[:5], atol=1e-5
    )


def test_channel_order_as_documented(data3d):
    assert data3d.meta["channels"] == ["x", "y", "z", "q1", "q2", "q3"]
    assert data3d.meta["units"] == ["m", "m", "m", "rad", "rad", "rad"]
    x = np.asarray(data3d.train)
    coeffs = np.asarray(data3d.train_factors).reshape(-1, 3, 5)
    np.testing.assert_allclose(x[:, 0, 3:], coeffs[..., 0], atol=1e-5)  # q_j(0) = a0
    np.testing.assert_allclose(x[:, -1, 3:], coeffs[..., 1], atol=1e-5)  # q_j(1) = a1
    np.testing.assert_allclose(
        np.stack(forward_kinematics(x[..., 3], x[..., 4], x[..., 5]), -1), x[..., :3], atol=1e-5
    )


def test_z_only_in_3d(data2d, data3d):
    assert data2d.meta["channels"] == ["x", "y", "q1", "q2", "q3"]
    assert data2d.train.shape == (700, 100, 5)
    # same seed, same motions: 2d is 3d without its z channel
    np.testing.assert_array_equal(data2d.train_factors, data3d.train_factors)
    np.testing.assert_array_equal(data2d.train, np.delete(np.asarray(data3d.train), 2, axis=-1))


def test_metadata_records_what_made_it(data3d):
    meta = data3d.meta
    assert (meta["config"], meta["seed"], meta["n_trajectories"], meta["timesteps"]) == (
        "test",
        3,
        1000,
        100,
    )
    assert meta["link_lengths"] == [0.5, 0.5] and meta["variant"] == "3d"
