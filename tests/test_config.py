"""Every shipped config validates against the schema (bad values: test_reliability.py)."""

import yaml
from helpers import ROOT, SCHEMA
from snakemake.utils import update_config, validate


def test_every_shipped_config_is_valid(default_config):
    validate(default_config, str(SCHEMA))
    for scale in sorted((ROOT / "configs").glob("*.yaml")):
        merged = yaml.safe_load((ROOT / "config.yaml").read_text())
        update_config(merged, yaml.safe_load(scale.read_text()))
        validate(merged, str(SCHEMA))
