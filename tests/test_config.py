"""The config schema rejects bad values with a message naming the key, before any job starts."""

import subprocess
import sys

import pytest
import yaml
from helpers import ROOT
from snakemake.exceptions import WorkflowError
from snakemake.utils import update_config, validate

SCHEMA = str(ROOT / "workflow" / "schemas" / "config.schema.yaml")


def test_every_shipped_config_is_valid(default_config):
    validate(default_config, SCHEMA)
    for scale in sorted((ROOT / "configs").glob("*.yaml")):
        merged = yaml.safe_load((ROOT / "config.yaml").read_text())
        update_config(merged, yaml.safe_load(scale.read_text()))
        validate(merged, SCHEMA)


@pytest.mark.parametrize(
    "mutate, names",
    [
        (lambda c: c["dataset"].update(n_trajectories="many"), ["n_trajectories", "integer"]),
        (lambda c: c["dataset"].update(n_trajectories=0), ["n_trajectories", "minimum"]),
        (lambda c: c["dataset"].update(n_trajectories=-5), ["n_trajectories"]),
        (lambda c: c["dataset"].update(link_lengths=[0.5, 0]), ["link_lengths"]),
        (lambda c: c["training"].update(batch_size=0), ["batch_size"]),
        (lambda c: c["training"].update(epochs=2.5), ["epochs"]),
        (lambda c: c["dataset"].update(train_fraction=1.0), ["train_fraction"]),
        (lambda c: c.update(variants=["2d", "4d"]), ["variants", "4d"]),
        (
            lambda c: c["families"]["beta-VAE"].update(beta=[1, "five"]),
            ["beta-VAE", "beta", "five"],
        ),
        (lambda c: c["families"]["Decorr VAE"].update(gamma=[-1]), ["Decorr VAE", "gamma"]),
        (lambda c: c["training"].update(learning_rat=0.1), ["learning_rat"]),
        (lambda c: c.update(epochs=3), ["epochs"]),
        (lambda c: c["dataset"].pop("seed"), ["seed"]),
        (lambda c: c["training"].update(compile="yes"), ["compile", "boolean"]),
        (lambda c: c["training"].update(seeds=[0, 0]), ["seeds", "non-unique"]),
        (lambda c: c["families"]["beta-VAE"].update(beta=[5, 5]), ["beta-VAE", "non-unique"]),
    ],
    ids=[
        "wrong-type",
        "zero-size",
        "negative-size",
        "zero-length",
        "zero-batch",
        "float-epochs",
        "fraction-1",
        "unknown-variant",
        "non-numeric-beta",
        "negative-gamma",
        "unknown-key",
        "unknown-top-key",
        "missing-key",
        "non-boolean-compile",
        "duplicate-seed",
        "duplicate-beta",
    ],
)
def test_bad_values_fail_naming_the_key(config, mutate, names):
    mutate(config)
    with pytest.raises(WorkflowError) as err:
        validate(config, SCHEMA)
    for name in names:
        assert name in str(err.value)


@pytest.mark.slow
def test_snakefile_rejects_bad_config_before_any_job(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("dataset: {n_trajectories: -1}\n")
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "snakemake",
            "-n",
            "--snakefile",
            str(ROOT / "Snakefile"),
            "--directory",
            str(tmp_path),
            "--configfile",
            str(bad),
        ],
        capture_output=True,
        text=True,
    )
    assert result.returncode != 0
    assert "n_trajectories" in result.stdout + result.stderr
    assert not (tmp_path / "results").exists()
