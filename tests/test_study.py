import ast
import dataclasses
import re
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import ROOT

from armvae.config import sensitivity_problems
from armvae.study import (
    BASELINE,
    MODEL_PATTERN,
    Run,
    expand_runs,
    model_families,
    model_name,
    paper_point,
    settings,
    with_setting,
)


def test_model_names():
    assert model_name(None, None) == "ae"
    assert model_name(5.0, 0.1) == "vae_beta5_gamma0.1"
    assert model_name(0.1, 100.0) == "vae_beta0.1_gamma100"


def test_default_grid_trains_each_shared_pair_once(default_config):
    models = model_families(default_config["families"])
    # AE + VAE (1,0) + 4 more beta-VAE + 7 more Decorr VAE + 5 x 7 beta-Decorr VAE, then the
    # field's: 2 beta-TCVAE (its beta 1 is the VAE (1, 0)), 2 of each DIP-VAE
    assert len(models) == 1 + 1 + 4 + 7 + 35 + 2 + 2 + 2
    assert models[paper_point(1.0, 0.0)] == ("VAE", "beta-VAE", "Decorr VAE")
    assert models[paper_point(None, None)] == ("AE",)
    assert models[paper_point(100.0, 10.0)] == ("beta-Decorr VAE",)


def test_runs_cover_variants_and_seeds(config):
    config["training"]["seeds"] = [0, 1]
    config["training"]["extra_seeds"]["seeds"] = []
    runs = expand_runs(config)
    assert len(runs) == 2 * 2 * 54
    assert len({run.key for run in runs}) == len(runs)
    ae = [r for r in runs if r.model == "ae"]
    assert {(r.variant, r.seed) for r in ae} == {("2d", 0), ("2d", 1), ("3d", 0), ("3d", 1)}
    assert all(r.beta is None and r.gamma is None and not r.variational for r in ae)
    assert all(runs[r] == ("AE",) for r in ae)


def test_a_run_holds_every_value_its_training_depends_on(config):
    run = next(r for r in expand_runs(config) if r.key == ("3d", "vae_beta5_gamma0.1", 0))
    assert (run.beta, run.gamma, run.seed) == (5.0, 0.1, 0)
    assert (run.epochs, run.batch_size) == (config["training"]["epochs"], 256)
    assert run.learning_rate == config["training"]["learning_rate"]
    assert run.hidden == tuple(config["model"]["hidden"]) and run.latent_dim == 15
    assert run.folder == "3d/vae_beta5_gamma0.1/seed0"


def test_params_are_plain_values_and_round_trip(config):
    for run in expand_runs(config):
        params = run.params()
        assert params["model"] == run.model and params["hidden"] == list(run.hidden)
        assert all(isinstance(v, str | int | float | bool | list | None) for v in params.values())
        assert Run.from_params(params) == run


def test_params_that_disagree_with_their_model_name_are_refused(make_run):
    params = {**make_run().params(), "model": "vae_beta5_gamma1"}
    with pytest.raises(ValueError, match="vae_beta5_gamma1"):
        Run.from_params(params)


def test_every_model_name_matches_the_workflows_wildcard_pattern(config):
    names = {run.model for run in expand_runs(config)}
    assert all(re.fullmatch(MODEL_PATTERN, name) for name in names)
    for other in ("vae_beta5", "ae2", "vae_beta1_gamma0/seed0", "vae_beta_1_gamma0"):
        assert not re.fullmatch(MODEL_PATTERN, other), other


def test_the_snakefiles_imports_need_only_the_standard_library():
    """The Snakefile and its rules import parts of the library in whatever environment runs
    Snakemake; with --software-deployment-method conda that one need not have numpy."""
    workflow = [ROOT / "Snakefile", *(ROOT / "workflow" / "rules").glob("*.smk")]
    source = "".join(p.read_text() for p in workflow)
    modules = sorted(set(re.findall(r"^from (armvae\.\w+) import", source, re.M)))
    assert {"armvae.config", "armvae.layout", "armvae.study"} <= set(modules)
    code = f"import sys\nsys.modules['numpy'] = None\nimport {', '.join(modules)}"  # numpy fails
    result = subprocess.run([sys.executable, "-c", code], capture_output=True)
    assert result.returncode == 0, result.stderr.decode()


def test_extra_seeds_train_the_named_models_again_and_only_them(config):
    config["training"]["seeds"] = [0, 1]
    config["training"]["extra_seeds"] = {"seeds": [1, 2, 3], "models": ["ae", [5, 0]]}
    seeds = {}
    for run in expand_runs(config):
        seeds.setdefault((run.variant, run.model), []).append(run.seed)
    assert seeds[("3d", "ae")] == seeds[("3d", "vae_beta5_gamma0")] == [0, 1, 2, 3]  # no twice
    assert seeds[("3d", "vae_beta1_gamma0")] == [0, 1]


def test_decov_on_trains_again_only_the_runs_where_decov_has_weight(config):
    config["sensitivity"] = {"decov_on": ["mu"]}
    runs = expand_runs(config)
    baseline = [r for r in runs if r.setting == BASELINE]
    again = [r for r in runs if r.setting == "decov_on-mu"]
    assert again and all(r.gamma and r.decov_on == "mu" for r in again)
    assert len(again) == sum(1 for r in baseline if r.gamma)
    (setting,) = [s for s in settings(config) if s.choice]
    assert [setting.retrains(r) for r in baseline] == [bool(r.gamma) for r in baseline]
    assert baseline[0].beta is None and with_setting(baseline[0], setting) == baseline[0]


def test_a_reconstruction_weight_trains_again_every_vae_and_not_the_ae(config):
    """The AE's loss is its reconstruction alone: a weight on it changes nothing but its scale."""
    config["sensitivity"] = {"reconstruction_weight": [2]}
    runs = expand_runs(config)
    again = [r for r in runs if r.setting == "reconstruction_weight-2"]
    baseline = [r for r in runs if r.setting == BASELINE]
    assert len(again) == sum(1 for r in baseline if r.variational)
    assert all(r.reconstruction_weight == 2.0 for r in again)
    assert all(r.reconstruction_weight == 1.0 for r in baseline)
    assert "vae_beta1_gamma0_reconstruction_weight-2" in {r.model for r in again}
    assert all(re.fullmatch(MODEL_PATTERN, r.model) for r in again)


def test_the_configs_decov_on_changes_only_the_runs_where_decov_has_weight(config):
    """The AE and gamma 0 runs train the same either way (test_training): they stay the same
    runs, so that changing decov_on re-trains only the others."""
    before = list(expand_runs(config))
    config["training"]["decov_on"] = "mu"
    after = list(expand_runs(config))
    assert [r.decov_on for r in after] == ["mu" if r.gamma else "z" for r in after]
    assert [a == b for a, b in zip(before, after, strict=True)] == [not r.gamma for r in before]


def test_a_training_setting_trains_every_run_again_and_an_evaluation_setting_none(config):
    config["sensitivity"] = {"normalisation": ["minmax", "none"], "matching": ["best"]}
    assert [s.name for s in settings(config)] == [
        "baseline",
        "normalisation-minmax",
        "normalisation-none",
        "matching-best",
    ]
    assert [s.trains for s in settings(config)] == [False, True, True, False]
    runs = expand_runs(config)
    baseline = [r for r in runs if r.setting == BASELINE]
    assert len(runs) == 3 * len(baseline)
    minmax = [r for r in runs if r.setting == "normalisation-minmax"]
    assert [
        dataclasses.replace(r, normalisation="standardise", setting=BASELINE) for r in minmax
    ] == baseline
    assert all(r.normalisation == "minmax" for r in minmax)
    ae = next(r for r in minmax if r.beta is None)
    assert ae.model == "ae_normalisation-minmax" and ae.folder == "2d/ae_normalisation-minmax/seed0"
    assert all(re.fullmatch(MODEL_PATTERN, r.model) for r in runs)
    assert runs[minmax[1]] == runs[baseline[1]]  # the same families


def test_a_sensitivity_alternative_that_is_the_baseline_is_refused(config):
    config["sensitivity"] = {"decov_on": ["mu"], "correlation": ["pearson", "spearman"]}
    assert sensitivity_problems(config) == [
        "sensitivity.correlation lists 'pearson', which is evaluation.correlation itself (the "
        "baseline): list only the alternatives"
    ]


def own_imports(path: Path) -> set[str]:
    """The armvae modules that a module of the library imports itself, relative imports
    resolved (``from . import metrics`` as ``armvae.evaluate.metrics``)."""
    package = ".".join(path.relative_to(ROOT / "src").with_suffix("").parts[:-1])
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = package.rsplit(".", node.level - 1)[0] if node.level else ""
            module = ".".join(filter(None, [base, node.module or ""]))
            found |= {f"{module}.{alias.name}" for alias in node.names} | {module}
    return {name for name in found if name.startswith("armvae")}


# What each part of the library may import besides itself: earlier stages, the shared modules at
# the top (SHARED) and the trained run (model); never a later stage
SHARED = ("config", "layout", "study", "files", "families", "clock", "recovery")
MAY_IMPORT = {
    "data": set(),
    "model": {"data"},
    "train": {"data", "model"},
    "evaluate": {"data", "model"},
    "records": set(),
    "report": {"data", "model", "evaluate", "records"},
    "explore": {"model", "evaluate"},
}


def test_no_module_imports_a_later_stage_and_none_after_training_imports_it():
    """Read from each module's own imports: evaluation, the reports, the records and the
    explorer never import the training package; no stage imports one after it."""
    for path in sorted((ROOT / "src" / "armvae").rglob("*.py")):
        name = ".".join(path.relative_to(ROOT / "src").with_suffix("").parts)
        part = name.split(".")[1] if name.count(".") else ""
        imported = {m.split(".")[1] for m in own_imports(path) if m != "armvae"}
        if part in SHARED:
            assert imported <= set(SHARED), name
        if part not in MAY_IMPORT:  # the command line, the package itself
            continue
        assert part == "train" or "train" not in imported, name
        assert imported <= {part, *MAY_IMPORT[part], *SHARED}, (name, imported)


MODULE_LINES = 400  # a file a reader holds in their head; past it, a module splits by concept


def test_no_module_of_the_library_is_over_400_lines():
    long = {
        str(path.relative_to(ROOT)): lines
        for path in sorted((ROOT / "src" / "armvae").rglob("*.py"))
        if (lines := len(path.read_text().splitlines())) > MODULE_LINES
    }
    assert not long, f"split these by concept: {long}"
