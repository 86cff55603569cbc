"""The figures, a module each: catalogued once, short functions, and drawn in the study's style
without changing anybody else's matplotlib settings."""

import ast
import importlib
import json
import re
import subprocess
import sys
from typing import NamedTuple

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest
import seaborn as sns
from helpers import ROOT, shown_whole
from matplotlib.animation import PillowWriter
from matplotlib.figure import Figure
from matplotlib.transforms import Bbox
from PIL import Image, ImageSequence

from armvae.data.dataset import DatasetSpec, spatial_channels, trajectories
from armvae.data.kinematics import joint_positions
from armvae.layout import TERMS
from armvae.report import figures as catalogue
from armvae.report.figures import (
    arm,
    correlations,
    metric_curves,
    reconstructions,
    sensitivity,
    style,
    sweeps,
    training_curves,
    trajectory_panels,
    traversal_animation,
    traversals,
)
from armvae.report.figures import trajectories as trajectories_figure
from armvae.report.figures.panels import workspace

IMPORT_CHANGES_NOTHING = """
import matplotlib as mpl
before = dict(mpl.rcParams)
import armvae.report.figures
changed = [k for k, v in mpl.rcParams.items() if before[k] != v]
assert not changed, changed
"""


@pytest.fixture(autouse=True)
def closed_figures():
    """Each test's figures closed after it: pyplot keeps every figure it made."""
    yield
    plt.close("all")


FIGURES = ROOT / "src" / "armvae" / "report" / "figures"
LONGEST = 60  # lines of a function, its docstring too


def test_every_figure_module_declares_its_name_file_and_drawing_and_is_catalogued_once():
    names = sorted(
        p.stem for p in FIGURES.glob("*.py") if p.stem not in {"__init__", *catalogue.SHARED}
    )
    modules = [importlib.import_module(f"armvae.report.figures.{name}") for name in names]
    for module in modules:
        assert isinstance(module.NAME, str) and callable(module.draw), module.__name__
        assert module.FILE is None or isinstance(module.FILE, str), module.__name__
    assert sorted((*catalogue.SAVED, *catalogue.ANIMATED, *catalogue.SHOWN)) == names
    saved, animated, shown = (
        [getattr(catalogue, name) for name in group]
        for group in (catalogue.SAVED, catalogue.ANIMATED, catalogue.SHOWN)
    )
    listed = [*saved, *animated, *shown]
    assert len({m.NAME for m in listed}) == len(listed)
    files = [m.FILE for m in (*saved, *animated)]
    assert None not in files and len(set(files)) == len(files)
    assert all(m.FILE is None for m in shown)  # shown, never saved
    # what the catalogue read from the modules' sources is what the modules say
    assert {m.NAME: m.FILE for m in saved} == catalogue.FIGURES
    assert {m.NAME: m.FILE for m in animated} == catalogue.ANIMATIONS


def test_a_figure_module_without_a_literal_name_is_refused_by_its_file(tmp_path, monkeypatch):
    (tmp_path / "odd.py").write_text('NAME = "odd"\nFILE = "odd_" + "{variant}"\n')
    monkeypatch.setattr(catalogue, "__file__", str(tmp_path / "__init__.py"))
    with pytest.raises(ImportError, match=r"odd\.py: a figure module assigns NAME and FILE"):
        catalogue.declared("odd")


def test_parsing_the_workflow_imports_no_drawing_library(tmp_path):
    """Snakemake parses the Snakefile for every command, and in every job of a cluster run:
    the figures' catalogue it reads must not bring matplotlib or seaborn along."""
    result = subprocess.run(
        [sys.executable, "-X", "importtime", "-m", "snakemake", "-n", "--directory", str(tmp_path)],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    imported = set(re.findall(r"\|\s+([\w.]+)$", result.stderr, re.M))
    assert "armvae.report.figures" in imported
    assert not {"matplotlib", "seaborn"} & imported


def test_the_rules_declare_every_saved_figure_by_its_catalogued_name():
    rules = "".join(p.read_text() for p in (ROOT / "workflow" / "rules").glob("*.smk"))
    declared = set(re.findall(r"\bfigure\(\s*\"(\w+)\"", rules))
    assert declared == set(catalogue.FIGURES)
    assert set(re.findall(r"\banimation\(\s*\"(\w+)\"", rules)) == set(catalogue.ANIMATIONS)


def test_no_function_of_a_figure_is_over_60_lines():
    """A figure reads as its draw() and a few named helpers, each short enough to see whole (no
    module of the library over 400 lines: tests/test_study.py)."""
    long = []
    for path in sorted(FIGURES.glob("*.py")):
        text = path.read_text()
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                lines = node.end_lineno - node.lineno + 1
                if lines > LONGEST:
                    long.append(f"{path.name}: {node.name}, {lines} lines")
    assert not long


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
    fig = training_curves.draw({"VAE": history}, title="3d")
    style.save_figure(fig, tmp_path / "curves")
    assert {k for k, v in mpl.rcParams.items() if before[k] != v} == set()
    ax = fig.axes[0]
    assert ax.get_facecolor() == mpl.colors.to_rgba(style.STYLE["axes.facecolor"])
    assert any(line.get_visible() for line in ax.get_xgridlines())  # "whitegrid"
    assert fig.get_suptitle() == "3d"
    assert (tmp_path / "curves.png").stat().st_size > 0 and (tmp_path / "curves.pdf").is_file()


def test_a_hand_run_saves_nothing_and_a_saved_figure_is_the_same_bytes_again(tmp_path):
    fig = style.message(["nothing to draw"])
    assert style.save_figure(fig, None) == [] and not list(tmp_path.iterdir())
    first = [p.read_bytes() for p in style.save_figure(fig, tmp_path / "a")]
    again = [p.read_bytes() for p in style.save_figure(fig, tmp_path / "a")]
    assert first == again  # no creation date in the PDF


def test_figure_3_orders_latents_by_the_matching_and_greys_inactive_ones():
    permutation = np.array([2, 0, 1])
    matrix = np.eye(3)[:, permutation]  # factor i is latent argsort(permutation)[i]
    fig = correlations.draw({"model": (matrix, [0, 2])}, ["f1", "f2", "f3"], active_threshold=0.01)
    ax = fig.axes[0]
    drawn = np.asarray(ax.images[0].get_array())
    np.testing.assert_array_equal(drawn, np.eye(3))  # the matched pairs on the diagonal
    ticks = {t.get_text(): t.get_color() for t in ax.get_xticklabels()}
    assert [t.get_text() for t in ax.get_xticklabels()] == ["z2", "z3", "z1"]
    assert ticks["z2"] == "0.6" and ticks["z1"] == ticks["z3"] == "black"
    hatched = [p for p in ax.patches if p.get_hatch() and not p.get_fill()]
    assert [(p.get_x(), p.get_width(), p.get_height()) for p in hatched] == [(-0.5, 1, 3)]
    assert fig.get_supxlabel().endswith("inactive latents (Var(mu) at most 0.01)")
    assert fig.axes[-1].get_xlabel() == "|r|, Pearson's"  # the colour bar, not a config key
    every_active = correlations.draw({"model": (matrix, [0, 1, 2])}, ["f1", "f2", "f3"])
    assert every_active.get_supxlabel() == ""  # no note where nothing is faded


def traversal_blocks(size: float = 1.0, latents=(4, 9), n_values: int = 4) -> dict:
    """Figure 5's blocks of a planted model whose paths reach ``size`` metres: straight lines
    from the origin, one per value, for each variant."""
    t = np.linspace(0, 1, 20)[:, None]
    blocks = {}
    for variant, dims in (("2d", 2), ("3d", 3)):
        values = np.linspace(-1, 1, n_values)
        paths = {i: np.stack([size * v * t * np.ones(dims) for v in values]) for i in latents}
        scores = {i: 0.5 / (k + 1) for k, i in enumerate(latents)}
        blocks[variant] = (paths, scores, np.zeros((20, dims)))
    return blocks


def test_figure_5_overlays_every_value_of_a_latent_in_its_panel_on_one_scale():
    values = np.linspace(-3, 3, 4)
    fig = traversals.draw(traversal_blocks(), values, (0.5, 0.5), title="VAE (1, 0)")
    panels = [ax for ax in fig.axes if ax.get_title()]
    titles = [ax.get_title() for ax in panels]
    assert titles == [
        f"{v}, latent {i}\ns = {s}" for v in ("2d", "3d") for i, s in ((5, "0.500"), (10, "0.250"))
    ]
    for ax in panels:  # z = 0, then each value's path with its start and end markers
        assert len(ax.get_lines()) == 1 + 3 * len(values)
        colours = [line.get_color() for line in ax.get_lines()[1::3]]
        assert len(set(map(tuple, colours))) == len(values)  # one colour per value
    # one scale, the arm's workspace (1 m), in every panel of both variants
    assert {ax.get_xlim() for ax in panels} == {workspace((0.5, 0.5))} == {(-1.05, 1.05)}
    assert fig.texts[0].get_text() == "VAE (1, 0)"


def test_figure_5_draws_every_model_on_the_same_scale():
    """A model whose traversals move the end effector by 0.15 m and one that moves it by 0.6 m
    are drawn on the same axes, so that their figures compare."""
    small, large = (
        traversals.draw(traversal_blocks(size), np.linspace(-3, 3, 4), (0.5, 0.5))
        for size in (0.15, 0.6)
    )
    limits = [
        [(ax.get_xlim(), ax.get_ylim()) for ax in f.axes if ax.get_title()] for f in (small, large)
    ]
    assert limits[0] == limits[1]
    both = [ax for f in (small, large) for ax in f.axes if ax.name == "3d"]
    assert {ax.get_zlim() for ax in both} == {(-1.05, 1.05)}


def test_the_reconstructions_draw_each_test_trajectory_and_its_reconstruction_and_error():
    """A row per variant, a panel per trajectory: its path and its reconstruction's, each with
    its two ends; the error is the mean absolute difference of the paths, in metres."""
    t = np.linspace(0, 1, 20)
    blocks = {}
    for variant, dims in (("2d", 2), ("3d", 3)):
        data = np.stack([np.stack([t * k / 3] * dims, axis=-1) for k in (1, 2, 3)])
        blocks[variant] = reconstructions.reconstructed(np.array([4, 9, 11]), data, data + 0.1)
    assert blocks["2d"].errors == pytest.approx([0.1, 0.1, 0.1])
    fig = reconstructions.draw(blocks, (0.5, 0.5), "VAE (1, 0), seed 0")
    panels = [ax for ax in fig.axes if ax.get_title()]
    assert [ax.get_title() for ax in panels] == [
        f"{v} #{i}\nMAE 0.100 m" for v in ("2d", "3d") for i in (4, 9, 11)
    ]
    assert [ax.name for ax in panels] == ["rectilinear"] * 3 + ["3d"] * 3
    for ax in panels:  # the data, its ends, the reconstruction, its ends
        assert len(ax.get_lines()) == 6 and ax.get_xlim() == (-1.05, 1.05)
        assert [line.get_linestyle() for line in ax.get_lines()[::3]] == ["-", "--"]
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels == ["test trajectory", "reconstruction", "start", "end"]


def planted_traversal(variant: str, values: np.ndarray) -> traversal_animation.ArmTraversal:
    """A traversal of latent 7 (index 6) by an exact decoder: each value's trajectory is the
    arm's own, its factors moving with the value; z = 0 decodes to the middle one."""
    spec = DatasetSpec(variant, 1, 0.7, 20, (0.5, 0.3), 0)
    factors = np.linspace(-1, 1, 15) + values[:, None] * np.linspace(0.3, -0.3, 15)
    swept = trajectories(factors.astype(np.float32), spec)
    origin = swept[len(values) // 2][:, spatial_channels(spec.channels)]
    return traversal_animation.arm_traversal(6, swept, origin, spec.channels, spec.link_lengths)


def test_the_animated_arm_is_posed_by_the_decoded_angles_and_seen_as_its_variant_sees_it():
    values = np.linspace(-3, 3, 5)
    steps = np.linspace(0, 19, traversal_animation.ARM_POSES).round().astype(int)
    for variant, dims in (("2d", 2), ("3d", 3)):
        panel = planted_traversal(variant, values)
        assert panel.paths.shape == (5, 20, dims)
        assert panel.arms.shape == (5, traversal_animation.ARM_POSES, 3, dims)  # base, elbow, tip
        assert not panel.arms[:, :, 0].any()
        np.testing.assert_allclose(panel.arms[:, :, -1], panel.paths[:, steps], atol=1e-6)
        elbow = np.linalg.norm(panel.arms[:, :, 1], axis=-1)  # link 1 (0.5 m), seen from above
        assert np.allclose(elbow, 0.5) == (dims == 3) and (elbow <= 0.5 + 1e-6).all()


def test_the_animated_traversal_is_an_apng_of_a_frame_per_value_on_one_scale(tmp_path):
    values = np.linspace(-3, 3, 4)
    panels = {v: planted_traversal(v, values) for v in ("2d", "3d")}
    animation = traversal_animation.draw(panels, values, "VAE (beta 1, gamma 0)")
    fig = plt.gcf()  # the animation's
    assert len(list(animation.new_frame_seq())) == len(values)
    save = traversal_animation.save_animation
    assert save(animation, None) is None and not list(tmp_path.iterdir())
    path = save(animation, tmp_path / "traversal_vae")
    assert list(tmp_path.iterdir()) == [path] and path.name == "traversal_vae.png"
    with Image.open(path) as png:  # animated, looping: what the report and browsers play
        assert (png.format, png.is_animated, png.n_frames) == ("PNG", True, len(values))
        assert png.info["loop"] == 0 and png.info["duration"] == 1000 / 4
        size, dpi = traversal_animation.ANIMATION_SIZE, traversal_animation.ANIMATION_DPI
        assert png.size == tuple(round(i * dpi) for i in size)
        frames = [np.asarray(frame.convert("RGB")) for frame in ImageSequence.Iterator(png)]
    assert (frames[0] != frames[-1]).any() and path.stat().st_size < 300_000
    above, in_3d = fig.axes
    assert (above.get_xlabel(), above.get_ylabel()) == ("x [m]", "y [m]") and above.name != "3d"
    assert (in_3d.get_xlabel(), in_3d.get_zlabel(), in_3d.name) == ("x [m]", "z [m]", "3d")
    assert fig.get_suptitle() == "VAE (beta 1, gamma 0)"
    seen = []  # each frame's titles and limits, as it is written

    def record(frame: int, total: int) -> None:
        seen.append([(ax.get_title(), ax.get_xlim(), ax.get_ylim()) for ax in fig.axes])

    animation.save(tmp_path / "again.gif", writer=PillowWriter(fps=4), progress_callback=record)
    titles = [[title for title, _, _ in frame] for frame in seen]
    assert titles == [[f"2d: latent 7 = {v:+.2f}", f"3d: latent 7 = {v:+.2f}"] for v in values]
    assert all([lims for _, *lims in frame] == [lims for _, *lims in seen[0]] for frame in seen)
    for ax, panel in zip(fig.axes, panels.values(), strict=True):  # every frame within the scale
        low, high = ax.get_xlim()
        assert low <= panel.paths.min() and panel.arms.max() <= high


CHANNELS_2D, CHANNELS_3D = ["x", "y", "q1", "q2", "q3"], ["x", "y", "z", "q1", "q2", "q3"]


def planted_trajectories(n: int, channels: list[str], seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).normal(size=(n, 20, len(channels))).cumsum(axis=1) * 0.05


def test_figure_1_draws_the_chosen_examples_of_each_split_five_abreast_on_one_scale():
    splits = {
        "train": planted_trajectories(12, CHANNELS_2D),
        "test": planted_trajectories(9, CHANNELS_2D, 1),
    }
    fig = trajectories_figure.draw(splits, CHANNELS_2D, 7, 3, (0.5, 0.5))
    rng = np.random.default_rng(3)
    chosen = {s: np.sort(rng.choice(len(d), 7, replace=False)) for s, d in splits.items()}
    grid = np.array(fig.axes).reshape(4, 5)  # two rows of five per split
    shown = [ax for ax in grid.flat if ax.get_visible()]
    assert [ax.get_title() for ax in shown] == [f"#{i}" for s in splits for i in chosen[s]]
    assert [ax.get_visible() for ax in grid[1]] == [True] * 2 + [False] * 3
    for ax, (split, index) in zip(shown, [(s, i) for s in splits for i in chosen[s]], strict=True):
        path = splits[split][index][:, :2]
        inner, start, end = ax.get_lines()  # the path, its start and its end
        np.testing.assert_allclose(np.column_stack(inner.get_data()), path[1:-1])
        np.testing.assert_allclose(np.column_stack(start.get_data()), path[:1])
        np.testing.assert_allclose(np.column_stack(end.get_data()), path[-1:])
        assert ax.get_xlim() == ax.get_ylim() == shown[0].get_xlim()  # one scale
    assert [ax.get_xlabel() for ax in grid[3] if ax.get_visible()] == ["x [m]"] * 2
    assert {ax.get_ylabel() for ax in grid[:, 0]} == {"y [m]"}
    labels = [t.get_text() for ax in grid[:, 0] for t in ax.texts]
    assert labels == ["train", "train", "test", "test"]
    three_d = trajectories_figure.draw(
        {"train": planted_trajectories(3, CHANNELS_3D)}, CHANNELS_3D, 2, 0, (0.5, 0.5)
    )
    assert [ax.name for ax in three_d.axes if ax.get_visible()] == ["3d", "3d"]


def test_figure_2_draws_the_arm_from_above_and_in_its_vertical_plane():
    q, lengths = (0.6, 0.7, -1.2), (0.5, 0.5)
    fig = arm.draw(q, lengths, CHANNELS_2D, title="2d, config test")
    above, plane = fig.axes
    joints = joint_positions(*q, lengths)
    links = above.get_lines()[0]  # base, elbow, end effector from above
    np.testing.assert_allclose(np.column_stack(links.get_data()), joints[:, :2])
    np.testing.assert_allclose(above.collections[0].get_offsets(), joints[:, :2])
    assert [t.get_text() for t in above.texts] == ["base", "elbow", "end effector", "q1"]
    vertical = plane.get_lines()[2]  # the links in the plane: distance from the z axis, z
    rho = np.hypot(joints[:, 0], joints[:, 1])
    np.testing.assert_allclose(
        np.column_stack(vertical.get_data()), np.column_stack([rho, joints[:, 2]])
    )
    assert {"q2", "q3"} <= {t.get_text() for t in plane.texts}
    assert (above.get_xlabel(), plane.get_ylabel()) == ("x [m]", "z [m]")
    assert fig.get_suptitle().splitlines() == [
        "3-DoF arm at q = (0.60, 0.70, -1.20) rad, l1 = 0.5 m, l2 = 0.5 m",
        "2d, config test",
    ]
    three_d = arm.draw(q, lengths, CHANNELS_3D)
    assert three_d.axes[0].name == "3d" and "x, y, z are observed" in three_d.axes[0].get_title()


def sweep(betas, gammas, family) -> pd.DataFrame:
    rows = [(b, g) for b in betas for g in gammas]
    return pd.DataFrame(
        {
            "model": [f"{family} {b} {g}" for b, g in rows],
            "beta": [b for b, _ in rows],
            "gamma": [g for _, g in rows],
            "recon_mae": [0.1 * (1 + i) for i in range(len(rows))],
            "kl_latent": [10.0 - i for i in range(len(rows))],
            "mean_corr": [0.3 + 0.05 * i for i in range(len(rows))],
            "decorrelation": [0.01 * (i + 1) for i in range(len(rows))],
        }
    )


BASELINES = {
    "AE": pd.Series({"recon_mae": 0.05, "mean_corr": 0.2, "kl_latent": np.nan}),
    "VAE": pd.Series({"recon_mae": 0.1, "mean_corr": 0.3, "kl_latent": 20.0}),
}


def test_figure_4_draws_a_point_per_configuration_in_a_row_per_hyper_parameter():
    data = sweep([1.0, 5.0], [0.1, 1.0], "d")
    fig = sweeps.draw("beta-Decorr VAE", data, title="3d", baselines=BASELINES)
    grid = np.array([ax for ax in fig.axes]).reshape(3, 3)  # metrics, beta, gamma
    for panels, h in zip(grid, (None, "beta", "gamma"), strict=True):
        pairs = sweeps.SWEEP_PAIRS if h is None else [(h, y) for y in sweeps.HYPER_TARGETS]
        for ax, (x, y) in zip(panels, pairs, strict=True):
            (points,) = ax.collections  # one point per configuration, at its (x, y)
            np.testing.assert_allclose(points.get_offsets(), data[[x, y]].to_numpy())
            labels = (ax.get_xlabel(), ax.get_ylabel())
            assert labels == (style.AXIS_LABELS[x], style.AXIS_LABELS[y])
    # the baselines' lines where they have a value: the AE has no KL (mean corr vs KL: three)
    assert len(grid[0, 0].get_lines()) == 4 and len(grid[0, 2].get_lines()) == 3
    assert grid[1, 0].get_xscale() == "log" and grid[2, 0].get_xscale() == "log"
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert legend == ["gamma 0.1", "gamma 1", "beta 1", "beta 5", "AE", "VAE"]
    markers = {line.get_marker() for line in fig.legends[0].get_lines()[2:4]}
    assert markers == set(style.MARKERS[:2])  # beta's marker where gamma varies too
    assert fig.get_suptitle() == "beta-Decorr VAE: 3d"
    inches = fig.get_size_inches()  # a page, whatever the family, and whole in the report
    assert max(inches) <= 7.0 and shown_whole(tuple(round(i * style.DPI) for i in inches))
    few = sweeps.draw("beta-VAE", data.iloc[:1], title="3d")
    assert "fewer than two completed" in few.axes[0].texts[0].get_text()


def test_figure_4_colours_every_panel_by_one_hyper_parameter():
    """Colour means one thing in a family's figure: gamma where the family varies it (beta
    the marker), beta where only beta varies; the baselines' lines are grey."""
    for betas, gammas, hue in (
        ([1.0, 5.0], [0.1, 1.0], "gamma"),
        ([1.0, 5.0, 100.0], [0.0], "beta"),
    ):
        data = sweep(betas, gammas, "f")
        fig = sweeps.draw("family", data, baselines=BASELINES)
        palette = sns.color_palette(
            sweeps.HUE_PALETTES.get(hue, sweeps.HUE_PALETTE), data[hue].nunique()
        )
        values = sorted(data[hue].unique())
        expected = [mpl.colors.to_rgba(palette[values.index(v)]) for v in data[hue]]
        for ax in fig.axes:
            (points,) = ax.collections
            np.testing.assert_allclose(points.get_facecolors(), expected)
            lines = {mpl.colors.to_rgba(line.get_color()) for line in ax.get_lines()}
            assert lines <= {mpl.colors.to_rgba("0.2")}


def test_every_family_s_figure_4_spans_a_metric_over_one_range():
    families = [sweep([1.0, 5.0], [0.0], "b"), sweep([1.0], [0.0, 1.0, 5.0], "d") * 3]
    limits = sweeps.sweep_limits(families, BASELINES)
    figures = [sweeps.draw("f", data, limits=limits) for data in families]
    for metric in ("recon_mae", "kl_latent", "mean_corr"):  # the baselines' values inside
        low, high = limits[metric]
        everything = pd.concat(
            [*(f[metric] for f in families), *(b[[metric]] for b in BASELINES.values())]
        )
        assert low < everything.min() and everything.max() < high
    mae_vs_corr = [fig.axes[0] for fig in figures]
    assert {ax.get_xlim() for ax in mae_vs_corr} == {limits["recon_mae"]}
    assert {ax.get_ylim() for ax in mae_vs_corr} == {limits["mean_corr"]}
    assert {fig.axes[5].get_ylim() for fig in figures} == {limits["decorrelation"]}


def test_the_sensitivity_figure_draws_every_ratio_per_metric_and_marks_a_collapsed_kl():
    settings, labels = ["baseline", "reconstruction-mean"], ["AE", "VAE (1, 0)"]
    long = pd.DataFrame(
        [
            {"setting": s, "label": label, "metric": m, "ratio": r}
            for m, ratios in (
                ("recon_mae", (1.0, 2.0, 0.5, 1.5)),
                ("kl_latent", (0.001, 1.2, 3.0, 0.8)),
            )
            for (s, label), r in zip(
                [(s, label) for s in settings for label in labels], ratios, strict=True
            )
        ]
    )
    fig = sensitivity.draw(long, title="2d")
    mae, kl = fig.axes
    assert [t.get_text() for t in mae.get_xticklabels()] == settings
    assert (mae.get_title(), mae.get_yscale()) == (style.AXIS_LABELS["recon_mae"], "log")
    drawn = [c.get_offsets()[:, 1] for c in kl.collections[::2]]  # per label, its ratios
    np.testing.assert_allclose(np.concatenate(drawn), [sensitivity.RATIO_FLOOR, 3.0, 1.2, 0.8])
    assert len(kl.collections[1].get_offsets()) == 1  # the collapsed KL, marked on the floor
    assert [line.get_ydata()[0] for line in mae.get_lines()] == [1.0]  # the paper
    names = [t.get_text() for t in fig.legends[0].get_texts()]
    assert names[:2] == labels and "collapsed KL" in names[-1]


def test_trajectory_panels_draw_each_trajectory_s_path_and_joint_angles():
    a, b = planted_trajectories(2, CHANNELS_2D)
    fig = trajectory_panels.draw({"a": a, "b": b}, CHANNELS_2D, title="run")
    path_ax, angle_ax = fig.axes
    paths = path_ax.get_lines()[::3]  # each trajectory's path, then its start and its end
    for line, trajectory in zip(paths, (a, b), strict=True):
        np.testing.assert_allclose(np.column_stack(line.get_data()), trajectory[:, :2])
    assert [line.get_linestyle() for line in paths] == ["-", "--"]
    angles = angle_ax.get_lines()
    assert len(angles) == 2 * 3  # three joints each
    np.testing.assert_allclose(angles[4].get_ydata(), b[:, 3])  # b's q2
    (legend,) = fig.legends  # under the panels, over no path
    assert [t.get_text() for t in legend.get_texts()] == ["a", "b", "q1", "q2", "q3"]
    assert path_ax.get_legend() is None and angle_ax.get_legend() is None
    assert (angle_ax.get_ylabel(), fig.get_suptitle()) == ("joint angle [rad]", "run")
    three_d = trajectory_panels.draw({"a": planted_trajectories(1, CHANNELS_3D)[0]}, CHANNELS_3D)
    assert three_d.axes[0].name == "3d" and three_d.axes[0].get_zlabel() == "z [m]"


def test_training_curves_draw_train_and_test_per_term_for_each_run():
    histories = {
        label: pd.DataFrame(
            {
                "epoch": [1, 2, 3],
                **{
                    f"{s}_{t}": [3.0 * k, 2.0 * k, 1.0 * k]
                    for s in ("train", "test")
                    for k, t in enumerate(TERMS, start=1)
                },
            }
        )
        for label in ("VAE", "AE")
    }
    fig = training_curves.draw(histories)
    assert [ax.get_ylabel() for ax in fig.axes] == [training_curves.TERM_LABELS[t] for t in TERMS]
    for ax, term in zip(fig.axes, TERMS, strict=True):
        lines = ax.get_lines()  # per run its train (solid) and test (dashed) curve
        assert [line.get_linestyle() for line in lines] == ["-", "--"] * 2
        np.testing.assert_allclose(lines[1].get_ydata(), histories["VAE"][f"test_{term}"])
        assert ax.get_yscale() == "log"
    names = [t.get_text() for t in fig.legends[0].get_texts()]
    assert names == ["VAE", "AE", "train (solid)", "test (dashed)"]


def test_metric_curves_draw_each_run_s_metrics_against_epoch_in_order():
    curves = {
        "VAE": pd.DataFrame(
            {
                "epoch": [4, 1, 2],
                "recon_mae": [0.1, 0.3, 0.2],
                "kl_latent": [5.0, 9.0, 7.0],
                "mean_corr": [0.5, 0.3, 0.4],
                "active_units": [3, 15, 8],
            }
        ),
    }
    fig = metric_curves.draw(curves, title="3d")
    assert [ax.get_ylabel() for ax in fig.axes] == [
        style.AXIS_LABELS[m] for m in metric_curves.METRICS
    ]
    (line,) = fig.axes[0].get_lines()
    np.testing.assert_array_equal(line.get_xdata(), [1, 2, 4])
    np.testing.assert_array_equal(line.get_ydata(), [0.3, 0.2, 0.1])
    assert fig.axes[0].get_xscale() == "log"
    assert [t.get_text() for t in fig.axes[0].get_xticklabels()] == ["1", "2", "4"]


def test_a_message_figure_says_why_there_is_nothing_to_draw():
    fig = style.message(["3d", "no completed run"])
    style.footnote(fig, "config test")
    (ax,) = fig.axes
    assert not ax.axison and ax.texts[0].get_text() == "3d\nno completed run"
    assert fig.texts[0].get_text() == "config test"


def paper_figures(width: float) -> dict[str, Figure]:
    """Figures 1, 2, 3 and 5 (of each variant) ``width`` inches wide, of the default study's
    size: ten examples a split, five models' matrices, three latents a variant."""
    figures = {}
    for variant, channels in (("2d", CHANNELS_2D), ("3d", CHANNELS_3D)):
        splits = {s: planted_trajectories(12, channels, k) for k, s in enumerate(("train", "test"))}
        figures[f"1 {variant}"] = trajectories_figure.draw(
            splits, channels, 10, 0, (0.5, 0.5), width=width
        )
        figures[f"2 {variant}"] = arm.draw(
            (0.6, 0.7, -1.2), (0.5, 0.5), channels, f"{variant}, config default", width=width
        )
    rng = np.random.default_rng(0)
    panels = {
        f"VAE = beta-VAE = Decorr VAE {k}\nbeta 1, gamma 0\nmean corr 0.287, active only 0.287"
        "\n15 of 15 active, seed 0": (rng.uniform(size=(15, 15)), list(range(k, 15)))
        for k in range(5)
    }
    names = [f"q{j}.a{k}" for j in (1, 2, 3) for k in range(5)]
    figures["3"] = correlations.draw(panels, names, "3d, config default", width=width)
    title = "VAE / beta-VAE / Decorr VAE (beta 1, gamma 0), seed 0, config default"
    blocks = traversal_blocks(0.6, latents=(4, 9, 11), n_values=10)
    figures["5"] = traversals.draw(blocks, np.linspace(-3, 3, 10), (0.5, 0.5), title, width)
    return figures


# a config key (evaluation.correlation) or a metric's column (mean_corr) in a figure's text
CONFIG_KEY = re.compile(r"[a-z]_[a-z]|\b(?:dataset|model|training|families|evaluation|figures)\.")


class Drawn(NamedTuple):
    text: str
    size: float  # points
    extent: Bbox  # pixels, where it was drawn


def drawn_texts(fig: Figure) -> list[Drawn]:
    """Every text the figure draws (tick labels included, none out of its axis' view), as the
    renderer draws it: a 3D axes' texts are where they are only while it draws them."""
    renderer = fig.canvas.get_renderer()
    drawn = []
    draw_text = renderer.draw_text

    def record(gc, x, y, s, prop, angle, ismath=False, mtext=None):
        if s.strip():
            extent = mtext.get_window_extent(renderer) if mtext else Bbox([[x, y], [x, y]])
            drawn.append(Drawn(s, prop.get_size_in_points(), extent.frozen()))
        return draw_text(gc, x, y, s, prop, angle, ismath, mtext)

    renderer.draw_text = record
    try:
        fig.draw(renderer)
    finally:
        del renderer.draw_text
    return drawn


@pytest.mark.slow
@pytest.mark.parametrize("width", style.WIDTHS)
def test_the_paper_s_figures_are_as_wide_as_asked_with_no_text_under_7_pt_or_cut_off(
    width, default_config
):
    inches = style.WIDTHS[width]
    for name, fig in paper_figures(inches).items():
        assert fig.get_figwidth() == inches and fig.get_gid() == style.AT_SIZE, name  # uncropped
        texts = drawn_texts(fig)
        small = [(t.text, t.size) for t in texts if t.size < 7]
        assert not small, (name, small)
        keys = [t.text for t in texts if CONFIG_KEY.search(t.text)]
        assert not keys, (name, keys)  # what a key means, never the key
        bounds = fig.bbox.padded(1)
        outside = [
            t.text
            for t in texts
            if not (bounds.contains(*t.extent.p0) and bounds.contains(*t.extent.p1))
        ]
        assert not outside, (name, outside)
        pixels = tuple(round(i * style.DPI) for i in fig.get_size_inches())
        if width == default_config["figures"]["width"]:  # in the report, whole
            assert shown_whole(pixels), (name, pixels)


def test_a_3d_panel_names_its_axes_off_their_tick_labels_and_labels_z():
    """The one labelled 3D panel of figures 1, 2 and 5: z's tick labels shown, and no axis name
    (y's stood on a tick label) over any tick label."""
    splits = {"train": planted_trajectories(6, CHANNELS_3D)}
    figures = [
        trajectories_figure.draw(splits, CHANNELS_3D, 6, 0, (0.5, 0.5), width=w)
        for w in style.WIDTHS.values()
    ]
    figures.append(arm.draw((0.6, 0.7, -1.2), (0.5, 0.5), CHANNELS_3D))
    figures += [
        traversals.draw(traversal_blocks(), np.linspace(-3, 3, 4), (0.5, 0.5), width=w)
        for w in style.WIDTHS.values()
    ]
    for fig in figures:
        fig.canvas.draw()
        (labelled,) = [ax for ax in fig.axes if ax.name == "3d" and ax.get_zlabel()]
        ticks = [
            t.get_window_extent()
            for axis in (labelled.xaxis, labelled.yaxis, labelled.zaxis)
            for t in axis.get_ticklabels()
            if t.get_visible() and t.get_text()
        ]
        assert any(t.get_text() for t in labelled.zaxis.get_ticklabels())
        for axis in (labelled.xaxis, labelled.yaxis, labelled.zaxis):
            name = axis.label.get_window_extent()
            assert not any(name.overlaps(tick) for tick in ticks), axis.label.get_text()


def test_a_panel_that_draws_nothing_of_the_data_is_refused_by_name(tmp_path):
    """An empty frame shows nothing: the budget figure of a variant without a trend drew only
    its reference lines. A panel with data, a message or a hidden panel is fine."""
    fig, (drawn, empty, hidden) = plt.subplots(1, 3)
    drawn.plot([0, 1], [0, 1])
    empty.axhline(0.5)  # a reference line across the panel: not data
    empty.axvline(0.5)
    empty.set_ylabel("latent KL (nats)")
    hidden.set_visible(False)
    assert style.empty_panels(fig) == ["latent KL (nats)"]
    with pytest.raises(ValueError, match=r"nothing drawn in latent KL \(nats\)"):
        style.save_figure(fig, tmp_path / "budget_3d")
    assert not list(tmp_path.iterdir())
    assert style.empty_panels(style.message(["3d", "no trend"])) == []
