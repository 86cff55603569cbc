"""The notebooks as a user opens them: run by hand from the checkout's root or from notebooks/,
run again where the workflow left them, and the explore notebook on a finished study."""

import hashlib
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import ROOT

from armvae.layout import checkout_root, project_path

NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
WIDGET = "application/vnd.jupyter.widget-view+json"


def execute(notebook: Path, output: Path, cwd: Path, **parameters) -> list[dict]:
    """Run a notebook headless with papermill's command, as the workflow does; its code cells,
    executed."""
    command = [
        sys.executable,
        "-m",
        "papermill",
        str(notebook),
        str(output),
        "-k",
        "python3",
        "--no-progress-bar",
        "--cwd",
        str(cwd),
        "-y",
        json.dumps(parameters),
    ]
    result = subprocess.run(command, capture_output=True, text=True, timeout=900)
    assert result.returncode == 0, result.stderr[-3000:]
    cells = json.loads(output.read_text())["cells"]
    code = [c for c in cells if c["cell_type"] == "code"]
    errors = [o for c in code for o in c["outputs"] if o.get("output_type") == "error"]
    assert not errors, errors
    return code


def digests(*folders: Path) -> dict[str, str]:
    """Every file below the folders by its content."""
    return {
        str(path): hashlib.sha256(path.read_bytes()).hexdigest()
        for folder in folders
        for path in sorted(folder.rglob("*"))
        if path.is_file()
    }


def checkout(tmp_path: Path, links: dict[str, Path]) -> Path:
    """A checkout's layout around finished studies: its Snakefile, docs/ (the archives) and
    notebooks/ beside a results/ folder whose entries link to ``links`` (name -> file or folder;
    linked, not copied)."""
    shutil.copytree(ROOT / "notebooks", tmp_path / "notebooks")
    for name in ("Snakefile", "docs"):
        (tmp_path / name).symlink_to(ROOT / name)
    results = tmp_path / "results"
    results.mkdir()
    for name, target in links.items():
        (results / name).symlink_to(target)
    return tmp_path


def assert_a_hand_run_only_shows(notebook: str, links: dict, study: Path, tmp_path: Path):
    """Run ``notebook`` by hand, with its own defaults (the study in ../results), in a checkout
    whose results/ links to ``links``: each figure the workflow would save is shown instead,
    and nothing in ``study`` or results/ changes."""
    project = checkout(tmp_path, links)
    before = digests(study)
    code = execute(
        project / "notebooks" / notebook, tmp_path / f"hand_{notebook}", project / "notebooks"
    )
    saved = sum("save_figure(" in "".join(c["source"]) for c in code)
    shown = sum("image/png" in o.get("data", {}) for c in code for o in c["outputs"])
    assert shown >= max(saved, 1), f"{notebook} showed {shown} of {saved} figures"
    assert digests(study) == before
    assert sorted(p.name for p in (project / "results").iterdir()) == sorted(links)


def parameters_and_first_code(notebook: Path) -> tuple[str, str]:
    """The source of a notebook's one cell tagged ``parameters``, and of the code cell after it."""
    cells = json.loads(notebook.read_text())["cells"]
    (tagged,) = [i for i, c in enumerate(cells) if "parameters" in c["metadata"].get("tags", [])]
    first = next(c for c in cells[tagged + 1 :] if c["cell_type"] == "code")
    return "".join(cells[tagged]["source"]), "".join(first["source"])


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda n: n.name)
def test_a_notebook_reads_its_defaults_from_the_checkout_and_is_kept_without_outputs(notebook):
    parameters, first = parameters_and_first_code(notebook)
    assert '"../' not in parameters  # from the root, not from notebooks/: project_path finds them
    assert "project_path(" in first
    code = [c for c in json.loads(notebook.read_text())["cells"] if c["cell_type"] == "code"]
    assert all(not c["outputs"] and c["execution_count"] is None for c in code)


def test_a_default_path_is_found_alike_from_the_root_and_from_notebooks(tmp_path, monkeypatch):
    (tmp_path / "Snakefile").touch()
    (tmp_path / "notebooks" / "results").mkdir(parents=True)
    (tmp_path / "results").mkdir()
    (tmp_path / "results" / "metrics.csv").touch()
    assert checkout_root(tmp_path / "notebooks" / "results") == tmp_path
    assert checkout_root(ROOT / "notebooks") == ROOT
    monkeypatch.chdir(tmp_path)
    assert project_path("results/metrics.csv") == Path("results/metrics.csv")
    monkeypatch.chdir(tmp_path / "notebooks")
    assert project_path("results/metrics.csv") == tmp_path / "results" / "metrics.csv"
    # a path found from the working folder is taken as it is (papermill's injected paths)
    assert project_path("results") == Path("results")
    assert project_path("../results/metrics.csv") == Path("../results/metrics.csv")


def test_a_path_found_nowhere_is_named_with_where_it_was_looked_for(tmp_path, monkeypatch):
    (tmp_path / "checkout" / "notebooks").mkdir(parents=True)
    (tmp_path / "checkout" / "Snakefile").touch()
    (tmp_path / "elsewhere").mkdir()
    monkeypatch.chdir(tmp_path / "checkout" / "notebooks")
    with pytest.raises(FileNotFoundError) as missing:
        project_path("results/metrics.csv")
    assert str(missing.value).startswith(
        f"results/metrics.csv is neither in {tmp_path}/checkout/notebooks nor under "
        f"{tmp_path}/checkout: run the study that writes it (`make run`"
    )
    monkeypatch.chdir(tmp_path / "elsewhere")
    with pytest.raises(FileNotFoundError, match="nor in a checkout \\(no Snakefile in .*elsewhere"):
        project_path("results/metrics.csv")


@pytest.mark.slow
@pytest.mark.parametrize("where", [".", "notebooks"])
def test_the_explore_notebook_runs_with_its_defaults_from_the_root_and_from_notebooks(
    where, checkout_2d, tmp_path
):
    code = execute(
        ROOT / "notebooks" / "explore.ipynb", tmp_path / "explore.ipynb", checkout_2d / where
    )
    text = json.dumps([o for c in code for o in c["outputs"]])
    assert "2d VAE beta 5, gamma 0, seed 0" in text and "2d VAE beta 1, gamma 0, seed 0" in text


@pytest.mark.slow
def test_the_budget_notebook_run_by_hand_from_the_root_joins_the_archives(tmp_path):
    project = checkout(
        tmp_path, {"metrics.csv": ROOT / "docs" / "results" / "default" / "metrics.csv"}
    )
    code = execute(ROOT / "notebooks" / "budget.ipynb", tmp_path / "budget.ipynb", project)
    # the archived budget study's last budget beside the default study's own (and its archives
    # at other seeds, a study apart here: "1.12e5 (default)" where two reach a budget)
    text = json.dumps(code)
    assert re.search(r"<th>1.12e5( \(default\))?</th>", text) and "<th>7e6</th>" in text


@pytest.mark.workflow
@pytest.mark.slow
@pytest.mark.parametrize("notebook", [n.name for n in NOTEBOOKS if n.stem != "sensitivity"])
def test_a_hand_run_of_a_notebook_leaves_the_study_as_it_was(notebook, smoke_run, tmp_path):
    links = {entry.name: entry for entry in smoke_run.iterdir()}
    assert_a_hand_run_only_shows(notebook, links, smoke_run, tmp_path)


@pytest.mark.workflow
@pytest.mark.slow
def test_a_hand_run_of_the_sensitivity_notebook_leaves_its_study_as_it_was(
    sensitivity_run, tmp_path
):
    links = {"sensitivity": sensitivity_run}
    assert_a_hand_run_only_shows("sensitivity.ipynb", links, sensitivity_run, tmp_path)


@pytest.mark.workflow
@pytest.mark.slow
def test_an_executed_notebook_runs_again_where_it_lies_and_redraws_the_same_figures(
    smoke_run, tmp_path
):
    results = tmp_path / "results"
    shutil.copytree(smoke_run, results, symlinks=True)
    figures = digests(results / "figures")
    executed = results / "notebooks"
    for name in ("dataset_2d", "results_3d", "training_curves_2d"):
        execute(executed / f"{name}.ipynb", tmp_path / f"{name}.ipynb", executed)
    assert digests(results / "figures") == figures


@pytest.mark.workflow
@pytest.mark.slow
def test_the_explore_notebook_runs_headless_on_any_run(smoke_run, tmp_path):
    runs = smoke_run / "runs" / "3d"
    code = execute(
        ROOT / "notebooks" / "explore.ipynb",
        tmp_path / "explore.ipynb",
        tmp_path,
        run_folder=str(runs / "vae_beta5_gamma1" / "seed0"),
        other_folder=str(runs / "ae" / "seed0"),
        dataset_dir=str(smoke_run / "data" / "3d"),
        example=3,
    )
    outputs = [o for c in code for o in c["outputs"]]
    assert any(WIDGET in o.get("data", {}) for o in outputs)  # the sliders
    assert sum("image/png" in o.get("data", {}) for o in outputs) >= 2  # the static figures
    text = json.dumps(outputs)
    assert "3d VAE beta 5, gamma 1, seed 0" in text and "3d AE, seed 0" in text
