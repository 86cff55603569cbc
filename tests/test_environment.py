"""environment.yaml (conda, and every rule's `conda:`) and pyproject.toml (make's .venv) name the
same environment, pinned."""

import re
import subprocess
import sys
import tomllib

import pytest
import yaml
from helpers import ROOT, snakemake
from packaging.requirements import Requirement
from packaging.specifiers import SpecifierSet

RULES = sorted((ROOT / "workflow" / "rules").glob("*.smk"))


def pins(requirements) -> dict[str, str]:
    """Package name -> its ``==`` version; fails on a requirement that is not pinned."""
    parsed = [Requirement(r) for r in requirements]
    unpinned = [str(r) for r in parsed if not str(r.specifier).startswith("==")]
    assert not unpinned, f"not pinned with ==: {unpinned}"
    return {r.name.lower(): str(r.specifier) for r in parsed}


def test_environment_yaml_pins_the_same_packages_as_pyproject():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    env = yaml.safe_load((ROOT / "environment.yaml").read_text())
    pip = next(d["pip"] for d in env["dependencies"] if isinstance(d, dict))
    assert pins(pip) == pins(project["dependencies"])
    python = next(d for d in env["dependencies"] if isinstance(d, str) and d.startswith("python="))
    assert SpecifierSet(project["requires-python"]).contains(python.removeprefix("python=") + ".0")


def test_development_tools_are_pinned_outside_the_study_environment():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    dev = pins(project["optional-dependencies"]["dev"])
    assert {"pytest", "ruff", "snakefmt"} <= dev.keys()
    assert not dev.keys() & pins(project["dependencies"]).keys()


@pytest.mark.slow
def test_every_rule_runs_in_the_one_environment(tmp_path):
    """Each rule names the same `conda:` environment (common.smk's ENVIRONMENT, which is
    environment.yaml), so that --software-deployment-method conda builds it once; Snakemake's
    own linter, which asks every rule for one, finds nothing."""
    lint = snakemake(tmp_path, "--lint")
    assert lint.returncode == 0, lint.stdout + lint.stderr
    common = (ROOT / "workflow" / "rules" / "common.smk").read_text()
    assert 'ENVIRONMENT = os.path.join(workflow.basedir, "environment.yaml")' in common
    for path in RULES:
        for rule in re.split(r"^rule ", path.read_text(), flags=re.M)[1:]:
            name = rule.split(":")[0]
            assert re.search(r"^    conda:\n        ENVIRONMENT\n", rule, re.M), (path.name, name)


def test_starting_a_job_builds_no_iri_grammar():
    """Every snakemake command validates the config with jsonschema, and every notebook job
    imports it through papermill; a jsonschema that imports rfc3987-syntax (4.24 on) builds that
    package's Earley parsers first, seconds of each start (pyproject.toml pins 4.23)."""
    loaded = subprocess.run(
        [sys.executable, "-c", "import sys, jsonschema, papermill; print(sorted(sys.modules))"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert "'jsonschema'" in loaded and "'nbformat'" in loaded
    assert "rfc3987_syntax" not in loaded and "'lark'" not in loaded
