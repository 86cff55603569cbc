"""Before Snakemake plans: each missing or damaged file of a study (armvae.study_files) made to be
built again, and, by Snakemake's own rules, everything made from it; nothing else.

Snakemake reruns a job whose output is older than its inputs or its script, and a job whose
missing output a job that runs needs; it neither rebuilds a missing file whose readers are up to
date nor notices a file cut short. So a damaged file is marked out of date (its modification time
set to the epoch: nothing is deleted or rewritten, in a dry run or a real one, so that a dry run
shows the plan), and a lost file (missing while what is made from it is there) is asked for by
the study's target, rule ``all``. Standard library only, as the Snakefile imports it.
"""

import os
from collections.abc import Iterable

from .study_files import Problem

OUT_OF_DATE = 0.0  # the modification time that marks a damaged file: older than anything


def repair(problems: Iterable[Problem]) -> list[str]:
    """Mark each damaged file out of date, say one line per file repaired, and return the lost
    files for rule ``all`` to ask for (a missing file that nothing made yet reads is left to
    Snakemake, which builds it anyway)."""
    lost: list[str] = []
    for problem in problems:
        if problem.missing and not problem.lost:
            continue
        if problem.missing:
            lost += map(str, problem.outputs)
        else:
            os.utime(problem.path, (OUT_OF_DATE, OUT_OF_DATE))
        print(f"repairing {problem}: built again, with everything made from it")
    return lost
