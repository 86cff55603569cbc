# Disentangling VAEs on robot-arm trajectories: the whole study as one DAG.
#   snakemake --cores 2                                   the default study
#   snakemake --cores 2 --configfile configs/paper.yaml   the reference scale
#   snakemake -n                                          what would run, and why
import sys

from snakemake.utils import min_version, validate

min_version("9.0")

# The library (src/armvae) for this file and for every job, whatever environment runs them:
# `make`'s .venv has it installed, an environment built from environment.yaml by
# `--software-deployment-method conda` does not.
LIBRARY = os.path.join(workflow.basedir, "src")
sys.path.insert(0, LIBRARY)
os.environ.update(PYTHONPATH=os.pathsep.join(filter(None, [LIBRARY, os.getenv("PYTHONPATH")])))


configfile: os.path.join(workflow.basedir, "config.yaml")


validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/dataset.smk"
include: "workflow/rules/training.smk"
include: "workflow/rules/evaluation.smk"
include: "workflow/rules/results.smk"


rule all:
    default_target: True
    input:
        final_outputs(),


onsuccess:
    tables = ", ".join(table1(v, "md") for v in config["variants"])
    print(
        f"\nThe study is complete. Table 1: {tables} (also .csv and .tex); figures in "
        f"{RESULTS}/figures/, executed notebooks in {RESULTS}/notebooks/. "
        f"Report: snakemake --report {RESULTS}/report.html"
    )
