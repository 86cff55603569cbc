"""A study's config: read, merged and checked as the Snakefile reads, merges and checks it, so that
``python -m armvae status`` refuses what the workflow refuses, in the same words.

Every config file is read strictly (``StrictLoader``): a key given twice in one mapping is an error
naming the file, the key and both lines, where YAML (and so Snakemake) keeps the last value
silently, so that a second ``training:`` would quietly undo the first.

``check_config`` then checks in three stages: single values that the JSON schema cannot judge
(NaN and infinity, a float where a count belongs, a number that YAML read as text), the schema
itself (``schema_problems``: one line per violation, naming the key path, the value and what is
expected, where jsonschema's own message prints the schema), and sizes that leave a split empty or
smaller than a batch. Nothing here needs more than the standard library and what Snakemake itself
brings (YAML, jsonschema, its config merge), like everything the Snakefile imports.
"""

import copy
import io
import math
import re
import reprlib
from collections.abc import Iterable, Iterator
from pathlib import Path

import jsonschema  # type: ignore[import-untyped]
import yaml
from snakemake.utils import update_config

from .layout import family_slug

ROOT = Path(__file__).resolve().parents[2]  # the checkout, where config.yaml is
SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"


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
                where = (
                    f"on line {line}" if first[key] == line else f"at lines {first[key]} and {line}"
                )
                raise ConfigError(
                    f"{key_node.start_mark.name}: key {key!r} is given twice in one mapping, "
                    f"{where}; YAML would keep the last silently"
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


SETTING_KEY = re.compile(r"[a-zA-Z_][\w-]*\w$")  # Snakemake's own rule for a --config key


def command_line_settings(entries: Iterable[str]) -> dict:
    """``--config KEY=VALUE ...`` as a ``--configfile`` overlay would give the same values.
    Snakemake reads a value nested in one (``training={epochs: 3}``) as text, which the schema then
    refuses as not a number; here each value is read as YAML, strictly (``StrictLoader``)."""
    settings: dict = {}
    for entry in entries:
        key, equals, text = entry.partition("=")
        if not (equals and SETTING_KEY.match(key)):
            raise ConfigError(
                f"--config {entry}: expected KEY=VALUE, a key of the config (e.g. "
                f"'variants=[3d]' or 'training={{epochs: 3}}')"
            )
        stream = io.StringIO(text)
        stream.name = f"--config {entry}"  # what a key given twice names as its file
        try:
            value = yaml.load(stream, Loader=StrictLoader) if text else None
        except yaml.YAMLError as err:
            raise ConfigError(f"--config {entry}: the value is not YAML ({err.problem})") from None
        update_config(settings, {key: value})
    return settings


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


# what a schema's keyword asks for, in words
TYPES = {
    "number": ("a number", "numbers"),
    "integer": ("a whole number", "whole numbers"),
    "boolean": ("true or false", "true or false values"),
    "string": ("text", "texts"),
    "array": ("a list", "lists"),
    "object": ("a mapping of keys", "mappings of keys"),
}
BOUNDS = {
    "minimum": "at least {}",
    "exclusiveMinimum": "more than {}",
    "maximum": "at most {}",
    "exclusiveMaximum": "less than {}",
    "minItems": "at least {} items",
    "maxItems": "at most {} items",
    "minLength": "at least {} characters",
    "minProperties": "at least {} entry",
    "pattern": "text matching {}",
}


def key_path(parts: Iterable[str | int]) -> str:
    """``families.beta-VAE.beta[2]``: how the messages name a value of the config."""
    text = ""
    for part in parts:
        text += f"[{part}]" if isinstance(part, int) else f".{part}" if text else part
    return text


def _form(schema: dict, plural: bool = False) -> str:
    """What a schema asks for, in words: "a list of numbers", "'ae' or a list of numbers"."""
    if "const" in schema:
        return repr(schema["const"])
    if "enum" in schema:
        return ("values among " if plural else "one of ") + ", ".join(map(repr, schema["enum"]))
    if "oneOf" in schema:
        return " or ".join(_form(option, plural) for option in schema["oneOf"])
    text = TYPES.get(schema.get("type", ""), ("a value", "values"))[plural]
    items = schema.get("items")
    if not isinstance(items, dict):
        return text
    size = schema.get("minItems")
    count = f"{size} " if size is not None and size == schema.get("maxItems") else ""
    return f"{text} of {count}{_form(items, plural=True)}"


def _allowed(schema: dict) -> str:
    """The keys a mapping's schema allows: its properties and its patterns' names (a family's
    pattern without its optional label)."""
    names = [*schema.get("properties", {})]
    names += [re.sub(r"\(.*\)\?", "", p).strip("^$") for p in schema.get("patternProperties", {})]
    return ", ".join(names)


def _unknown_keys(error: jsonschema.ValidationError, path: list) -> list[str]:
    """An ``additionalProperties`` violation, a line per key the schema does not know."""
    schema = error.schema
    unknown = [
        key
        for key in error.instance
        if key not in schema.get("properties", {})
        and not any(re.search(p, key) for p in schema.get("patternProperties", {}))
    ]
    if path[:1] == ["families"] and len(path) == 2:
        what = f"not a hyper-parameter of family {path[1]!r}"
    else:
        what = "not a family" if path == ["families"] else "an unknown key"
    return [f"{key_path([*path, key])}: {what}; expected {_allowed(schema)}" for key in unknown]


def _violation(error: jsonschema.ValidationError) -> list[str]:
    """One schema violation in a line (or one per key missing or unknown)."""
    path = list(error.absolute_path)
    if error.validator == "required":
        missing = [key for key in error.validator_value if key not in error.instance]
        return [f"{key_path([*path, key])}: missing (every key is required)" for key in missing]
    if error.validator == "additionalProperties":
        return _unknown_keys(error, path)
    if error.validator in BOUNDS:
        expected = BOUNDS[error.validator].format(error.validator_value)
    elif error.validator == "uniqueItems":
        expected = "each value once"
    elif error.validator in ("type", "enum", "const", "oneOf"):
        expected = _form(error.schema)
    else:
        return [f"{key_path(path)}: {error.message}"]
    return [f"{key_path(path)}: {reprlib.repr(error.instance)}, expected {expected}"]


def schema_problems(config: dict, schema: dict) -> list[str]:
    """Every violation of the JSON schema, a line each naming the key path, the value and what
    is expected (jsonschema's own message prints the schema and the config around it)."""
    validator = jsonschema.Draft202012Validator(schema)
    lines = [line for error in validator.iter_errors(config) for line in _violation(error)]
    return list(dict.fromkeys(lines))  # the missing keys of a mapping come once per key


def raise_if(problems: list[str], config_name: str) -> None:
    """Stop with the problems: one on the same line as the config's name, several a line each."""
    if len(problems) == 1:
        raise ConfigError(f"config {config_name!r} cannot run: {problems[0]}")
    if problems:
        raise ConfigError(
            f"config {config_name!r} cannot run:\n" + "\n".join(f"  - {p}" for p in problems)
        )


NO_ARCHIVES = "none"  # the value of ``archives`` that joins no archived study


def archives_folder(config: dict, root: Path = ROOT) -> Path | None:
    """The folder of archived studies that the budget curves join (None for ``archives: none``):
    ``archives`` as found from the working folder, or else from the checkout ``root``, which
    keeps them, so that a study run in another working folder joins them too."""
    name = config["archives"]
    if name == NO_ARCHIVES:
        return None
    path = Path(name)
    return next((p for p in (path, root / path) if p.exists()), path)


def archive_problems(config: dict, root: Path = ROOT) -> list[str]:
    """An ``archives`` folder that is missing, not a folder, or unreadable: joined silently as
    none, it would shrink the budget tables."""
    folder = archives_folder(config, root)
    if folder is None:
        return []
    instead = f"give the folder of the archived studies, or archives: {NO_ARCHIVES} to join none"
    if not folder.exists():
        where = "is not there" if folder.is_absolute() else f"is in neither {Path.cwd()} nor {root}"
        return [f"archives: {config['archives']} {where}: {instead}"]
    if not folder.is_dir():
        return [f"archives: {folder} is a file, not a folder: {instead}"]
    try:
        next(folder.iterdir(), None)
    except OSError as err:
        return [f"archives: {folder} cannot be read ({err.strerror}): {instead}"]
    return []


def check_config(config: dict) -> None:
    """The one check of a merged config, the Snakefile's and ``status``'s alike: single values
    first (a number that YAML read as text gets its hint before the schema calls it text), then
    the schema, then the sizes the config implies (which need the schema's keys) and the
    archives folder it names."""
    schema = read_config_file(SCHEMA)
    name = config.get("name", "")
    raise_if(value_problems(config, schema), name)
    raise_if(schema_problems(config, schema), name)
    problems = size_problems(config) + sensitivity_problems(config) + family_problems(config)
    raise_if(problems + archive_problems(config), name)


def load_config(*overlays: Path | str, settings: dict | None = None, root: Path = ROOT) -> dict:
    """config.yaml with the ``--configfile`` overlays and then the ``--config`` ``settings``
    merged in, as the Snakefile sees it, and checked as it checks it (``check_config``), so that
    what reads it (``python -m armvae status``) refuses what the workflow refuses, in the same
    words."""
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
    update_config(config, settings or {})  # last, as Snakemake takes them
    check_config(config)
    return config
