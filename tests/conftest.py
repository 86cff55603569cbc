"""Fixtures shared by the suite; plain helpers are in helpers.py."""

import copy
import dataclasses
import shutil
from pathlib import Path

import pytest
import yaml
from helpers import EVALUATION_SETTINGS, ROOT, SMOKE, snakemake

from armvae.data.dataset import DatasetSpec, generate, load
from armvae.evaluate.scoring import evaluate
from armvae.files import write_json
from armvae.layout import RunFiles
from armvae.study import Run, paper_point
from armvae.train.loop import train

# A small run that trains in seconds: every test that trains builds its runs from this
SMALL_RUN = Run(
    variant="3d",
    objective="vae",
    hyper=(1.0, 1.0),  # beta, gamma
    seed=7,
    epochs=2,
    batch_size=64,
    learning_rate=1e-3,
    hidden=(64, 32),
    latent_dim=15,
    compile=False,
    precision="fp32",
    snapshots=(),
    normalisation="standardise",
    reconstruction="sum",
    decov_on="z",
    reconstruction_weight=1.0,
)


# The studies that many tests read, each run once per session (below). `make test` spreads the
# tests over the cores with pytest-xdist (--dist loadgroup), each worker a session of its own:
# the tests of one study go to one worker, so that no study is run twice.
SHARED_STUDIES = ("smoke_run", "sensitivity_run")


def pytest_collection_modifyitems(items):
    for item in items:
        studies = [s for s in SHARED_STUDIES if s in getattr(item, "fixturenames", ())]
        if len(studies) > 1:
            raise pytest.UsageError(f"{item.nodeid} reads {studies}: one shared study per test")
        if studies:
            item.add_marker(pytest.mark.xdist_group(studies[0]))


@pytest.fixture(scope="session")
def default_config() -> dict:
    return yaml.safe_load((ROOT / "config.yaml").read_text())


@pytest.fixture
def config(default_config) -> dict:
    """A fresh, mutable copy of config.yaml."""
    return copy.deepcopy(default_config)


@pytest.fixture(scope="session")
def make_run():
    """Build a small training run, changing the fields given, the paper's beta and gamma among
    them: ``make_run(beta=None)`` is the AE."""

    def build(**changes) -> Run:
        if "beta" in changes or "gamma" in changes:
            beta = changes.pop("beta", SMALL_RUN.beta)
            point = paper_point(beta, changes.pop("gamma", SMALL_RUN.gamma))
            changes |= {"objective": point.objective, "hyper": point.values}
        return dataclasses.replace(SMALL_RUN, **changes)

    return build


@pytest.fixture(scope="session")
def data_dir(tmp_path_factory) -> Path:
    """A 3d dataset of 8,000 trajectories, large enough that an epoch takes a moment."""
    directory = tmp_path_factory.mktemp("data") / "3d"
    generate(directory, DatasetSpec("3d", 8000, 0.7, 100, (0.5, 0.5), 0), config_name="test")
    return directory


# A sensitivity study at the smoke scale: one variant, the AE and the VAE (1, 0) of one seed, one
# training choice and one evaluation choice; no reference encoders, as in configs/sensitivity.yaml
SENSITIVITY_OVERLAY = """
variants: [2d]
references: {encoders: []}
training: {extra_seeds: {seeds: [], models: []}}
families: {VAE: {beta: [1], gamma: [0]}}
figures: {selected: [[1, 0]]}
sensitivity: {reconstruction: [mean], matching: [best]}
"""


@pytest.fixture(scope="session")
def sensitivity_run(tmp_path_factory) -> Path:
    """The smoke study with a sensitivity section, run once as far as its tests read (the
    sensitivity notebook and what it needs, and metrics.csv; the other notebooks are
    smoke_run's): its results folder."""
    workdir = tmp_path_factory.mktemp("sensitivity")
    (workdir / "sensitivity.yaml").write_text(SENSITIVITY_OVERLAY)
    targets = [f"results/smoke/{t}" for t in ("notebooks/sensitivity_2d.ipynb", "metrics.csv")]
    result = snakemake(
        workdir,
        *targets,
        "--cores",
        "2",
        "--configfile",
        str(SMOKE),
        str(workdir / "sensitivity.yaml"),
    )
    assert result.returncode == 0, result.stdout + result.stderr
    return workdir / "results" / "smoke"


@pytest.fixture(scope="session")
def smoke_run(tmp_path_factory) -> Path:
    """The whole smoke DAG, run once in a temporary working directory: its results folder."""
    workdir = tmp_path_factory.mktemp("smoke")
    result = snakemake(workdir, "--cores", "2", "--configfile", str(SMOKE))
    assert result.returncode == 0, result.stdout + result.stderr
    return workdir / "results" / "smoke"


@pytest.fixture(scope="session")
def smoke_report(smoke_run) -> Path:
    """The smoke study's report, as ``snakemake --report`` builds it: once per session."""
    report = smoke_run / "report.html"
    result = snakemake(smoke_run.parents[1], "--configfile", str(SMOKE), "--report", str(report))
    assert result.returncode == 0, result.stdout + result.stderr
    # a caption with reStructuredText errors: docutils says so while the report is built
    assert "Docutils" not in result.stdout + result.stderr, result.stdout + result.stderr
    return report


@pytest.fixture(scope="session")
def trained_2d(tmp_path_factory, make_run):
    """A small 2d dataset and the model.pt of a VAE (with a snapshot of its first epoch), an AE
    and a run that diverged on it."""
    root = tmp_path_factory.mktemp("eval")
    generate(root / "data", DatasetSpec("2d", 1000, 0.7, 100, (0.5, 0.5), 0), config_name="test")
    data = load(root / "data")
    vae = make_run(variant="2d", beta=1.0, gamma=0.0, seed=0, snapshots=(1,))
    paths = {}
    for name, run in (
        ("vae", vae),
        ("ae", make_run(variant="2d", beta=None, gamma=None, seed=0)),
        ("diverged", make_run(variant="2d", gamma=0.0, seed=0, learning_rate=1e12, epochs=4)),
    ):
        files = RunFiles.in_folder(root / name)
        files.model.parent.mkdir()
        train(run, data, files, config_name="test", progress=False)
        paths[name] = files.model
    return data, paths


@pytest.fixture(scope="session")
def checkout_2d(tmp_path_factory, trained_2d, make_run) -> Path:
    """A checkout as a user has it after a study, around trained_2d's dataset: a Snakefile, an
    empty notebooks/, and results/ with the 2d dataset and two runs under the default study's
    names, the VAE baseline (scored) and a beta-VAE: the runs that the README and the explore
    notebook name."""
    data, paths = trained_2d
    root = tmp_path_factory.mktemp("checkout")
    (root / "Snakefile").symlink_to(ROOT / "Snakefile")
    (root / "notebooks").mkdir()
    results = root / "results"
    (results / "data").mkdir(parents=True)
    (results / "data" / "2d").symlink_to(data.directory)
    vae = RunFiles.in_folder(results / "runs" / "2d" / "vae_beta1_gamma0" / "seed0")
    shutil.copytree(paths["vae"].parent, vae.model.parent)
    write_json(evaluate(vae.model, data, EVALUATION_SETTINGS, ["VAE"]), vae.metrics)
    beta_vae = make_run(variant="2d", beta=5.0, gamma=0.0, seed=0)
    files = RunFiles.in_folder(results / "runs" / beta_vae.folder)
    files.model.parent.mkdir(parents=True)
    train(beta_vae, data, files, config_name="test", progress=False)
    return root
