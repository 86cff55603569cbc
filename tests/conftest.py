"""Fixtures shared by the suite; plain helpers are in helpers.py."""

import copy
import dataclasses

import pytest
import yaml
from helpers import ROOT

from armvae.study import Run

# A small run that trains in seconds: every test that trains builds its runs from this
SMALL_RUN = Run(variant="3d", beta=1.0, gamma=1.0, seed=7, epochs=2, batch_size=64,
                learning_rate=1e-3, hidden=(64, 32), latent_dim=15, compile=False,
                precision="fp32")  # fmt: skip


@pytest.fixture(scope="session")
def default_config() -> dict:
    return yaml.safe_load((ROOT / "config.yaml").read_text())


@pytest.fixture
def config(default_config) -> dict:
    """A fresh, mutable copy of config.yaml."""
    return copy.deepcopy(default_config)


@pytest.fixture(scope="session")
def make_run():
    """Build a small training run, changing the fields given: ``make_run(beta=None)``."""

    def build(**changes) -> Run:
        return dataclasses.replace(SMALL_RUN, **changes)

    return build
