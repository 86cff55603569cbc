"""A study's config: loaded as the Snakefile sees it, and the checks that its JSON schema cannot
make, run by the Snakefile before any job.

Every config file is read strictly (``StrictLoader``): a key given twice in one mapping is an error
naming the file, the key and both lines, where YAML (and so Snakemake) keeps the last value
silently, so that a second ``training:`` would quietly undo the first.

The schema checks keys, types and ranges; these catch what passes it and fails later: NaN and
infinity, a float where a count belongs, a number that YAML read as text, and sizes that leave a
split empty or smaller than a batch. Nothing here needs more than the standard library and what
Snakemake itself brings (YAML, its config merge), like everything the Snakefile imports.
"""

import copy
import math
import re
from collections.abc import Iterator
from pathlib import Path

import yaml
from snakemake.utils import update_config

from .layout import family_slug

ROOT = Path(__file__).resolve().parents[2]  # the checkout, where config.yaml is


class ConfigError(ValueError):
    """A config value that cannot work; the message names every such key."""


MERGE_TAG = "tag:yaml.org,2002:merge"  # ``<<: *defaults``, whose keys a mapping may override


class StrictLoader(yaml.SafeLoader):
    """YAML's safe loader, refusing a key that a mapping repeats (which YAML resolves silently)."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict:
        first: dict = {}
        for key_node, _ in node.value:
            if not isinstance(key_node, yaml.ScalarNode) or key_node.tag == MERGE_TAG:
                continue  # a merged key may be overridden; YAML itself refuses unhashable keys
            key, line = self.construct_object(key_node), key_node.start_mark.line + 1
            if key in first:
                raise ConfigError(
                    f"{key_node.start_mark.name}: key {key!r} is given twice in one mapping, at "
                    f"lines {first[key]} and {line}; YAML would keep the last silently"
                )
            first[key] = line
        return super().construct_mapping(node, deep)


def read_config_file(path: Path | str) -> dict:
    """A config file (config.yaml or a ``--configfile`` overlay) read strictly: a mapping of keys,
    none repeated."""
    with open(path, encoding="utf-8") as stream:
        data = yaml.load(stream, Loader=StrictLoader)
    if not isinstance(data, dict):
        found = "empty" if data is None else f"a {type(data).__name__}"
        raise ConfigError(
            f"{path}: a config file must be a mapping of keys (name:, training: ...), "
            f"but this one is {found}"
        )
    return data


def replace_families(config: dict, overlays: list[dict]) -> None:
    """A scale file names exactly the families it runs: the last of the ``--configfile`` overlays
    (in order) that names ``families`` replaces config.yaml's, where Snakemake would merge them
    key by key (as it merges the rest)."""
    named = [overlay["families"] for overlay in overlays if "families" in overlay]
    if named:
        config["families"] = copy.deepcopy(named[-1])


def split_sizes(n_trajectories: int, train_fraction: float) -> tuple[int, int]:
    """(train, test) sizes of a dataset: the first round(fraction * N) go to train."""
    n_train = round(train_fraction * n_trajectories)
    return n_train, n_trajectories - n_train


def _leaves(
    value: object, schema: dict, key: str, root: dict
) -> Iterator[tuple[str, object, dict]]:
    """(key, value, schema) of every scalar of the config, with the schema that describes it
    (a ``$ref`` to the root's ``$defs`` followed); parts whose shape the schema does not expect
    are left to the schema's own validation."""
    if "$ref" in schema:
        schema = root["$defs"][schema["$ref"].removeprefix("#/$defs/")]
    if isinstance(value, dict):
        for name, item in value.items():
            sub = schema.get("properties", {}).get(name) or next(
                (s for p, s in schema.get("patternProperties", {}).items() if re.search(p, name)),
                schema.get("additionalProperties"),
            )
            if isinstance(sub, dict):
                yield from _leaves(item, sub, f"{key}.{name}" if key else str(name), root)
    elif isinstance(value, list):
        if isinstance(schema.get("items"), dict):
            for i, item in enumerate(value):
                yield from _leaves(item, schema["items"], f"{key}[{i}]", root)
    else:
        yield key, value, schema


def _number_text(value: str) -> bool:
    try:
        float(value)
    except ValueError:
        return False
    return True


def value_problems(config: dict, schema: dict) -> list[str]:
    """What is wrong with single values: numbers written as text, non-finite numbers, fractions
    where a whole number is expected."""
    problems = []
    for key, value, spec in _leaves(config, schema, "", schema):
        wanted = spec.get("type")
        if wanted in ("number", "integer") and isinstance(value, str) and _number_text(value):
            problems.append(
                f"{key}: {value!r} is text, not a number (YAML reads an exponent without a "
                f"decimal point and a sign as a string): write it as e.g. 1.0e-3"
            )
        elif isinstance(value, float) and not math.isfinite(value):
            problems.append(f"{key}: {value} is not a finite number")
        elif wanted == "integer" and isinstance(value, float):
            problems.append(f"{key}: {value!r} must be a whole number, written without a point")
    return problems


def size_problems(config: dict) -> list[str]:
    """What is wrong with the sizes the config implies (after the schema has passed)."""
    data, training = config["dataset"], config["training"]
    n_train, n_test = split_sizes(data["n_trajectories"], data["train_fraction"])
    problems = []
    if n_test < 2:
        problems.append(
            f"dataset.n_trajectories {data['n_trajectories']} with dataset.train_fraction "
            f"{data['train_fraction']} leaves {n_test} test trajectories; the metrics need two"
        )
    if n_train < training["batch_size"]:
        problems.append(
            f"dataset.n_trajectories {data['n_trajectories']} with dataset.train_fraction "
            f"{data['train_fraction']} leaves {n_train} training trajectories, fewer than one "
            f"batch (training.batch_size {training['batch_size']}): nothing would be trained"
        )
    late = [e for e in training["snapshots"]["epochs"] if e >= training["epochs"]]
    if late:
        problems.append(
            f"training.snapshots.epochs {late} must lie before the last epoch "
            f"(training.epochs {training['epochs']}), which every run is scored at anyway"
        )
    return problems


def sensitivity_problems(config: dict) -> list[str]:
    """A sensitivity alternative that is the config's own value would only repeat the baseline."""
    problems = []
    for choice, values in (config.get("sensitivity") or {}).items():
        section = "training" if choice in config["training"] else "evaluation"
        own = config[section][choice]
        if own in values:
            problems.append(
                f"sensitivity.{choice} lists {own!r}, which is {section}.{choice} itself (the "
                "baseline): list only the alternatives"
            )
    return problems


def family_problems(config: dict) -> list[str]:
    """Families whose figure files would share a name (armvae.layout.family_slug), or have none."""
    names: dict[str, list[str]] = {}
    for family in config["families"]:
        names.setdefault(family_slug(family), []).append(family)
    problems = [
        f"families {' and '.join(map(repr, same))} would share the file name {slug!r}: "
        "rename one (files are named by the letters and digits of a family's name)"
        for slug, same in names.items()
        if slug and len(same) > 1
    ]
    problems += [
        f"family {family!r} has no letter a-z or digit for its file name: rename it"
        for family in names.get("", [])
    ]
    return problems


def raise_if(problems: list[str], config_name: str) -> None:
    if problems:
        raise ConfigError(
            f"config {config_name!r} cannot run:\n" + "\n".join(f"  - {p}" for p in problems)
        )


def load_config(*overlays: Path | str, root: Path = ROOT) -> dict:
    """config.yaml with the ``--configfile`` overlays merged in, as the Snakefile sees it."""
    config = read_config_file(root / "config.yaml")
    loaded = []
    for overlay in overlays:
        if not Path(overlay).is_file():
            raise FileNotFoundError(
                f"--configfile {overlay}: no such file (e.g. configs/budget.yaml)"
            )
        loaded.append(read_config_file(overlay))
    for values in loaded:
        update_config(config, values)
    replace_families(config, loaded)
    return config
