"""Every shipped config passes the check, and config files are read strictly (bad values:
test_reliability.py)."""

import pytest
from helpers import ROOT

from armvae.config import ConfigError, check_config, load_config, read_config_file


def test_every_shipped_config_is_valid():
    check_config(load_config())
    for scale in sorted((ROOT / "configs").glob("*.yaml")):
        check_config(load_config(scale))


@pytest.mark.parametrize(
    "text, key, lines",
    [
        ("name: a\ntraining: {epochs: 1}\ntraining: {epochs: 2}\n", "training", (2, 3)),
        ("training:\n  epochs: 1\n  batch_size: 2\n  epochs: 2\n", "epochs", (2, 4)),
        ("families:\n  VAE: {beta: [1], beta: [2]}\n", "beta", (2, 2)),
    ],
    ids=["top-level", "nested", "flow-mapping"],
)
def test_a_key_given_twice_is_refused_naming_the_file_the_key_and_both_lines(
    tmp_path, text, key, lines
):
    path = tmp_path / "overlay.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as error:
        read_config_file(path)
    where = f"on line {lines[0]}" if lines[0] == lines[1] else f"at lines {lines[0]} and {lines[1]}"
    assert str(error.value) == (
        f"{path}: key {key!r} is given twice in one mapping, {where}; YAML would keep the last "
        "silently"
    )


def test_the_same_key_in_two_mappings_and_a_merged_key_overridden_are_read(tmp_path):
    path = tmp_path / "overlay.yaml"
    path.write_text(
        "a: {epochs: 1}\nb: {epochs: 2}\nbase: &base {x: 1, y: 2}\nc: {<<: *base, x: 3}\n"
    )
    assert read_config_file(path) == {
        "a": {"epochs": 1},
        "b": {"epochs": 2},
        "base": {"x": 1, "y": 2},
        "c": {"x": 3, "y": 2},
    }


@pytest.mark.parametrize("text, found", [("- 2d\n- 3d\n", "a list"), ("", "empty")])
def test_a_config_file_that_is_not_a_mapping_is_named(tmp_path, text, found):
    path = tmp_path / "overlay.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=f"^{path}: a config file must be a mapping .* {found}$"):
        read_config_file(path)


def test_config_settings_come_after_the_families_a_scale_file_names(tmp_path):
    """A scale file's families replace config.yaml's; ``--config`` then overrides both, as
    Snakemake takes its settings last."""
    scale = tmp_path / "scale.yaml"
    scale.write_text("families: {VAE: {beta: [1], gamma: [0]}}\n")
    settings = {"families": {"VAE": {"beta": [5], "gamma": [0]}}}
    assert load_config(scale, settings=settings)["families"] == settings["families"]
