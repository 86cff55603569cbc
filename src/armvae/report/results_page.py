"""docs/results.md: findings written by hand around tables filled in from the study archives
(docs/results/<study>/, armvae.records.archive), so that no number of a table is ever typed.

A block ``<!-- archive: budget/tables/budget_2d.md -->`` ... ``<!-- end -->`` holds that archive
file's text; ``<!-- archive: budget -->`` ... ``<!-- end -->`` holds one line saying where and when
the study ran. ``fill`` rewrites every block from the archives; a test checks that the page is as
``fill`` would leave it. A block ``<!-- prediction: weight-2 -->`` ... ``<!-- end -->`` holds the
committed prediction ``docs/predictions/weight-2.csv`` judged on the archive of the study that
tests it (armvae.report.prediction). A number in the prose is a fact,
``<!-- fact KIND ARGS -->...<!-- /fact -->`` (armvae.report.facts), filled in the same way; the
README's findings are filled alike.
"""

import re
from pathlib import Path

from ..records.archive import CPU_FLAGS, load_study
from .facts import Facts
from .prediction import prediction_text

BLOCK = re.compile(
    r"(<!-- (?P<kind>archive|prediction): (?P<source>\S+) -->\n)(?P<body>.*?)(<!-- end -->)",
    re.DOTALL,
)
FACT = re.compile(r"(<!-- fact (?P<key>[^>]*?) -->)(?P<body>[^<\n]*)(<!-- /fact -->)")


def provenance(folder: Path) -> str:
    """One line on an archived study: its scale, commit, date and machine."""
    study = load_study(folder)
    config, machine = study.config, study.machine
    flags = ", ".join(machine.flags) or f"none of {', '.join(CPU_FLAGS.values())}"
    return (
        f"Study `{study.name}`: {', '.join(config['variants'])}, "
        f"N = {config['dataset']['n_trajectories']:,}, {config['training']['epochs']} epochs; "
        f"commit `{study.commit[:12]}`, archived {study.date[:10]} on {machine.cpu} "
        f"({machine.cores} cores; {flags}).\n"
    )


def block_text(kind: str, source: str, archives: Path) -> str:
    """What the block of ``source`` holds: an archived file's text, a study's provenance, or a
    prediction judged (kept in ``predictions/`` beside the archives)."""
    if kind == "prediction":
        return prediction_text(archives, source)
    path = archives / source
    if "/" not in source:
        if not path.is_dir():
            raise FileNotFoundError(
                f"docs/results.md names the archive {source}, which is missing ({path})"
            )
        return provenance(path)
    if not path.exists():
        raise FileNotFoundError(f"docs/results.md names {source}, which no archive holds ({path})")
    text = path.read_text()
    return text if text.endswith("\n") else text + "\n"


def fill(page: str, archives: Path | str) -> str:
    """The page with every archive block and every fact rewritten from ``archives``."""
    archives = Path(archives)
    page = BLOCK.sub(
        lambda m: (
            m.group(1) + block_text(m.group("kind"), m.group("source"), archives) + m.group(5)
        ),
        page,
    )
    facts = Facts(archives)
    return FACT.sub(lambda m: m.group(1) + facts(m.group("key")) + m.group(4), page)


def outside_facts(text: str) -> str:
    """The text with every fact's span taken out: what was typed by hand."""
    return FACT.sub(" ", text)
