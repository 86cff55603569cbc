"""The notebooks as a user opens them: run by hand, run again where the workflow left them, and
the explore notebook on a finished study."""

import hashlib
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import ROOT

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
    """A checkout's layout around finished studies: notebooks/ beside a results/ folder whose
    entries link to ``links`` (name -> file or folder; linked, not copied)."""
    shutil.copytree(ROOT / "notebooks", tmp_path / "notebooks")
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
    saved = sum("plots.save_figure(" in "".join(c["source"]) for c in code)
    shown = sum("image/png" in o.get("data", {}) for c in code for o in c["outputs"])
    assert shown >= max(saved, 1), f"{notebook} showed {shown} of {saved} figures"
    assert digests(study) == before
    assert sorted(p.name for p in (project / "results").iterdir()) == sorted(links)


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
