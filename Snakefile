# Disentangling VAEs on robot-arm trajectories: the whole study as one DAG.
#   snakemake --cores 2                                   the default study
#   snakemake --cores 2 --configfile configs/paper.yaml   the reference scale
#   snakemake -n                                          what would run, and why
import sys

from snakemake.utils import min_version, update_config

min_version("9.0")

# The library (src/armvae) for this file and for every job, whatever environment runs them:
# `make`'s .venv has it installed, an environment built from environment.yaml by
# `--software-deployment-method conda` does not.
LIBRARY = os.path.join(workflow.basedir, "src")
sys.path.insert(0, LIBRARY)
os.environ.update(PYTHONPATH=os.pathsep.join(filter(None, [LIBRARY, os.getenv("PYTHONPATH")])))

from armvae.config import (
    ConfigError,
    check_config,
    command_line_settings,
    read_config_file,
    replace_families,
)
from armvae.recovery import mark_snakemake, remove_stale_locks, sole_instance
from armvae.repair import repair
from armvae.study_files import study_problems


configfile: os.path.join(workflow.basedir, "config.yaml")


# Before any job, the config as `python -m armvae status` checks it (armvae.config). Snakemake
# keeps the last of a key given twice silently: every file it read (the --configfile overlays and
# config.yaml) is read again, strictly, to refuse one. Raised again here, an error comes in its
# own words with this line's place alone, not with the frames that found it
try:
    READ = {str(path): read_config_file(path) for path in workflow.configfiles}
    # a scale file names its families: they replace config.yaml's
    replace_families(config, [READ[str(path)] for path in workflow.config_settings.configfiles])
    # then the --config values, last as Snakemake takes them, read as an overlay gives them:
    # numbers as numbers (Snakemake's nested ones are text)
    update_config(config, command_line_settings(workflow.config_settings.config_args))
    check_config(config)
except ConfigError as error:
    raise ConfigError(error) from None

# After a killed Snakemake (docs/reliability.md): its jobs can tell it is gone, and a real run
# that no other Snakemake of this workflow runs beside removes the lock it left, as --unlock does
if workflow.is_main_process:
    mark_snakemake()
    if not workflow.output_settings.dryrun and sole_instance() and remove_stale_locks():
        print("unlocked the working folder: the Snakemake that had locked it is gone")


include: "workflow/rules/common.smk"
include: "workflow/rules/dataset.smk"
include: "workflow/rules/training.smk"
include: "workflow/rules/evaluation.smk"
include: "workflow/rules/results.smk"
include: "workflow/rules/archive.smk"


# Before Snakemake plans (in its own process only, not a job's): each missing or damaged file of
# the study is made to be built again, with everything made from it (armvae.repair)
LOST = repair(study_problems(config)) if workflow.is_main_process else []


# the landing page with the findings where the study has made it, else the description alone
report: os.path.abspath(LANDING) if os.path.exists(LANDING) else DESCRIPTION


rule all:
    default_target: True
    input:
        final_outputs(),
        LOST,


onsuccess:
    # only when the whole study is there: a run of one target says nothing of the rest
    if all(os.path.exists(path) for path in final_outputs()):
        tables = ", ".join(table1(v, "md") for v in config["variants"])
        print(
            f"\nThe study is complete. Table 1: {tables} (also .csv, .tex and .html); figures in "
            f"{RESULTS}/figures/, executed notebooks in {RESULTS}/notebooks/. "
            f"Report: snakemake --report {RESULTS}/report.html"
        )
