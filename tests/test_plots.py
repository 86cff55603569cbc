"""The figures carry the study's style without changing anybody else's matplotlib settings."""

import ast
import json
import subprocess
import sys

import matplotlib as mpl
import numpy as np
import pandas as pd
import pytest
from helpers import ROOT

from armvae.layout import TERMS
from armvae.report import plots

IMPORT_CHANGES_NOTHING = """
import matplotlib as mpl
before = dict(mpl.rcParams)
import armvae.report.plots
changed = [k for k, v in mpl.rcParams.items() if before[k] != v]
assert not changed, changed
"""


def test_importing_the_module_changes_no_matplotlib_setting():
    result = subprocess.run([sys.executable, "-c", IMPORT_CHANGES_NOTHING], capture_output=True)
    assert result.returncode == 0, result.stderr.decode()


def notebook_imports(name: str) -> str:
    """The import statements of a notebook's code cells, as source."""
    cells = json.loads((ROOT / "notebooks" / f"{name}.ipynb").read_text())["cells"]
    trees = [ast.parse("".join(c["source"])) for c in cells if c["cell_type"] == "code"]
    imports = [n for tree in trees for n in tree.body if isinstance(n, ast.Import | ast.ImportFrom)]
    return "\n".join(ast.unparse(n) for n in imports)


# the notebook whose imports load torch: it decodes models (explore does too, but loads torch on
# first use, in armvae.load_run)
IMPORTS_TORCH = {"trajectories"}


@pytest.mark.parametrize("notebook", sorted(p.stem for p in (ROOT / "notebooks").glob("*.ipynb")))
def test_only_the_notebook_that_decodes_models_imports_torch(notebook):
    """The notebooks that draw from the study's files need not pay torch's import (seconds of
    every such notebook job); the check reads each notebook's own imports."""
    code = f"{notebook_imports(notebook)}\nimport sys\nprint('torch' in sys.modules)"
    loaded = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    assert loaded.split() == [str(notebook in IMPORTS_TORCH)]


def test_a_figure_is_drawn_in_the_style_and_the_settings_are_restored(tmp_path):
    before = dict(mpl.rcParams)
    history = pd.DataFrame(
        {"epoch": [1, 2], **{f"{s}_{t}": [2.0, 1.0] for s in ("train", "test") for t in TERMS}}
    )
    fig = plots.training_curves({"VAE": history}, title="3d")
    plots.save_figure(fig, tmp_path / "curves")
    assert {k for k, v in mpl.rcParams.items() if before[k] != v} == set()
    ax = fig.axes[0]
    assert ax.get_facecolor() == mpl.colors.to_rgba(plots.STYLE["axes.facecolor"])
    assert any(line.get_visible() for line in ax.get_xgridlines())  # "whitegrid"
    assert fig.get_suptitle() == "3d"
    assert (tmp_path / "curves.png").stat().st_size > 0 and (tmp_path / "curves.pdf").is_file()


def test_a_hand_run_saves_nothing_and_a_saved_figure_is_the_same_bytes_again(tmp_path):
    fig = plots.message(["nothing to draw"])
    assert plots.save_figure(fig, None) == [] and not list(tmp_path.iterdir())
    first = [p.read_bytes() for p in plots.save_figure(fig, tmp_path / "a")]
    again = [p.read_bytes() for p in plots.save_figure(fig, tmp_path / "a")]
    assert first == again  # no creation date in the PDF


def test_figure_3_orders_latents_by_the_matching_and_greys_inactive_ones():
    permutation = np.array([2, 0, 1])
    matrix = np.eye(3)[:, permutation]  # factor i is latent argsort(permutation)[i]
    fig = plots.correlation_matrices({"model": (matrix, [0, 2])}, ["f1", "f2", "f3"])
    ax = fig.axes[0]
    drawn = np.asarray(ax.images[0].get_array())
    np.testing.assert_array_equal(drawn, np.eye(3))  # the matched pairs on the diagonal
    ticks = {t.get_text(): t.get_color() for t in ax.get_xticklabels()}
    assert [t.get_text() for t in ax.get_xticklabels()] == ["z2", "z3", "z1"]
    assert ticks["z2"] == "0.6" and ticks["z1"] == ticks["z3"] == "black"
    faded = [p for p in ax.patches if p.get_facecolor()[:3] == (1, 1, 1)]
    assert [(p.get_x(), p.get_width(), p.get_height()) for p in faded] == [(-0.5, 1, 3)]
    assert "inactive" in fig.get_supxlabel()
    every_active = plots.correlation_matrices({"model": (matrix, [0, 1, 2])}, ["f1", "f2", "f3"])
    assert every_active.get_supxlabel() == ""  # no note where nothing is faded


def test_figure_5_overlays_every_value_of_a_latent_in_its_panel_on_one_scale_per_variant():
    values = np.linspace(-3, 3, 4)
    t = np.linspace(0, 1, 20)[:, None]
    blocks = {}
    for variant, dims, size in (("2d", 2, 1.0), ("3d", 3, 5.0)):
        paths = {i: np.stack([size * v * t * np.ones(dims) for v in values]) for i in (4, 9)}
        blocks[variant] = (paths, {4: 0.5, 9: 0.25}, np.zeros((20, dims)))
    fig = plots.traversals(blocks, values)
    panels = [ax for ax in fig.axes if ax.get_title()]
    assert [ax.get_title() for ax in panels] == ["latent 5: s = 0.500", "latent 10: s = 0.250"] * 2
    for ax in panels:  # z = 0, then each value's path with its start and end markers
        assert len(ax.get_lines()) == 1 + 3 * len(values)
        colours = [line.get_color() for line in ax.get_lines()[1::3]]
        assert len(set(map(tuple, colours))) == len(values)  # one colour per value
    assert panels[0].get_xlim() == panels[1].get_xlim() != panels[2].get_xlim()
