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
    command = [sys.executable, "-m", "papermill", str(notebook), str(output), "-k", "python3",
               "--no-progress-bar", "--cwd", str(cwd), "-y", json.dumps(parameters)]  # fmt: skip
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


@pytest.fixture
def project(tmp_path, smoke_run, sensitivity_run) -> Path:
    """A checkout's layout around finished studies: notebooks/ beside a results/ folder that
    holds the smoke study (linked, not copied), and its sensitivity study as results/sensitivity."""
    shutil.copytree(ROOT / "notebooks", tmp_path / "notebooks")
    results = tmp_path / "results"
    results.mkdir()
    for entry in smoke_run.iterdir():
        (results / entry.name).symlink_to(entry)
    (results / "sensitivity").symlink_to(sensitivity_run)
    return tmp_path


@pytest.mark.workflow
@pytest.mark.slow
def test_a_hand_run_of_any_notebook_leaves_the_results_as_they_were(
    project, smoke_run, sensitivity_run, tmp_path
):
    before = digests(smoke_run, sensitivity_run)
    for notebook in NOTEBOOKS:  # their own defaults: the study in ../results
        code = execute(
            project / "notebooks" / notebook.name,
            tmp_path / f"hand_{notebook.name}",
            project / "notebooks",
        )
        # each figure the workflow would have saved is shown instead
        saved = sum("plots.save_figure(" in "".join(c["source"]) for c in code)
        shown = sum("image/png" in o.get("data", {}) for c in code for o in c["outputs"])
        assert shown >= max(saved, 1), f"{notebook.name} showed {shown} of {saved} figures"
    assert digests(smoke_run, sensitivity_run) == before
    assert sorted(p.name for p in (project / "results").iterdir()) == sorted(
        [*(p.name for p in smoke_run.iterdir()), "sensitivity"]
    )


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
