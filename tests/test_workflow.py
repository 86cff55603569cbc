"""The Snakemake DAG, run for real on the smoke config in a temporary working directory."""

import base64
import io
import json
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from helpers import ROOT, SMOKE, SMOKE_CONFIG, planned_jobs, shown_whole, snakemake
from PIL import Image

from armvae.evaluate.metrics_table import REFERENCES, final_row
from armvae.layout import family_slug
from armvae.study import expand_runs, model_name, swept_families
from armvae.workflow import logged

PNG_MAGIC, PDF_MAGIC = b"\x89PNG\r\n\x1a\n", b"%PDF"
VARIANTS = SMOKE_CONFIG["variants"]
SMOKE_RUNS = expand_runs(SMOKE_CONFIG)  # run -> its families
SMOKE_REFERENCES = SMOKE_CONFIG["references"]["encoders"]
SELECTED = [model_name(float(b), float(g)) for b, g in SMOKE_CONFIG["figures"]["selected"]]


def test_a_jobs_log_holds_what_its_child_processes_write(tmp_path, capfd):
    log = tmp_path / "job.log"
    child = "import sys; print('child out'); print('child err', file=sys.stderr)"
    with logged(log):
        print("python out")
        subprocess.run([sys.executable, "-c", child], check=True)  # a notebook's kernel does this
    print("after")
    assert log.read_text().split() == ["python", "out", "child", "out", "child", "err"]
    assert capfd.readouterr().out == "after\n"  # the terminal is restored


def test_a_failing_jobs_traceback_goes_to_its_log_and_the_terminal_says_where(tmp_path, capfd):
    log = tmp_path / "job.log"
    with pytest.raises(ValueError), logged(log):
        raise ValueError("no such run")
    assert "ValueError: no such run" in log.read_text()
    assert capfd.readouterr().err == f"error: see {log}\n"


@pytest.mark.slow
def test_default_dry_run_shows_the_dag(tmp_path, default_config):
    variants = len(default_config["variants"])
    runs = len(expand_runs(default_config))  # the AE and each unique configuration, per variant
    jobs = planned_jobs(snakemake(tmp_path, "-n"))
    assert jobs["dataset"] == jobs["dataset_notebook"] == variants and jobs["all"] == 1
    extra = default_config["training"]["extra_seeds"]
    per_variant = 54 + len(extra["models"]) * len(extra["seeds"])  # configurations, extra seeds
    assert jobs["train"] == jobs["evaluate"] == runs == variants * per_variant  # one job per run
    assert jobs["reference"] == variants * len(default_config["references"]["encoders"])
    assert jobs["aggregate"] == 1
    assert jobs["results_table"] == jobs["results_notebook"] == variants
    assert jobs["training_curves_notebook"] == variants
    assert jobs["trajectories_notebook"] == len(default_config["figures"]["selected"])


def test_the_smoke_dag_animates_each_selected_models_traversal(tmp_path):
    animated = [f"{SMOKE_CONFIG['results']}/figures/traversal_{m}.png" for m in SELECTED]
    jobs = planned_jobs(snakemake(tmp_path, "-n", *animated, "--configfile", str(SMOKE)))
    assert jobs["trajectories_notebook"] == len(SELECTED) == 2  # the notebook of figure 5


def readme_commands() -> list[str]:
    """The arguments of every ``snakemake --cores 2`` command the README shows as a command line:
    those of its Quick start, then the others (the scales')."""
    readme = (ROOT / "README.md").read_text()
    quick_start = readme.split("## Quick start")[1].split("\n## ")[0]
    pattern = re.compile(r"^    snakemake --cores 2 ?(.*?)\s*(?:#.*)?$", re.M)
    commands = pattern.findall(quick_start)
    return commands + [c for c in pattern.findall(readme) if c not in commands]


# what each of those commands plans in a fresh folder, where the README says it does one step
ONE_STEP = {
    "results/data/3d/meta.json": {"dataset": 1},
    "--until dataset": {"dataset": 2},
    "results/runs/3d/vae_beta5_gamma0/seed0/model.pt": {"dataset": 1, "train": 1},
}


@pytest.mark.slow
@pytest.mark.parametrize("arguments", readme_commands())
def test_the_readmes_commands_plan_what_it_says(tmp_path, arguments):
    jobs = planned_jobs(snakemake(tmp_path, "-n", *shlex.split(arguments)))
    if arguments in ONE_STEP:
        assert jobs == ONE_STEP[arguments]
    elif "variants=[3d]" in arguments:
        assert jobs["dataset"] == jobs["results_table"] == 1
    else:
        assert jobs["all"] == 1 and jobs["dataset"] == 2


def test_every_one_step_command_is_in_the_readme():
    assert set(ONE_STEP) <= set(readme_commands())


@pytest.mark.workflow
@pytest.mark.slow
def test_smoke_run_builds_both_datasets(smoke_run):
    for variant, channels in (("2d", 5), ("3d", 6)):
        meta = json.loads((smoke_run / "data" / variant / "meta.json").read_text())
        assert meta["config"] == "smoke" and meta["n_train"] + meta["n_test"] == 400
        assert len(meta["channels"]) == channels
        assert (smoke_run / "logs" / "dataset" / f"{variant}.log").read_text().strip()
        assert (smoke_run / "benchmarks" / "dataset" / f"{variant}.tsv").is_file()


FIGURES = [
    f"{figure}_{v}"
    for figure in ("fig1_trajectories", "fig2_arm", "fig3_correlations")
    + ("training_curves", "metric_curves")
    for v in VARIANTS
] + [f"{figure}_{m}" for figure in ("fig5_traversals", "reconstructions") for m in SELECTED]
SWEEPS = [  # figure 4, a figure per family of two or more configurations
    f"fig4_sweeps_{v}_{family_slug(f)}"
    for v in VARIANTS
    for f in swept_families(SMOKE_CONFIG["families"])
]
NOTEBOOKS = [
    f"{name}_{v}" for name in ("dataset", "results", "training_curves") for v in VARIANTS
] + [f"trajectories_{m}" for m in SELECTED]


@pytest.mark.workflow
@pytest.mark.slow
@pytest.mark.parametrize("stem", FIGURES + SWEEPS)
def test_smoke_run_draws_every_figure_as_a_real_image(smoke_run, stem):
    png = (smoke_run / "figures" / f"{stem}.png").read_bytes()
    pdf = (smoke_run / "figures" / f"{stem}.pdf").read_bytes()
    assert png.startswith(PNG_MAGIC) and len(png) > 10_000
    assert pdf.startswith(PDF_MAGIC) and len(pdf) > 5_000


@pytest.mark.workflow
@pytest.mark.slow
@pytest.mark.parametrize("model", SELECTED)
def test_smoke_run_animates_each_selected_models_traversal_as_an_apng(smoke_run, model):
    with Image.open(smoke_run / "figures" / f"traversal_{model}.png") as png:
        frames = SMOKE_CONFIG["evaluation"]["traversal_values"]
        assert (png.format, png.is_animated, png.n_frames) == ("PNG", True, frames)


@pytest.mark.workflow
@pytest.mark.slow
@pytest.mark.parametrize("name", NOTEBOOKS)
def test_smoke_run_executes_every_notebook_without_error(smoke_run, name):
    notebook = json.loads((smoke_run / "notebooks" / f"{name}.ipynb").read_text())
    code = [c for c in notebook["cells"] if c["cell_type"] == "code"]
    assert all(c["execution_count"] for c in code)
    assert not any(o.get("output_type") == "error" for c in code for o in c["outputs"])
    injected = [c for c in code if "injected-parameters" in c["metadata"].get("tags", [])]
    # the paths it was given are relative to its own folder: it can run again where it lies
    assert len(injected) == 1 and 'figures_dir = "../figures"' in "".join(injected[0]["source"])


@pytest.mark.workflow
@pytest.mark.slow
def test_smoke_run_writes_table1_per_variant(smoke_run):
    for variant in ("2d", "3d"):
        table = pd.read_csv(smoke_run / "tables" / f"table1_{variant}.csv")
        references = [REFERENCES[name] for name in SMOKE_REFERENCES]
        assert (
            list(table["model"])
            == ["AE", "VAE"]
            + [
                "beta-VAE",
                "Decorr VAE",
                "beta-Decorr VAE",
            ]
            * 3
            + references
        )
        assert list(table["selection"][:3]) == ["baseline", "baseline", "best mean corr."]
        assert (table["selection"][-len(references) :] == "reference").all()
        assert {"config", "beta", "gamma", "recon_mae", "kl_latent", "mean_corr"} <= set(
            table.columns
        )
        assert (table["config"] == "smoke").all() and table["mean_corr"].notna().all()
        markdown = (smoke_run / "tables" / f"table1_{variant}.md").read_text()
        assert markdown.count("**") == 6  # the best of each of the three criteria
        assert "\\toprule" in (smoke_run / "tables" / f"table1_{variant}.tex").read_text()


@pytest.mark.workflow
@pytest.mark.slow
def test_smoke_run_compares_the_papers_beta_vae_at_matched_kl(smoke_run):
    """The smoke grid's beta-VAE (beta 1 and 5) is a curve of two points: a row per paper
    point, its beta where one is in reach, and the run's metrics where that beta is inside."""
    for variant in ("2d", "3d"):
        table = pd.read_csv(smoke_run / "tables" / f"kl_matched_{variant}.csv")
        assert list(table["beta_paper"]) == [1.0, 5.0, 100.0]
        assert (table["config"] == "smoke").all()
        assert table["beta_run"].dropna().gt(0).all()
        inside = table[table["beta_run"].notna() & ~table["extrapolated"]]
        assert inside[["recon_mae_run", "mean_corr_run", "probe_corr_run"]].notna().all().all()
        assert (smoke_run / "tables" / f"kl_matched_{variant}.md").exists()


def report_entries(html: str) -> dict[str, dict]:
    """The report's entries (name, labels, mime type, data URI), each with its path: the page
    holds them as one JSON object in its script "results"."""
    script = html.split('<script id="results">', 1)[1].split("</script>", 1)[0]
    entries = json.loads(script.strip().removeprefix("var results =").rstrip().rstrip(";"))
    return {path: {**entry, "path": path} for path, entry in entries.items()}


def png_size(data_uri: str) -> tuple[int, int]:
    """The pixel size of a PNG given as a data URI."""
    with Image.open(io.BytesIO(base64.b64decode(data_uri.split(",", 1)[1]))) as image:
        return image.size


@pytest.mark.workflow
@pytest.mark.slow
def test_report_gathers_tables_and_figures(smoke_report):
    html = smoke_report.read_text(errors="replace")
    for name in (
        "Figure 1",
        "Figure 3",
        "Figure 5",
        "Claims and Table 1",
        "fig4_sweeps_3d_decorr-vae.png",  # figure 4, a figure per family
        "table1_2d.html",  # Table 1 shown, not only offered for download
        "claims_3d.html",
        "kl_matched_2d.html",
        "Feature Disentanglement of Robot Trajectories",  # the workflow-level description
        "Where to look",  # and the findings on the landing page
    ):
        assert name in html, name
    # each table once, as a table: a CSV beside it would make a toggle that opens on the CSV
    entries = report_entries(html)
    tables = [e for e in entries.values() if "/tables/" in e["path"]]
    assert {"table1_2d.html", "all_runs.html"} <= {e["name"] for e in tables}
    assert {e["mime_type"] for e in tables} == {"text/html"}
    assert not [e["name"] for e in entries.values() if e["name"].endswith(".csv")]
    # every figure whole in the report's pane at 1400 x 900 (helpers.REPORT_PANE)
    images = {
        e["name"]: png_size(e["data_uri"])
        for e in entries.values()
        if e["mime_type"] == "image/png"
    }
    assert set(images) >= {f"{stem}.png" for stem in FIGURES + SWEEPS}
    assert [(name, size) for name, size in images.items() if not shown_whole(size)] == []
    # figure 4 a figure per family, labelled with it and the variant
    sweeps = [e["labels"] for e in entries.values() if e["name"].startswith("fig4_")]
    families = swept_families(SMOKE_CONFIG["families"])
    pairs = sorted((v, f) for v in VARIANTS for f in families)
    assert sorted((labels["variant"], labels["family"]) for labels in sweeps) == pairs
    # figure 5 labelled by its model's families and (beta, gamma), not by its folder's name
    models = {e["labels"]["model"] for e in entries.values() if e["name"].startswith("fig5_")}
    assert models == {"VAE/beta-VAE/Decorr VAE (1, 0)", "beta-Decorr VAE (5, 1)"}
    # figure 5 animated: a PNG the pane plays, listed first (its label sorts before "traversals")
    animated = [e for e in entries.values() if e["name"].startswith("traversal_")]
    assert {e["mime_type"] for e in animated} == {"image/png"} and len(animated) == len(SELECTED)
    assert sorted({"animated", "traversals"})[0] == animated[0]["labels"]["figure"]
    # a notebook's parameters are listed by name, not as one shell-quoted blob
    assert "figures_dir=../figures" in html and "-y '" not in html
    # a caption with reStructuredText errors renders as docutils' system messages
    assert "System Message" not in html


@pytest.mark.workflow
@pytest.mark.slow
def test_smoke_run_trains_every_run_of_the_grid(smoke_run):
    for variant in ("2d", "3d"):
        models = sorted(p.name for p in (smoke_run / "runs" / variant).iterdir())
        assert models == [
            "ae",
            "dipvae2_od1_df1",
            "tcvae_beta1",
            "tcvae_beta5",
            "vae_beta1_gamma0",
            "vae_beta1_gamma1",
            "vae_beta5_gamma0",
            "vae_beta5_gamma1",
        ]
        for model in models:
            folder = smoke_run / "runs" / variant / model / "seed0"
            summary = json.loads((folder / "run.json").read_text())
            assert summary["status"] == "completed" and summary["config"] == "smoke"
            assert (folder / "model.pt").is_file() and (folder / "history.csv").is_file()
            assert not (folder / "resume.pt").exists()


@pytest.mark.workflow
@pytest.mark.slow
def test_smoke_run_gathers_one_metrics_row_per_run_snapshot_and_reference(smoke_run):
    everything = pd.read_csv(smoke_run / "metrics.csv")
    assert (everything["status"] == "completed").all() and (everything["config"] == "smoke").all()
    snapshots = everything[~everything["final"]]  # training.snapshots: epoch 1 of the selected
    kept = zip(snapshots["variant"], snapshots["model"], snapshots["epoch"], strict=True)
    assert sorted(kept) == sorted((v, m, 1) for v in VARIANTS for m in SELECTED)
    assert snapshots["mean_corr"].notna().all()
    everything = everything[everything["final"]]
    references = everything[everything["families"] == "references"]
    assert len(references) == len(VARIANTS) * len(SMOKE_REFERENCES)
    assert set(references["model"]) == set(SMOKE_REFERENCES)
    assert references["kl_latent"].isna().all() and references["mean_corr"].notna().all()
    table = everything[everything["families"] != "references"]
    assert len(table) == len(SMOKE_RUNS) and set(table["variant"]) == set(VARIANTS)
    assert table.loc[table["model"] == "ae", "kl_latent"].isna().all()
    assert table.loc[table["model"] != "ae", "kl_latent"].notna().all()
    for metric in (
        "recon_mae",
        "kl_aggregate",
        "mean_corr",
        "mig",
        "sap",
        "dci_disentanglement",
        "kinematic_error_recon",
        "kinematic_error_prior",
    ):
        assert table[metric].notna().all(), metric
    shared = table[(table["model"] == "vae_beta1_gamma0")]
    assert (shared["families"] == "VAE;beta-VAE;Decorr VAE").all()
    assert (table["epoch"] == table["epochs_completed"]).all()
    for row in table.itertuples():
        metrics = final_row(smoke_run / "runs" / row.variant / row.model / "seed0" / "metrics.json")
        assert len(metrics["corr_matrix"]) == 15 and len(metrics["traversal_scores"]) == 15


@pytest.mark.workflow
@pytest.mark.slow
def test_the_sensitivity_study_scores_every_run_in_every_setting(sensitivity_run):
    rows = pd.read_csv(sensitivity_run / "sensitivity_metrics.csv")
    rows = rows[rows["final"]].set_index(["setting", "seed", "beta"])
    settings = ["baseline", "reconstruction-mean", "matching-best"]
    assert list(dict.fromkeys(rows.index.get_level_values("setting"))) == settings
    assert (rows.groupby(level="setting").size() == 2).all()  # the AE and the VAE
    rows = rows.sort_index()  # (for .loc on part of the index)
    assert set(rows.loc["reconstruction-mean", "model"]) == {
        "ae_reconstruction-mean",
        "vae_beta1_gamma0_reconstruction-mean",
    }
    baseline, best = rows.loc["baseline"], rows.loc["matching-best"]
    assert (best["model"] == baseline["model"]).all()  # re-scored, not re-trained
    assert (best["kl_aggregate"] == baseline["kl_aggregate"]).all()
    assert (best["mean_corr"] >= baseline["mean_corr"]).all()  # each factor's best latent
    assert not (
        rows.loc["reconstruction-mean", "recon_mae"].values == baseline["recon_mae"].values
    ).any()
    # the study's own table holds its baseline only
    assert set(pd.read_csv(sensitivity_run / "metrics.csv")["setting"]) == {"baseline"}
    table = (sensitivity_run / "tables" / "sensitivity_2d.md").read_text()
    assert all(f"| {s} |" in table for s in settings) and "config smoke" in table
    shown = (sensitivity_run / "tables" / "sensitivity_2d.html").read_text()  # in the report
    assert all(f"<td>{s}</td>" in shown for s in settings)
    png = (sensitivity_run / "figures" / "sensitivity_2d.png").read_bytes()
    assert png.startswith(PNG_MAGIC) and len(png) > 10_000
    notebook = json.loads((sensitivity_run / "notebooks" / "sensitivity_2d.ipynb").read_text())
    assert not any(
        o.get("output_type") == "error" for c in notebook["cells"] for o in c.get("outputs", [])
    )


def planned_over(smoke_run: Path, tmp_path: Path, overlay: str) -> dict:
    """Rule -> job count of a dry run of the finished smoke study with ``overlay`` (YAML) on top."""
    extra = tmp_path / "overlay.yaml"
    extra.write_text(overlay)
    return planned_jobs(
        snakemake(smoke_run.parents[1], "-n", "--configfile", str(SMOKE), str(extra))
    )


@pytest.mark.workflow
@pytest.mark.slow
def test_adding_a_sensitivity_study_trains_only_its_alternatives(smoke_run, tmp_path):
    jobs = planned_over(smoke_run, tmp_path, "sensitivity: {decov_on: [mu], code: [z]}\n")
    runs = len(SMOKE_RUNS)
    # DeCov on mu trains only the runs where DeCov has weight; the others are re-scored as they are
    decorrelated = sum(1 for run in SMOKE_RUNS if run.gamma)
    assert 0 < decorrelated < runs
    assert jobs["train"] == jobs["evaluate"] == decorrelated
    assert jobs["evaluate_setting"] == runs + (runs - decorrelated)  # code: z, and decov_on: mu
    assert jobs["sensitivity_metrics"] == 1 and "aggregate" not in jobs and "dataset" not in jobs


@pytest.mark.workflow
@pytest.mark.slow
def test_changing_the_figures_width_redraws_only_the_figures_jobs(smoke_run, tmp_path):
    jobs = planned_over(smoke_run, tmp_path, "figures: {width: column}\n")
    figures = {"dataset_notebook": 2, "results_notebook": 2, "trajectories_notebook": 2}
    assert jobs == {**figures, "all": 1}
