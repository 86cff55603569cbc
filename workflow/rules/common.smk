# One definition of every output path and of each job's own parameters.
import re
from pathlib import Path

from snakemake.exceptions import WorkflowError

from armvae import layout
from armvae.config import NO_ARCHIVES, archives_folder, split_sizes
from armvae.layout import (
    ARCHIVED_METRICS,
    DATASET_FILES,
    REFERENCE_METRICS,
    RUN_FOLDER,
    SPREAD_STUDY,
    STUDY_FILE,
    TABLES,
    RunFiles,
    family_slug,
)
from armvae.report.figures import ANIMATIONS, FIGURES
from armvae.study import (
    BASELINE,
    MODEL_PATTERN,
    expand_runs,
    extra_seed_models,
    paper_point,
    settings,
    swept_families,
    training_choices,
    with_setting,
)

RESULTS = config["results"]
# The study's one software environment, for `--software-deployment-method conda` (every rule)
ENVIRONMENT = os.path.join(workflow.basedir, "environment.yaml")
NOTEBOOKS = os.path.join(workflow.basedir, "notebooks")
# The report: its menu sorts categories by name, so the tables' category sorts before "Figure 1";
# its landing page is the description with the study's findings once they exist (report_landing)
TABLES_CATEGORY = "Claims and Table 1"
DESCRIPTION = os.path.join(workflow.basedir, "workflow", "report", "workflow.rst")
LANDING = f"{RESULTS}/report_landing.rst"


wildcard_constraints:
    variant="|".join(config["variants"]),


def dataset_dir(variant):
    return f"{RESULTS}/data/{variant}"


def dataset_files(variant):
    """The dataset's files by name (train, test, train_factors, test_factors, meta)."""
    return {Path(f).stem: f"{dataset_dir(variant)}/{f}" for f in DATASET_FILES}


def dataset_params(variant):
    """What determines a dataset's bytes: changing any of it regenerates that dataset only."""
    d = config["dataset"]
    return {
        "variant": variant,
        "n_trajectories": d["n_trajectories"],
        "train_fraction": d["train_fraction"],
        "timesteps": d["timesteps"],
        "link_lengths": list(d["link_lengths"]),
        "seed": d["seed"],
    }


FIGURES_DIR = f"{RESULTS}/figures"
TABLES_DIR = f"{RESULTS}/tables"
EXECUTED = f"{RESULTS}/notebooks"  # the executed notebooks, each run in this folder


def figure(name, ext="png", **fields):
    """A figure drawn by a notebook, by its module's NAME (armvae.report.figures: the file is its
    FILE); the variant and the model stay wildcards unless given."""
    stem = FIGURES[name].format(**{"variant": "{variant}", "model": "{model}", **fields})
    return f"{FIGURES_DIR}/{stem}.{ext}"


def animation(name):
    """An animation drawn by a notebook, by its module's NAME (armvae.report.figures)."""
    return f"{FIGURES_DIR}/{ANIMATIONS[name]}.png"  # animated: armvae.report.figures


# Every notebook rule runs this script, its params the notebook's parameters (only its own, so that
# a notebook re-runs only when what it draws changes). The kernel runs in the executed notebook's
# folder and its paths are relative to it, so that the executed copy can be run again where it lies.
NOTEBOOK_SCRIPT = "../scripts/notebook.py"


def from_notebook(path):
    """A path as an executed notebook reads it: relative to its folder."""
    return os.path.relpath(path, EXECUTED)


def executed_notebook(name):
    return f"{EXECUTED}/{name}.ipynb"


# --- training runs: the grid expanded once (armvae.study), keyed by (variant, model, seed) ---
GRID = expand_runs(config)  # run -> the families it belongs to
RUNS = {run.key: run for run in GRID}
# the study's own runs: those of its config's choices (the others are the sensitivity study's)
BASELINE_RUNS = {key: run for key, run in RUNS.items() if run.setting == BASELINE}


wildcard_constraints:
    model=MODEL_PATTERN,
    seed=r"\d+",


def run_dir(variant, model, seed):
    return f"{RESULTS}/runs/{RUN_FOLDER.format(variant=variant, model=model, seed=seed)}"


def run_file(name, variant="{variant}", model="{model}", seed="{seed}"):
    """One of a run's files by its armvae.layout.RunFiles name; the rule's wildcards by default."""
    return str(getattr(RunFiles.in_folder(run_dir(variant, model, seed)), name))


def grid_run(wildcards):
    key = (wildcards.variant, wildcards.model, int(wildcards.seed))
    if key not in RUNS:
        raise ValueError(
            f"{run_dir(*key)} is not a run of config {config['name']!r}: add its "
            f"configuration to a family under 'families' (or its seed to training.seeds) in the config"
        )
    return RUNS[key]


def run_params(wildcards):
    """One run's own parameters (armvae.study.Run): what it trains with, and nothing else."""
    return grid_run(wildcards).params()


def evaluation_params(wildcards):
    """What a run's metrics depend on besides its model: its families and the metric settings."""
    run = grid_run(wildcards)
    return {
        "families": list(GRID[run]),
        "settings": dict(config["evaluation"]),
        "setting": run.setting,
    }


# --- the sensitivity study (armvae.study.Setting): one choice at an alternative value at a time ---
SETTINGS = {setting.name: setting for setting in settings(config)}


wildcard_constraints:
    setting="|".join(re.escape(n) for n, s in SETTINGS.items() if s.choice) or "(?!)",


def setting_metrics_file(variant="{variant}", model="{model}", seed="{seed}", setting="{setting}"):
    """A baseline run's metrics in an evaluation setting of the sensitivity study."""
    return str(RunFiles.in_folder(run_dir(variant, model, seed)).setting_metrics(setting))


def setting_evaluation_params(wildcards):
    """A run's metric settings with one evaluation choice at the setting's value, or (a training
    choice that leaves the run as it is: Setting.retrains) the baseline's, under its name."""
    setting = SETTINGS[wildcards.setting]
    params = evaluation_params(wildcards)
    if not setting.trains:
        params["settings"][setting.choice] = setting.value
    return params | {"setting": setting.name}


def sensitivity_files():
    """Every row of the sensitivity table: each baseline run in each setting, as that setting
    trains it (a training choice) or re-scores it (an evaluation choice, or a training choice
    that cannot change the run)."""
    files = []
    for setting in SETTINGS.values():
        for run in BASELINE_RUNS.values():
            if setting.retrains(run):
                files.append(run_file("metrics", *with_setting(run, setting).key))
            elif setting.choice:
                files.append(setting_metrics_file(*run.key, setting.name))
            else:
                files.append(run_file("metrics", *run.key))
    return files


SENSITIVITY_TABLE = f"{RESULTS}/{layout.SENSITIVITY_TABLE}"  # every setting's rows
SENSITIVITY_JSON = f"{RESULTS}/{layout.SENSITIVITY_JSON}"


# --- reference encoders (armvae.references): one job per variant and encoder ---
REFERENCE_ENCODERS = config["references"]["encoders"]


wildcard_constraints:
    reference="|".join(REFERENCE_ENCODERS) or "(?!)",  # (?!) matches nothing: no references asked


def reference_file(variant="{variant}", reference="{reference}"):
    return f"{RESULTS}/references/{REFERENCE_METRICS.format(variant=variant, reference=reference)}"


def reference_params(wildcards):
    """What a reference's metrics depend on: its name, its fit (on trajectories normalised as the
    runs read them) and the metric settings."""
    return {
        "name": wildcards.reference,
        "fit_samples": config["references"]["fit_samples"],
        "latent_dim": config["model"]["latent_dim"],
        "normalisation": config["training"]["normalisation"],
        "settings": dict(config["evaluation"]),
    }


def metrics_files():
    """Every row of the metrics table: each run's, then each reference encoder's."""
    runs = [run_file("metrics", *key) for key in BASELINE_RUNS]
    return runs + [reference_file(v, r) for v in config["variants"] for r in REFERENCE_ENCODERS]


def kept_metrics_files():
    """The metrics of the variants this run leaves out (``--config 'variants=[3d]'`` after a study
    of both) that are there: the grid's runs and reference encoders of those variants, so that the
    metrics table keeps their rows, each still read from its file, rather than drop them."""
    others = [v for v in layout.VARIANTS if v not in config["variants"]]
    grid = expand_runs({**config, "variants": others}) if others else {}
    files = [run_file("metrics", *run.key) for run in grid if run.setting == BASELINE]
    files += [reference_file(v, r) for v in others for r in REFERENCE_ENCODERS]
    kept = [f for f in files if os.path.exists(f)]
    if kept and workflow.is_main_process:
        print(
            f"keeping the rows of {', '.join(others)} (not among this run's variants) in "
            f"{RESULTS}/{layout.METRICS_TABLE}: {len(kept)} metrics files of {len(files)}"
        )
    return kept


KEPT_METRICS = kept_metrics_files()


METRICS_TABLE = f"{RESULTS}/{layout.METRICS_TABLE}"  # scalars: a row per run, snapshot, reference
METRICS_JSON = f"{RESULTS}/{layout.METRICS_JSON}"  # every run's metrics.json in one list
ALL_RUNS = f"{TABLES_DIR}/all_runs"  # every run with every metric, browsable: .csv, .html


# --- results (docs/method.md §7) ---
FIRST_SEED = config["training"]["seeds"][0]
SWEPT = swept_families(config["families"])  # figure 4: a figure per family


def sweep_figures():
    """Figure 4's files by output name: per swept family a PNG (in the report) and a PDF."""
    files = {}
    for family in SWEPT:
        slug = family_slug(family)
        name = f"fig4_{slug.replace('-', '_')}"
        files[name] = report(
            figure("sweeps", family=slug),
            caption="../report/fig4.rst",
            category="Figure 4",
            labels={"variant": "{variant}", "family": family},
        )
        files[f"{name}_pdf"] = figure("sweeps", "pdf", family=slug)
    return files


SELECTED = [paper_point(b, g).name for b, g in config["figures"]["selected"]]


def refuse_outside_grid(key, models):
    """Stop before any job if the config's ``key`` names models that the grid does not train."""
    outside = sorted(set(models) - {run.model for run in RUNS.values()})
    if outside:
        raise WorkflowError(
            f"{key} names models that are not in the grid: {', '.join(outside)}; "
            "each [beta, gamma] must belong to a family under 'families'"
        )


refuse_outside_grid("figures.selected", SELECTED)
refuse_outside_grid(
    "training.extra_seeds.models",
    [point.name for point in extra_seed_models(config["training"])],
)


def table1(variant, ext):
    return f"{TABLES_DIR}/table1_{variant}.{ext}"


def paper_table(name, variant, ext):
    """A table of a variant beside Table 1: the comparison with the paper ("paper") or the claims
    ("claims")."""
    return f"{TABLES_DIR}/{name}_{variant}.{ext}"


def notebook_table(name, ext):
    """A table written by a notebook, by its name in armvae.layout.TABLES."""
    return f"{TABLES_DIR}/{TABLES[name]}.{ext}"


def selected_files(model, name):
    """One file of a selected model's first-seed run, for every variant."""
    return [run_file(name, v, model, FIRST_SEED) for v in config["variants"]]


def selected_label(model):
    run = RUNS[(config["variants"][0], model, FIRST_SEED)]
    values = ", ".join(f"{v:g}" for v in run.hyper)
    return f"{'/'.join(GRID[run])} ({values})" if values else model


# --- the archives (armvae.archive): finished studies kept in the repository, joined by the
# budget curves; this study's own archive is left out (its live results supersede it) ---
ARCHIVE_FOLDER = archives_folder(config)  # checked before any job (armvae.config); None: none
ARCHIVES = str(ARCHIVE_FOLDER or NO_ARCHIVES)
if ARCHIVE_FOLDER is None and workflow.is_main_process:
    print(f"archives: {NO_ARCHIVES}: the budget curves join no archived study")


def archived_studies():
    """Every study archived under ``archives`` but this config's own, by name."""
    if ARCHIVE_FOLDER is None:
        return []
    found = ARCHIVE_FOLDER.glob(f"*/{STUDY_FILE}")
    return sorted(str(p.parent) for p in found if p.parent.name != config["name"])


def spread_metrics():
    """The metrics whose seeds size the budget curves' intervals where a configuration has one
    seed (armvae.layout.SPREAD_STUDY): this study's own where it is that study, else its
    archive's; none where it is not archived."""
    if config["name"] == SPREAD_STUDY:
        return [METRICS_TABLE]
    if ARCHIVE_FOLDER is None:
        return []
    archived = ARCHIVE_FOLDER / SPREAD_STUDY / ARCHIVED_METRICS
    return [str(archived)] if archived.exists() else []


def archive_into(wildcards):
    """Nothing to read: refuses to archive a study whose config joins no archives."""
    if ARCHIVE_FOLDER is None:
        raise WorkflowError(
            f"config {config['name']!r} says archives: {NO_ARCHIVES}: name the folder to archive "
            "into (archives: docs/results)"
        )
    return []


def archived_outputs():
    """What an archive keeps of this study: its tables as Markdown and its figures as PNG."""
    variants = config["variants"]
    notebook_tables = ["budget"] + (["sensitivity"] if len(SETTINGS) > 1 else [])
    tables = [table1(v, "md") for v in variants]
    compared = ("paper", "claims", "kl_matched", "families", "standard")
    tables += [paper_table(n, v, "md") for n in compared for v in variants]
    tables += [notebook_table(n, "md").format(variant=v) for n in notebook_tables for v in variants]
    per_variant = ["trajectories", "arm", "correlations", "families", "training_curves"]
    per_variant += ["metric_curves", *notebook_tables]
    figures = [figure(n, variant=v) for n in per_variant for v in variants]
    figures += [figure("sweeps", variant=v, family=family_slug(f)) for v in variants for f in SWEPT]
    figures += [figure("traversals", model=m) for m in SELECTED]
    return {"tables": tables, "figures": figures}


def final_outputs():
    """Everything the study produces: rule all's input."""
    variants = config["variants"]
    return [
        *[executed_notebook(f"dataset_{v}") for v in variants],
        METRICS_TABLE,
        *[table1(v, ext) for v in variants for ext in ("md", "html")],
        f"{ALL_RUNS}.html",
        *[
            paper_table(n, v, e)
            for n in ("paper", "claims", "kl_matched", "families", "standard")
            for v in variants
            for e in ("md", "html")
        ],
        *[executed_notebook(f"results_{v}") for v in variants],
        *[executed_notebook(f"trajectories_{m}") for m in SELECTED],
        *[executed_notebook(f"training_curves_{v}") for v in variants],
        *[executed_notebook(f"sensitivity_{v}") for v in variants if len(SETTINGS) > 1],
        *[executed_notebook(f"budget_{v}") for v in variants],
        LANDING,
    ]
