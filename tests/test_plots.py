"""The figures carry the study's style without changing anybody else's matplotlib settings."""

import subprocess
import sys

import matplotlib as mpl
import pandas as pd

from armvae import plots
from armvae.models import TERMS

IMPORT_CHANGES_NOTHING = """
import matplotlib as mpl
before = dict(mpl.rcParams)
import armvae.plots
changed = [k for k, v in mpl.rcParams.items() if before[k] != v]
assert not changed, changed
"""


def test_importing_the_module_changes_no_matplotlib_setting():
    result = subprocess.run([sys.executable, "-c", IMPORT_CHANGES_NOTHING], capture_output=True)
    assert result.returncode == 0, result.stderr.decode()


def test_a_figure_is_drawn_in_the_style_and_the_settings_are_restored(tmp_path):
    before = dict(mpl.rcParams)
    history = pd.DataFrame({"epoch": [1, 2], **{f"{s}_{t}": [2.0, 1.0] for s in ("train", "test")
                                                for t in TERMS}})  # fmt: skip
    fig = plots.training_curves({"VAE": history}, title="3d")
    plots.save_figure(fig, tmp_path / "curves")
    assert {k for k, v in mpl.rcParams.items() if before[k] != v} == set()
    ax = fig.axes[0]
    assert ax.xaxis.label.get_fontsize() == plots.STYLE["axes.labelsize"]  # seaborn's "paper"
    assert any(line.get_visible() for line in ax.get_xgridlines())  # "whitegrid"
    assert fig.get_suptitle() == "3d"
    assert (tmp_path / "curves.png").stat().st_size > 0 and (tmp_path / "curves.pdf").is_file()
